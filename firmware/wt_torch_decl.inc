/* wt_torch_decl.inc — declarations of wt_torch.h (included twice). */

typedef struct {
    WT_SD_R work_rad;     /* w, |w| < 85° */
    WT_SD_R travel_rad;   /* γ, |γ| < 85°, > 0 push */
    int bisect;           /* 1: w = corner/2 + work_rad on two-surface seams */
} WT_SD_N(wt_torch_cfg);

typedef struct {
    WT_SD_R T[16];        /* world <- tool, row-major: columns x y z (torch axis) and p */
    WT_SD_R v[3], a[3];   /* TCP velocity, acceleration (m/s, m/s²) */
    WT_SD_R w[3], dw[3];  /* tool angular velocity (rad/s) and acceleration (rad/s²) */
    WT_SD_R work_rad;     /* the work angle used */
} WT_SD_N(wt_torch_target);

wt_status WT_SD_N(wt_torch_check)(const WT_SD_N(wt_torch_cfg) *cfg);

/* The desired tool pose and its derivatives at a seam point for (ṡ, s̈),
 * with an optional weave offset (NULL: none). */
wt_status WT_SD_N(wt_torch_target_at)(const WT_SD_N(wt_seam_point) *pt, const WT_SD_N(wt_torch_cfg) *cfg,
                                      WT_SD_R sdot, WT_SD_R sddot, const WT_SD_N(wt_weave_offset) *weave,
                                      WT_SD_N(wt_torch_target) *out);
