/*
 * wt_ik_ur.h — the closed-form inverse kinematics of the UR arm family
 * (the ur5 preset), used by wt_ik_dls_f32's cold solves (wt_ik.h) to start
 * from an exact answer instead of a random descent.
 *
 * The class, recognised from the DH table (standard DH, wt_robot.h), names
 * not looked at: six revolute joints, twists (π/2, 0, 0, π/2, −π/2, 0),
 * a1 = a4 = a5 = a6 = 0, a2 ≠ 0, a3 ≠ 0, d6 ≠ 0 (any d1..d5, any θ
 * offsets, any base and tool transforms). Joints 2, 3, 4 are parallel
 * (⟂ the arm plane at distance d2 + d3 + d4 from the base axis), and the
 * flange axis meets joint 5's at d6. With θ_i = q_i + θ0_i, the flange pose
 * F = (n s a p) in frame 0, p5 = p − d6·a, z1 = (sin θ1, −cos θ1, 0):
 *   θ1:  p5·z1 = d2 + d3 + d4               (2 solutions: the shoulder)
 *   θ5:  p·z1 = d2 + d3 + d4 + d6 cos θ5    (2: the wrist flip)
 *   θ6:  n·z1 = sin θ5 cos θ6, s·z1 = −sin θ5 sin θ6
 *   θ2, θ3, θ4: frame 4 in frame 1 from F and θ1, θ5, θ6; the planar 2R of
 *   links a2, a3 to its origin (2: the elbow), θ2 + θ3 + θ4 its x axis.
 * Up to 8 solutions. At the wrist singularity (|sin θ5| small) θ6 is free:
 * the seed's is kept.
 *
 * Float, O(1): ~10 sin/cos pairs and atan2/acos per solution set (libm: a
 * cold solve, not the control cycle).
 */
#ifndef WT_IK_UR_H
#define WT_IK_UR_H

#include <stdint.h>

#include "wt_kin.h"
#include "wt_robot.h"
#include "wt_status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    uint8_t ok;          /* 1: the robot is of the class (wt_ik_ur_init) */
    float d1, a2, a3, doff, d5, d6; /* doff = d2 + d3 + d4 */
    float th0[6];        /* DH angle offsets */
} wt_ik_ur;

/* Recognise the class and keep its constants (init time). WT_E_ARG when the
 * robot is not of it (u->ok = 0); verified at sample configurations against
 * the chain's FK (an answer reproducing each pose to 1e-4). */
wt_status wt_ik_ur_init(const wt_robot *r, wt_ik_ur *u);
/* The same without the verification: the structure only (O(1); an unbound
 * cold solve uses it, its Newton polish verifies each answer anyway). */
wt_status wt_ik_ur_recognise(const wt_robot *r, wt_ik_ur *u);

/* The solutions for the TCP pose T (world <- TCP; k: the robot's chain
 * model for its base and tool): q[i] (joint values, θ − θ0, each in
 * (−π, π]), at most 8; returns their number (0: unreachable or a shoulder
 * singularity, where the wrist centre is on joint 1's axis). q_seed: the
 * free θ6 at the wrist singularity. */
int wt_ik_ur_solve_f32(const wt_ik_ur *u, const wt_kin_model_f32 *k, const float T[16], const float q_seed[6],
                       float q[8][6]);

#ifdef __cplusplus
}
#endif

#endif
