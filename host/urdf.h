/*
 * urdf.h — robots from URDF: a serial chain of a URDF file (parsed by
 * Debian's liburdfdom) converted to the DH robot file of docs/robot-file.md,
 * so the kinematics and dynamics code needs no other joint model.
 *
 * The chain runs from link `base` to link `tip` (fixed joints composed into
 * the neighbouring frames; floating, planar and mimic joints refused). With
 * A_i the axis of moving joint i (a line: the joint origin and its axis at
 * q = 0, in the base link's frame), the standard DH frames are built from the
 * common normals (docs/robot-file.md, "From URDF"):
 *   frame i (1 ≤ i < n): z_i = A_{i+1} (its signed URDF axis, so q is the URDF
 *     joint value exactly), origin o_i on A_{i+1} at the foot of the common
 *     normal from A_i, x_i along it (skew axes); intersecting axes: o_i = the
 *     intersection, x_i = ±(z_{i−1} × z_i) (the sign keeping x_i·x_{i−1} ≥ 0);
 *     parallel axes: the normal through o_{i−1} (d_i = 0); coincident: x_{i−1};
 *   frame 0: z_0 = A_1, origin the base origin projected onto A_1, x_0 = x_1;
 *   frame n: z_n ∥ A_n, origin the tip origin projected onto A_n, x_n = x_{n−1}.
 * Then θ_i, d_i, a_i, α_i follow from consecutive frames, `base` = the
 * base link ← frame 0, `tool` = frame n ← tip link (· the --tool pose).
 * Inertials: every link rigidly attached to moving link i (its child link and
 * the links hanging from it by fixed joints, the tip's included) is lumped
 * into link i, transformed into DH frame i (parallel axis theorem); the links
 * before the first joint are the ground. Moving joints off the chain (a
 * gripper finger) are frozen at q = 0, their links lumped the same way, and
 * listed in a comment.
 * Limits: lower/upper (continuous: ±2π, said in a comment), velocity;
 * effort in a comment. Motors and friction: commented defaults to fill in.
 *
 * Host only (C++ inside, C interface). Errors: -1 and one line in err.
 */
#ifndef WT_HOST_URDF_H
#define WT_HOST_URDF_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Convert; *text (malloc'd, the caller frees) is the robot file. tool: NULL
 * or x y z (m) rx ry rz (rotation vector, rad), tip link ← TCP. */
int wt_urdf_to_robotfile(const char *path, const char *base, const char *tip, const double *tool, char **text,
                         char *err, size_t errlen);

#ifdef __cplusplus
}
#endif
#endif
