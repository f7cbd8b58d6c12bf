/* wt_seam_decl.inc — the types and functions of wt_seam.h, written once with
 * WT_SD_R (the scalar) and WT_SD_N(name) (the _f32/_f64 suffix). Included
 * twice by wt_seam.h; include wt_seam.h, never this file. Units: m, rad, s. */

/* Callback surface: φ(x), ∇φ(x) and the Hessian (row-major 3×3) at x
 * (workpiece frame). Must return WT_OK and finite values, or a failure status
 * that is passed on. Called a bounded number of times per eval (see header). */
typedef wt_status (*WT_SD_N(wt_surface_fn))(const void *ctx, const WT_SD_R x[3], WT_SD_R *f,
                                            WT_SD_R grad[3], WT_SD_R hess[9]);

/* One implicit surface, workpiece frame (see wt_surface_kind). */
typedef struct {
    wt_surface_kind kind;
    WT_SD_R p_m[3];        /* PLANE a point; SPHERE centre; CYLINDER axis point; CONE apex;
                              ELLIPSE/SUPERELLIPSE centre (z ignored) */
    WT_SD_R dir[3];        /* PLANE normal; CYLINDER/CONE axis (any length > 0, normalised) */
    WT_SD_R radius_m;      /* SPHERE, CYLINDER: > 0 */
    WT_SD_R half_angle_rad;/* CONE: (0, π/2) */
    WT_SD_R semi_m[2];     /* ELLIPSE, SUPERELLIPSE: semi-axes a, b > 0 */
    WT_SD_R rot_rad;       /* ELLIPSE, SUPERELLIPSE: rotation of the a axis from x */
    WT_SD_R exponent;      /* SUPERELLIPSE: n in [4, 32] */
    int flip;              /* nonzero: use −φ (the outward side reversed) */
    WT_SD_N(wt_surface_fn) fn; /* CALLBACK */
    const void *ctx;       /* CALLBACK: passed to fn */
    WT_SD_R fd_step_m;     /* CALLBACK: step of the Hessian differences; 0 = 1e-3 m (f32), 1e-4 m (f64) */
} WT_SD_N(wt_surface);

typedef struct {
    WT_SD_R A_m[3], B_m[3];
    WT_SD_R normal[3];     /* reference normal (e_B, ns); zero = default */
} WT_SD_N(wt_seam_line_def);

typedef struct {
    int three_points;      /* 1: P1 → P2 → P3; 0: centre/normal/radius/start/sweep */
    WT_SD_R P1_m[3], P2_m[3], P3_m[3];
    WT_SD_R centre_m[3];
    WT_SD_R normal[3];     /* axis; the sweep is counter-clockwise about it when > 0 */
    WT_SD_R ref[3];        /* zero-angle direction (projected into the plane); zero = default */
    WT_SD_R radius_m, start_rad, sweep_rad;   /* |sweep| in (0, 4π] */
} WT_SD_N(wt_seam_arc_def);

typedef struct {
    WT_SD_R radius_m;      /* R > 0 */
    WT_SD_R pitch_m;       /* b: axial advance per turn (any sign, 0 = a circle) */
    WT_SD_R start_rad;     /* φ0 */
    WT_SD_R turns;         /* > 0, used when length_m == 0 */
    WT_SD_R length_m;      /* > 0 overrides turns */
    WT_SD_R l_m[3];        /* the paper's offset: p = p(φ) − l */
    int right_handed;      /* 0: the ERRATA form (R cos φ, bφ/2π, R sin φ); 1: z mirrored */
} WT_SD_N(wt_seam_helix_def);

typedef struct {
    WT_SD_N(wt_surface) shape; /* ELLIPSE, SUPERELLIPSE or CALLBACK (extruded along z) */
    WT_SD_R start_m[2];    /* start point guess (x, y), projected onto the curve */
    int dir;               /* +1 counter-clockwise around f < 0 seen from +z, −1 clockwise */
    WT_SD_R length_m;      /* 0: closed curve (must close); > 0: open, this long */
} WT_SD_N(wt_seam_curve_def);

typedef struct {
    WT_SD_N(wt_surface) s1, s2; /* s1: the reference surface (ns), s2: the second */
    WT_SD_R start_m[3];    /* start point guess, projected onto both */
    int dir;               /* +1: tangent ∝ ∇φ2 × ∇φ1, −1 reversed */
    WT_SD_R length_m;      /* 0: closed (must close); > 0: open, this long */
} WT_SD_N(wt_seam_isect_def);

