/*
 * ikfixed.h — host wiring of the fixed-point path (firmware/wt_ikx.h,
 * wt_drive_voltage_q31): double in, double out, the q31 kernels in between,
 * exactly as the integer-only target would run them. For
 * `weldtrack ik … --fixed` and `weldtrack dyn … --fixed`.
 *
 * Recognition is structural, not by name: wt_ikfixed_init tries the rtt, rr
 * and pp cfg builders, each of which fits its canonical model to the robot's
 * FK and verifies it (wt_ikx.h); the first that accepts wins. A robot of
 * none of the three classes gets a message naming what it is.
 *
 * Conversions double -> Q31 round to nearest (ties away from zero) with
 * saturation; angles are wrapped to [−π, π) first. A target that does not
 * fit the position format (|x| >= 2^pos_exp m) is WT_E_UNREACHABLE; a
 * prismatic seed that does not fit is WT_E_RANGE; NaN/Inf is WT_E_NONFINITE.
 * The returned q is the kernel's q converted back exactly (to double); the
 * status and iterations are the kernel's (wt_ikx.h says when q is usable).
 */
#ifndef WT_HOST_IKFIXED_H
#define WT_HOST_IKFIXED_H

#include <stddef.h>
#include <stdint.h>
#include "robotfile.h"
#include "wt_drive.h"
#include "wt_ikx.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum { WT_IKFIXED_RTT = 0, WT_IKFIXED_RR = 1, WT_IKFIXED_PP = 2 } wt_ikfixed_kind;

typedef struct {
    wt_ikfixed_kind kind;
    int n;               /* joints (3 or 2) */
    int task_dim;        /* target entries (3 or 2) */
    uint8_t rows[3];     /* task rows of the target entries (0 x, 1 y, 2 z) */
    int revolute[3];     /* per joint: 1 = angle (Q31 of π), 0 = position format */
    int pos_exp;         /* position format: x·2^(pos_exp−31) m */
    wt_ikx_rtt_cfg rtt;  wt_ikx_rtt_cfg_q31 rtt_q;
    wt_ikx_rr_cfg rr;    wt_ikx_rr_cfg_q31 rr_q;
    wt_ikx_pp_cfg pp;    wt_ikx_pp_cfg_q31 pp_q;
} wt_ikfixed;

/* Recognise the class and build the float and q31 cfgs. 0, or −1 with a
 * one-line reason in err ("robot 'ur5' (6 joints) is not an rtt, rr or pp
 * chain: the fixed-point IK covers only those"). */
int wt_ikfixed_init(const wt_robot_desc *d, wt_ikfixed *fx, char *err, size_t errlen);

/* "rtt", "rr_planar", "pp_gantry" */
const char *wt_ikfixed_kind_name(wt_ikfixed_kind k);

/* Solve: target[task_dim] in m (the robot's task rows), seed[n] and q[n]
 * in rad | m. iters may be NULL. q may alias seed. */
wt_status wt_ikfixed_solve(const wt_ikfixed *fx, const double target[], const double seed[], double q[],
                           int *iters);

/* The q31 voltage law for n joints of a robot (joint i's motor, q̇ band
 * qd_band, formats from wt_drive_cfg_q31_init): u_V[i] in V, saturated[i]
 * (may be NULL) as in wt_drive.h. NaN/Inf in tau or qd: every u is 0 V and
 * flagged, WT_E_NONFINITE (like the float law). A τ or q̇ beyond the Q31
 * full scale is clamped to it first (then u saturates anyway: the formats
 * leave a factor 2 over stall torque and no-load speed). WT_E_ARG for a joint
 * without motor. */
wt_status wt_ikfixed_voltage(const wt_robot *r, double qd_band, const double tau[], const double qd[],
                             double u_V[], uint8_t saturated[]);

/* Helpers (exposed for tests): double -> Q31 with exponent exp, rounded,
 * saturated: WT_OK, WT_E_RANGE (saturated), WT_E_NONFINITE (y = 0). */
wt_status wt_ikfixed_to_q31(double x, int exp, q31_t *y);
double wt_ikfixed_from_q31(q31_t x, int exp);
/* rad -> Q31 of π (wrapped), and back. */
wt_status wt_ikfixed_rad_to_q31(double x, q31_t *y);
double wt_ikfixed_q31_to_rad(q31_t x);

#ifdef __cplusplus
}
#endif
#endif
