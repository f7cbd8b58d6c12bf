/*
 * wt_obs.h — joint state from encoder counts: position decoding and a
 * velocity observer.
 *
 * Decoding. Encoders count on the motor side, before the gear, with `cpr`
 * counts per motor revolution; the simulator and the drives report
 * floor(gear·q·cpr/2π) (absolute, multi-turn). The decoded joint position is
 * the centre of the count's interval,
 *     q = (counts + ½) · 2π / (cpr · gear),
 * so the quantisation error is uniform in ±½ count (unbiased).
 *
 * Velocity. Differencing counts at 1 kHz is useless at welding speeds (one
 * count per cycle is already 0.03 rad/s for rtt's axis 1, more than the helix
 * needs). A per-joint α-β tracking observer with an optional acceleration
 * feed-forward (the controller passes the q̈ it commanded) estimates q and q̇:
 *     predict  q⁻ = q + T q̇ + ½T² a,   q̇⁻ = q̇ + T a
 *     correct  r = q_meas − q⁻,  q = q⁻ + α r,  q̇ = q̇⁻ + (β/T) r
 * with both error poles at z = p = e^(−ωT) (critically damped, ω = 2π·bw):
 *     α = 1 − p²,  β = (1 − p)².
 * The first sample initialises q = q_meas, q̇ = 0.
 *
 * Prediction. The predict step above is the model's one-period prediction
 * at constant acceleration, wt_obs_predict_f32(); it is the only place that
 * integrates it: the observer's predict, the controller's dead reckoning
 * when a period brings no valid sample (wt_obs_coast_f32), and the
 * loopback plant of the bare-metal image (hal/cortexm) all call it.
 *
 * Cost: O(n), ~15 flops per joint; one expf per call (cached per period).
 * Errors: WT_E_ARG (NULL, n, T <= 0, bandwidth <= 0 or >= the Nyquist rate),
 * WT_E_NONFINITE (a measurement or feed-forward is not finite; the state is
 * left unchanged).
 */
#ifndef WT_OBS_H
#define WT_OBS_H

#include <math.h>
#include <stdint.h>
#include "wt_robot.h"

#ifdef __cplusplus
extern "C" {
#endif

/* counts -> joint position for joint j of r (needs gear != 0, cpr > 0;
 * else WT_E_ARG). Inline: it runs for every joint of every sample (~15
 * instructions on the M4F, a call and its checks were twice that).
 * (counts + ½) in double-free float: counts up to 2^24 are exact in float;
 * beyond that float's spacing grows (128 counts near 2^31), which for the
 * presets (at most ~3e6 counts over a joint's range) never happens. */
static inline wt_status wt_enc_to_q_f32(const wt_robot *r, int j, int32_t counts, float *q)
{
    if (!r || !q || j < 0 || j >= r->n) return WT_E_ARG;
    const wt_motor *m = &r->j[j].motor;
    if (!(fabsf(m->gear) > 0.0f) || !(m->encoder_cpr > 0.0f)) return WT_E_ARG;
    *q = ((float)counts + 0.5f) * (6.28318530717958647692f / (m->encoder_cpr * m->gear));
    return WT_OK;
}
/* The inverse the simulator uses: floor(gear·q·cpr/2π), saturated to int32. */
int32_t wt_q_to_enc(const wt_robot *r, int j, double q);

typedef struct {
    float bandwidth_hz;   /* observer bandwidth, 0 < bw < 1/(2T) */
} wt_obs_cfg;

typedef struct {
    float q[WT_MAX_JOINTS];
    float qd[WT_MAX_JOINTS];
    float T_cached, alpha, beta; /* gains for the last period seen */
    uint8_t init;
} wt_obs_state;

/* The model's prediction one period T ahead at constant acceleration, in
 * place for n joints:  q ← q + T q̇ + ½T² a,  q̇ ← q̇ + T a,  with a = qdd[i]
 * (qdd NULL: a = 0). No checks (the callers' values are checked); ~6 flops
 * per joint. */
void wt_obs_predict_f32(int n, float q[], float qd[], const float qdd[], float T_s);

void wt_obs_reset(wt_obs_state *s);
/* A period without a measurement: the state advances by the prediction
 * alone (dead reckoning) with the feed-forward qdd_ff (NULL: none). held = 1
 * (the joints are braked, at rest): no feed-forward, and q̇ becomes 0 after
 * the step. No-op before the first sample. */
void wt_obs_coast_f32(wt_obs_state *s, int n, const float qdd_ff[], int held, float T_s);
/* One observer step for n joints. qdd_ff may be NULL (no feed-forward). */
wt_status wt_obs_step_f32(const wt_obs_cfg *cfg, wt_obs_state *s, int n, const float q_meas[],
                          const float qdd_ff[], float T_s);

#ifdef __cplusplus
}
#endif
#endif