typedef struct {
    WT_SD_R R_main_m, r_branch_m; /* 0 < r < R */
    WT_SD_R angle_rad;     /* β between the pipe axes, [5°, 90°] */
    WT_SD_R offset_m;      /* e: branch axis offset along y, |e| + r < R */
    int dir;               /* +1: branch on the left (+us), −1 reversed */
} WT_SD_N(wt_seam_saddle_def);

typedef struct {
    WT_SD_N(wt_surface) surf; /* the surface welded over */
    WT_SD_R normal[3];     /* normal of the cutting planes (unit after init) */
    WT_SD_R first_m;       /* plane k: normal·x = first + k·spacing */
    WT_SD_R spacing_m;     /* != 0 */
    int count;             /* 1 … WT_SEAM_MAX_PASSES */
    WT_SD_R travel[3];     /* bound direction (⊥ normal after projection) */
    WT_SD_R from_m, to_m;  /* bounds travel·x = from, = to (from != to) */
    WT_SD_R seed_m[3];     /* guess of pass 0's start point */
} WT_SD_N(wt_seam_passes_def);

/* A seam fitted to points (host/seam_points.h fits the table): quintic spans
 * by arc length (wt_spline.h), split into pieces at corners the user chose to
 * stop at (corner=split); the time law stops at the piece ends. */
typedef struct {
    const WT_SD_N(wt_spline_span) *spans; /* the caller's table, valid while the seam is used */
    uint32_t nspans;
    uint32_t nseg;                /* pieces, 1 … WT_SEAM_MAX_SEG */
    uint32_t seg_span0[WT_SEAM_MAX_SEG]; /* first span of piece k: seg_span0[0] = 0, increasing */
    int outward;                  /* 1: ns = −e_N (a pipe-like curve, needs κ > 0); 0: ns = normal ⊥ t */
    WT_SD_R normal[3];            /* reference normal when outward = 0 (non-zero) */
    int planar;                   /* 1: the curve lies in a plane ⊥ plane_n: signed-curvature frame */
    WT_SD_R plane_n[3];
} WT_SD_N(wt_seam_points_def);

/* A seam definition: what the host parser (host/seamspec.h) fills. */
typedef struct {
    wt_seam_kind kind;
    union {
        WT_SD_N(wt_seam_line_def) line;
        WT_SD_N(wt_seam_arc_def) arc;
        WT_SD_N(wt_seam_helix_def) helix;
        WT_SD_N(wt_seam_curve_def) curve;
        WT_SD_N(wt_seam_isect_def) isect;
        WT_SD_N(wt_seam_saddle_def) saddle;
        WT_SD_N(wt_seam_passes_def) passes;
        WT_SD_N(wt_seam_points_def) points;
    } u;
    WT_SD_R step_m;        /* traced kinds: node spacing, 0 = WT_SEAM_DEFAULT_STEP_M */
    WT_SD_R place[16];     /* world <- workpiece, rigid, row-major */
} WT_SD_N(wt_seam_def);

/* A table node: a point on the curve, workpiece frame. */
typedef struct {
    WT_SD_R p_m[3];
} WT_SD_N(wt_seam_node);

/* A segment of a traced seam (one for CURVE/ISECT/SADDLE, 2·count−1 for PASSES). */
typedef struct {
    WT_SD_R s0_m, length_m;
    uint32_t node0, nodes;     /* table[node0 … node0+nodes−1] */
    WT_SD_R plane_n[3], plane_d; /* PASSES: the segment's plane n·x = d (surface 2) */
    int8_t dir;
    uint8_t is_link;
} WT_SD_N(wt_seam_seg);

/* An initialised seam (wt_seam_init). Fields are read-only for callers;
 * use the accessors below. */
typedef struct {
    WT_SD_N(wt_seam_def) def;  /* normalised copy */
    uint8_t ready, closed, traced, planar, has_corner;
    WT_SD_R length_m;
    WT_SD_R Rw[9], pw[3];      /* placement: rotation and translation */
    /* analytic kinds */
    WT_SD_R a_c[3], a_e0[3], a_e1[3], a_k[3], a_R, a_sgn, a_th0; /* arc (line: a_c = A, a_e0 = t, a_k = normal) */
    WT_SD_R h_w, h_c, h_h;     /* helix */
    /* traced kinds */
    WT_SD_N(wt_surface) s1, s2;
    WT_SD_R step_m, side, bfix[3], tol_m;
    uint32_t nseg;
    WT_SD_N(wt_seam_seg) seg[WT_SEAM_MAX_SEG];
    WT_SD_N(wt_seam_node) *table;
    uint32_t cap, used;
} WT_SD_N(wt_seam);

