/*
 * wt_wpdef.h — the actual workpiece and the joint geometry as plain data:
 * what the simulator's workpiece model (sim/wt_workpiece.h) builds its
 * surfaces from. The text forms (--workpiece, joint= keys, their defaults
 * and ranges) are host/wpspec.h's; the model is docs/seam-tracking.md §1.
 */
#ifndef WT_SIM_WPDEF_H
#define WT_SIM_WPDEF_H

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    WT_JOINT_FILLET = 0,
    WT_JOINT_LAP,
    WT_JOINT_BUTT,
    WT_JOINT_VGROOVE,
    WT_JOINT_SURFACES,
    WT_JOINT_KIND_COUNT
} wt_joint_kind;

typedef struct {
    wt_joint_kind kind;
    double angle_rad;      /* fillet: included angle of the plates; vgroove: of the V */
    double gap_m;          /* butt, vgroove: root gap, >= 0 */
    double thickness_m;    /* lap: upper plate; butt: plate; vgroove: groove depth; > 0 */
} wt_joint_def;

typedef struct {
    double offset_m[3];
    double rot_rad[3];               /* rotation vector, rad (given in degrees) */
    double bow_m, bow_lat_m;         /* sagittas, m (signed) */
    double wave_m, wave_len_m;       /* lateral sine: amplitude, wavelength */
    double wave_v_m, wave_v_len_m;   /* vertical sine */
    double gap_m;                    /* root-gap change at the end, m */
} wt_wp_def;

/* "fillet", "lap", "butt", "vgroove", "surfaces"; "unknown" otherwise. */
const char *wt_joint_kind_str(wt_joint_kind k);

#ifdef __cplusplus
}
#endif
#endif
