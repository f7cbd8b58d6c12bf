/*
 * wt_robot.h — the robot model the control core works on.
 *
 * A serial chain of 1..WT_MAX_JOINTS joints, each revolute or prismatic, in
 * standard (distal) Denavit–Hartenberg form:
 *
 *     T_{i-1,i} = Rot_z(theta_i) · Trans_z(d_i) · Trans_x(a_i) · Rot_x(alpha_i)
 *
 * where for a revolute joint theta_i = q_i + theta_offset_rad and d_i = d_m, and
 * for a prismatic joint d_i = q_i + d_m and theta_i = theta_offset_rad. The chain
 * is    T(q) = base · T_{0,1}(q_1) · … · T_{n-1,n}(q_n) · tool.
 * Frame n is the flange; `tool` takes the flange to the tool centre point (TCP).
 *
 * Units: metres, radians, kilograms, seconds, volts, amperes, newtons. A joint
 * coordinate is in rad (revolute) or m (prismatic); "N·m | N" below means N·m
 * for a revolute joint and N for a prismatic one.
 *
 * Homogeneous transforms are float[16], row-major: T[4*r + c], so the paper's
 * element t_{rc} (1-based) is T[4*(r-1) + (c-1)], and the position is
 * (T[3], T[7], T[11]).
 *
 * The firmware never parses anything: it takes a `const wt_robot *` filled by
 * the host (host/robotfile.h parses the text format in docs/robot-file.md) or a
 * const initialiser generated from a robot file. wt_robot_validate() checks the
 * invariants every consumer relies on; call it once after filling the struct.
 *
 * Memory: sizeof(wt_robot) is a few hundred bytes; no pointers inside, so a
 * robot can be copied, compared with memcmp and placed in flash.
 */
#ifndef WT_ROBOT_H
#define WT_ROBOT_H

#include <stdint.h>
#include "wt_status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define WT_MAX_JOINTS 6

typedef enum {
    WT_JOINT_REVOLUTE = 0,
    WT_JOINT_PRISMATIC = 1
} wt_joint_type;

/* A rigid body's mass properties. com_m is in the frame the owner names;
 * inertia_kg_m2 is about the centre of mass, axes parallel to that frame,
 * ordered (Ixx, Iyy, Izz, Ixy, Ixz, Iyz) with Ixy = -∫xy dm (tensor element). */
typedef struct {
    float mass_kg;          /* >= 0 */
    float com_m[3];
    float inertia_kg_m2[6]; /* PSD, triangle inequality on the principal moments; 0 if mass is 0 */
} wt_inertial;

/* Armature-controlled DC motor with a gear, joint side.
 * Motor angle = gear · q (gear in rad/rad, or rad/m for a prismatic joint).
 * Electrical:  L di/dt = u − R i − kw · gear · qd
 * Joint force: tau = gear · kM · i − kv · qd − coulomb · sign(qd)
 * Reflected rotor inertia at the joint: rotor_inertia · gear².
 * A joint with gear == 0 has no motor (passive or not modelled). */
typedef struct {
    float R_ohm;              /* armature resistance, > 0 when a motor exists */
    float L_H;                /* armature inductance, >= 0 */
    float kM_Nm_per_A;        /* torque constant, > 0 */
    float kw_V_s_per_rad;     /* back-EMF constant, > 0 */
    float gear;               /* ratio k, != 0 when a motor exists */
    float kv;                 /* viscous friction at the joint, N·m·s/rad | N·s/m, >= 0 */
    float coulomb;            /* Coulomb friction at the joint, N·m | N, >= 0 */
    float rotor_inertia_kg_m2;/* motor-side rotor inertia, >= 0 */
    float supply_V;           /* |u| <= supply_V, > 0 when a motor exists */
    float encoder_cpr;        /* encoder counts per motor revolution, >= 0 (0: none) */
} wt_motor;

typedef struct {
    wt_joint_type type;
    float a_m;                /* DH link length */
    float alpha_rad;          /* DH link twist */
    float d_m;                /* DH offset (constant part for prismatic) */
    float theta_offset_rad;   /* DH angle (constant part for revolute) */
    float q_min, q_max;       /* joint limits, rad | m, q_min < q_max */
    float qd_max;             /* velocity limit, rad/s | m/s, > 0 */
    float q_home;             /* a safe configuration inside the limits */
    wt_inertial link;         /* link i, com in DH frame i */
    wt_motor motor;
} wt_joint;

typedef struct {
    uint8_t n;                        /* number of joints, 1..WT_MAX_JOINTS */
    wt_joint j[WT_MAX_JOINTS];
    float base[16];                   /* world <- frame 0 */
    float tool[16];                   /* flange (frame n) <- TCP */
    float work_origin[16];            /* world <- where seams without placement go */
    float gravity_m_s2[3];            /* in world */
    wt_inertial torch;                /* end effector, com in flange frame n */
    wt_inertial payload;              /* load carried, com in flange frame n */
    uint8_t task_dim;                 /* tracked Cartesian rows: 2, 3 or 6 (see below) */
    uint8_t task_rows[6];             /* which rows of (x y z rx ry rz) are tracked */
} wt_robot;
/* task_dim/task_rows: a 2-axis planar robot tracks (x, y) — rows {0, 1}; the
 * 3-axis RTT tracks (x, y, z); a 6-axis arm tracks the full pose. The host fills
 * these from the robot file (key `task`). */

/* A robot as a robot file describes it: the model and the names the file
 * gives its parts (for messages: the firmware never reads them). Filled by
 * the host's robot-file parser (host/robotfile.h); the simulator and the
 * HAL back ends take it as it is. */
#define WT_NAME_MAX 32
typedef struct wt_robot_desc {
    char name[WT_NAME_MAX];                        /* `robot NAME` */
    char joint_name[WT_MAX_JOINTS][WT_NAME_MAX];   /* optional, default "q1".."q6" */
    int joint_line[WT_MAX_JOINTS];                 /* line of each `joint`, for messages */
    wt_robot robot;
    uint8_t tool_symmetric;                        /* `tool_symmetric 0|1`: the tool (a torch) looks the same
                                                      about its z axis, so a job's spin about it is free
                                                      (host/spinplan.h). Default 1 for a six-axis pose task
                                                      with a torch (torch_mass > 0), else 0 */
} wt_robot_desc;

/* Check every invariant above (n range, finite numbers, limits ordered,
 * home inside limits, rigid base/tool, inertia PSD, motor constants sane).
 * O(n). Returns WT_OK, WT_E_NONFINITE or WT_E_ARG; *bad_joint (may be NULL)
 * gets the offending joint index or -1 for a robot-level field. */
wt_status wt_robot_validate(const wt_robot *r, int *bad_joint);

/* Helpers for limits: 1 if q_min <= q[i] <= q_max for every joint. O(n). */
int wt_robot_within_limits(const wt_robot *r, const float q[]);

#ifdef __cplusplus
}
#endif
#endif
