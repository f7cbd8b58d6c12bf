/*
 * wt_dynref.h — independent double-precision references for the dynamics and
 * control tests (host only), written without the firmware's RNEA:
 *
 *  - world frames of a chain from the textbook DH product;
 *  - M(q) = Σ_bodies m J_vᵀJ_v + J_ωᵀ (R I Rᵀ) J_ω + diag(gear² J_rotor), from
 *    the geometric Jacobian of every body's COM (energy form of M);
 *  - the potential energy V(q) and G = ∂V/∂q by central differences;
 *  - c(q, q̇) by the Christoffel symbols of M, with ∂M/∂q by central
 *    differences;
 *  - a plant for closed-loop tests: the rigid-body dynamics of the TRUE model
 *    (wt_dyn_*_f64 with WT_DYN_TRUE — itself checked against KDL and the
 *    references above), Coulomb + viscous friction at the joints, and the DC
 *    motors' electrical equation L di/dt = u − R i − k_ω·gear·q̇, integrated by
 *    RK4 at a fine step while the voltage is held (zero-order hold).
 *
 * Flags are wt_dyn.h's WT_DYN_EE / WT_DYN_ROTOR.
 */
#ifndef WT_DYNREF_H
#define WT_DYNREF_H

#include "wt_dyn.h"

/* F[k] = world <- DH frame k, k = 0..n; F[n+1] = world <- TCP. */
void wt_ref_frames(const wt_robot *r, const double q[], double F[][16]);

/* Energy-form mass matrix, n×n row-major. */
void wt_ref_mass(const wt_robot *r, unsigned flags, const double q[], double M[]);

/* Potential energy V = −Σ m g·p_COM (J). */
double wt_ref_potential(const wt_robot *r, unsigned flags, const double q[]);

/* G = ∂V/∂q (central differences, step h). */
void wt_ref_gravity_fd(const wt_robot *r, unsigned flags, const double q[], double h, double g[]);

/* c_i = Σ_jk (∂M_ij/∂q_k − ½ ∂M_jk/∂q_i) q̇_j q̇_k (central differences, step h). */
void wt_ref_coriolis_fd(const wt_robot *r, unsigned flags, const double q[], const double qd[],
                        double h, double c[]);

/* ---------------------------------------------------------------- plant */

typedef struct {
    const wt_robot *r;
    wt_dyn_model_f64 model; /* the true model: WT_DYN_TRUE */
    int n;
    double t_s;
    double q[WT_MAX_JOINTS], qd[WT_MAX_JOINTS], i_A[WT_MAX_JOINTS];
    double qdd[WT_MAX_JOINTS]; /* at the last derivative evaluation */
    /* external joint force added to the motors (e.g. a disturbance), held */
    double tau_ext[WT_MAX_JOINTS];
} wt_plant;

/* At rest in the motors' steady state for zero voltage: i = 0. Returns 0. */
int wt_plant_init(wt_plant *p, const wt_robot *r, const double q0[], const double qd0[]);

/* Set the currents to the steady state that holds gravity at the current
 * q with q̇ = 0 (so a test can start without a gravity transient). */
void wt_plant_hold_gravity(wt_plant *p);

/* Advance by T seconds with the voltages u held, in `sub` RK4 substeps.
 * Returns 0, or -1 if the mass matrix became singular or a value non-finite. */
int wt_plant_run(wt_plant *p, const double u_V[], double T, int sub);

#endif
