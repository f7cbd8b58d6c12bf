/*
 * wt_dyn_closed.h — closed-form (Lagrange) dynamics of the paper's small
 * robots, with the torch and payload included: the 2R planar arm (Fig. 5,
 * `rr_planar`), the RTT column robot (Fig. 1, `rtt`) and the PP gantry
 * (Fig. 7, `pp_gantry`). Derivations: docs/dynamics.md §2 (the printed a_ij
 * of §4.3 are garbled; these are derived, not copied).
 *
 * Each function takes the robot itself, checks that its structure is the one
 * the closed form assumes (joint types and the DH constants named below), and
 * returns M (n×n row-major), c = C(q, q̇)q̇ and G with the same conventions and
 * flags as wt_dyn.h (WT_DYN_EE: torch + payload on the flange; WT_DYN_ROTOR:
 * gear²·J_rotor). They are written from the lumped parameters (masses, first
 * and second moments), independently of the RNEA code, and the tests hold them
 * equal to wt_dyn_rnea_f64 to 1e-9. _f32 serves the small robots' controllers
 * on target (a few dozen multiplies, no recursion); _f64 the host references.
 *
 * Structure checked (else WT_E_ARG):
 *   rr  : 2 revolute joints, alpha_1 = alpha_2 = 0 (d_i, theta_i free; the
 *         joint axes are parallel, the arm moves in the x–y plane of frame 0).
 *   rtt : revolute, prismatic, prismatic; a_1 = a_2 = a_3 = 0,
 *         alpha_1 = alpha_3 = 0, theta_2 = theta_3 = 0 (alpha_2 free: nominally
 *         −π/2, kept general so the float value of −π/2 is modelled exactly).
 *   pp  : 2 prismatic joints (any DH constants: no link rotates).
 * Cost: the per-kind functions validate the robot and fold its constants
 * on every call (≈ 150 multiplies); the prepared form below does that once.
 * Errors: WT_E_ARG (NULL, wrong structure, invalid robot), WT_E_NONFINITE.
 * qd may be NULL (q̇ = 0); M, c, g may each be NULL (not computed).
 */
#ifndef WT_DYN_CLOSED_H
#define WT_DYN_CLOSED_H

#include "wt_dyn.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The prepared form, for a control cycle: init recognises the structure
 * (rr, rtt or pp, as above; WT_E_ARG for any other robot) and folds every
 * constant (lumped masses, moments, rotor terms, gravity in frame 0) once;
 * eval is then O(1) with no validation: ≈ 40 multiplies and one sin/cos
 * pair (rr: two; pp: none). The per-kind functions below are init + eval. */
typedef enum { WT_DYN_CLOSED_RR = 1, WT_DYN_CLOSED_RTT = 2, WT_DYN_CLOSED_PP = 3 } wt_dyn_closed_kind;

#define WT_DYN_CLOSED_DECLARE(real, sfx)                                                            \
    typedef struct {                                                                                \
        uint8_t kind;     /* wt_dyn_closed_kind; 0: not built */                                    \
        uint8_t n;                                                                                  \
        real g0[3];       /* gravity in frame 0 */                                                  \
        real rot[3];      /* gear²·J_rotor per joint (0 without WT_DYN_ROTOR) */                    \
        real th[3], d[3]; /* DH θ and d offsets */                                                  \
        real k[16];       /* the kind's lumped constants (wt_dyn_closed_impl.inc) */                \
    } wt_dyn_closed_model##sfx;
WT_DYN_CLOSED_DECLARE(float, _f32)
WT_DYN_CLOSED_DECLARE(double, _f64)

wt_status wt_dyn_closed_init_f32(wt_dyn_closed_model_f32 *m, const wt_robot *r, unsigned flags);
wt_status wt_dyn_closed_init_f64(wt_dyn_closed_model_f64 *m, const wt_robot *r, unsigned flags);
/* M (n×n), c, g at (q, q̇) (qd NULL: 0; any output NULL: skipped). q, qd
 * are not checked (the caller's are finite). WT_E_ARG for an unbuilt model. */
wt_status wt_dyn_closed_eval_f32(const wt_dyn_closed_model_f32 *m, const float q[], const float qd[], float M[],
                                 float c[], float g[]);
wt_status wt_dyn_closed_eval_f64(const wt_dyn_closed_model_f64 *m, const double q[], const double qd[],
                                 double M[], double c[], double g[]);

wt_status wt_dyn_closed_rr_f32(const wt_robot *r, unsigned flags, const float q[2], const float qd[2],
                               float M[4], float c[2], float g[2]);
wt_status wt_dyn_closed_rr_f64(const wt_robot *r, unsigned flags, const double q[2],
                               const double qd[2], double M[4], double c[2], double g[2]);

wt_status wt_dyn_closed_rtt_f32(const wt_robot *r, unsigned flags, const float q[3],
                                const float qd[3], float M[9], float c[3], float g[3]);
wt_status wt_dyn_closed_rtt_f64(const wt_robot *r, unsigned flags, const double q[3],
                                const double qd[3], double M[9], double c[3], double g[3]);

wt_status wt_dyn_closed_pp_f32(const wt_robot *r, unsigned flags, const float q[2], const float qd[2],
                               float M[4], float c[2], float g[2]);
wt_status wt_dyn_closed_pp_f64(const wt_robot *r, unsigned flags, const double q[2],
                               const double qd[2], double M[4], double c[2], double g[2]);

#ifdef __cplusplus
}
#endif
#endif