/* The geometry at one arc length (world frame). */
typedef struct {
    WT_SD_R s_m;
    WT_SD_R p_m[3];
    WT_SD_R t[3], n[3], b[3];   /* e_T, e_N, e_B */
    WT_SD_R kappa_per_m, tau_per_m;   /* κ (signed on planar kinds), τ */
    WT_SD_R dkappa_per_m2, dtau_per_m2; /* dκ/ds, dτ/ds */
    WT_SD_R d2p[3], d3p[3];     /* d²p/ds², d³p/ds³ (1/m, 1/m²) */
    WT_SD_R ns[3], us[3];       /* torch reference: surface normal, ns × t */
    WT_SD_R dW[3], ddW[3];      /* angular velocity of [t us ns] per unit s and d/ds */
    WT_SD_R side;               /* +1/−1: which side of us the second surface is on */
    WT_SD_R corner_rad, dcorner, ddcorner; /* two-surface seams; 0 otherwise */
    uint8_t has_corner, is_link;
    uint16_t segment;
    WT_SD_R taught_rad[2];      /* POINTS: taught (work, travel) angle offsets, rad; 0 otherwise */
    WT_SD_R dtaught[2], ddtaught[2]; /* their s-derivatives (rad/m, rad/m²) */
} WT_SD_N(wt_seam_point);

/* Time derivatives at (ṡ, s̈). */
typedef struct {
    WT_SD_R v[3], a[3];         /* ẋ*, ẍ* (m/s, m/s²) */
    WT_SD_R w[3], dw[3];        /* trihedral ω (rad/s), ω̇ (rad/s²) */
    WT_SD_R wW[3], dwW[3];      /* torch reference frame W: ω, ω̇ */
} WT_SD_N(wt_seam_motion);

/* Fill def with the defaults of `kind` (the demo seams: helix R=0.05 b=0.01
 * turns=2; saddle R=0.1 r=0.05 angle=90°; …; identity placement, step 0). */
wt_status WT_SD_N(wt_seam_def_default)(WT_SD_N(wt_seam_def) *def, wt_seam_kind kind);

/* Validate and prepare; traced kinds trace into table[0 … cap−1] (may be
 * NULL/0 for LINE, ARC, HELIX). See the header for statuses and costs. */
wt_status WT_SD_N(wt_seam_init)(WT_SD_N(wt_seam) *sm, const WT_SD_N(wt_seam_def) *def,
                                WT_SD_N(wt_seam_node) *table, uint32_t cap);

/* Geometry at arc length s. */
wt_status WT_SD_N(wt_seam_eval)(const WT_SD_N(wt_seam) *sm, WT_SD_R s_m, WT_SD_N(wt_seam_point) *out);

/* ẋ*, ẍ*, ω, ω̇ at the point for ṡ (m/s) and s̈ (m/s²). O(1). */
wt_status WT_SD_N(wt_seam_motion_at)(const WT_SD_N(wt_seam_point) *pt, WT_SD_R sdot, WT_SD_R sddot,
                                     WT_SD_N(wt_seam_motion) *out);

/* Residuals of a world point against the seam's surfaces (traced kinds):
 * r[i] = φi(x)/|∇φi(x)| (≈ distance, m), segment seg's surfaces. n = number
 * written (2), 0 for analytic kinds. For tests and diagnostics. */
wt_status WT_SD_N(wt_seam_residual)(const WT_SD_N(wt_seam) *sm, uint32_t seg, const WT_SD_R x_world[3],
                                    WT_SD_R r[2], int *n);

/* Evaluate one surface at a workpiece point: φ, ∇φ, Hessian. */
wt_status WT_SD_N(wt_surface_eval)(const WT_SD_N(wt_surface) *sf, const WT_SD_R x[3], WT_SD_R *f,
                                   WT_SD_R g[3], WT_SD_R H[9]);

/* Accessors. */
WT_SD_R WT_SD_N(wt_seam_length)(const WT_SD_N(wt_seam) *sm);       /* m; 0 if not ready */
int WT_SD_N(wt_seam_is_closed)(const WT_SD_N(wt_seam) *sm);
uint32_t WT_SD_N(wt_seam_segments)(const WT_SD_N(wt_seam) *sm);    /* >= 1 when ready */
/* Segment k: start s, length, whether it is a linking move. */
wt_status WT_SD_N(wt_seam_segment)(const WT_SD_N(wt_seam) *sm, uint32_t k, WT_SD_R *s0_m, WT_SD_R *len_m,
                                   int *is_link);
uint32_t WT_SD_N(wt_seam_nodes_used)(const WT_SD_N(wt_seam) *sm);
