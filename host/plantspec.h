/*
 * plantspec.h — the plant's model errors: a simulated arm that differs from the
 * controller's model (issue 11 §2; docs/run.md, "Model errors").
 *
 * The controller is built from the robot file as written; the simulator gets
 * a PERTURBED COPY of that robot description (and two simulator settings),
 * so a run measures how the control law copes with a real arm that is not
 * its model. Host only (stdio-free, but uses the host's number parser).
 *
 * Spec: space-separated KEY=VALUE words (`--plant "mass=1.3 friction=2"`):
 *
 *   mass=F[,F…]      link masses × F (one factor for every link, or one per
 *                    link in joint order; the torch and payload are not links)
 *   inertia=F[,F…]   link inertias about their centres of mass × F
 *   friction=F       viscous and Coulomb friction × F, every joint
 *   coulomb=F[,F…]   Coulomb friction only × F (after friction=)
 *   viscous=F[,F…]   viscous friction only × F (after friction=)
 *   stiction=R       static friction R × Coulomb, R in [1, 10]: a joint at
 *                    rest breaks away only above R·τc (sim stiction_ratio)
 *   kt=F[,F…]        motor torque constant k_M × F (the back-EMF constant
 *                    k_ω is kept: a weakened magnet seen by the current loop)
 *   payload=KG       the payload's mass in the plant, kg in [0, 100) (the
 *                    controller keeps the robot file's; COM and inertia kept)
 *   noise=SIGMA      encoder count noise σ, counts in [0, 100] (quantisation
 *                    at the robot file's encoder resolution is ALWAYS
 *                    simulated: floor(gear·q·cpr/2π), read every period)
 *
 * Factors F are in [0.1, 10]. Unknown keys, repeated keys, junk, NaN and
 * out-of-range values are errors naming the word.
 */
#ifndef WT_HOST_PLANTSPEC_H
#define WT_HOST_PLANTSPEC_H

#include <stddef.h>

#include "robotfile.h"
#include "sim.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    double mass[WT_MAX_JOINTS], inertia[WT_MAX_JOINTS];
    double coulomb[WT_MAX_JOINTS], viscous[WT_MAX_JOINTS], kt[WT_MAX_JOINTS];
    double stiction;          /* >= 1 */
    double payload_kg;        /* < 0: the robot file's */
    double noise_counts;      /* >= 0 */
    int n_per_joint;          /* the longest per-joint list given (checked against the robot) */
    int any;                  /* something differs from the model */
    char spec[256];           /* the spec as given (for the summary) */
} wt_plantspec;

/* The identity plant (every factor 1, no payload change, no noise). */
void wt_plantspec_default(wt_plantspec *p);

/* Parse a spec (see the top). -1 with one line in err. */
int wt_plantspec_parse(const char *spec, wt_plantspec *p, char *err, size_t errlen);

/* out = in with the plant's changes (out may be in). -1 with a message if a
 * per-joint list does not match the robot's joint count or the result is
 * not a valid robot. */
int wt_plantspec_apply_robot(const wt_plantspec *p, const wt_robot_desc *in, wt_robot_desc *out, char *err,
                         size_t errlen);

/* The simulator settings of the plant: stiction_ratio, encoder noise. */
void wt_plantspec_apply_sim(const wt_plantspec *p, wt_sim_config *c);

#ifdef __cplusplus
}
#endif
#endif
