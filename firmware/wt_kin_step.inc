/* wt_kin_step.inc — the DH frame recursion shared by wt_kin_impl.inc and
 * wt_dyn_impl.inc (one copy of the arithmetic). Include after the scalar
 * instance (wt_real_f32.h / _f64.h) and `typedef WT_REAL real;`. Not a header.
 *
 * Frame i from frame i-1, rotations row-major 3×3 (world axes):
 *     R_i = R_{i-1} · Rot_z(θ) · Rot_x(α)
 *     o_i = o_{i-1} + R_{i-1} · (a cos θ, a sin θ, d) = o_{i-1} + a·c0 + d·z
 * where c0 is the first column of R_{i-1}·Rot_z(θ) and z the third of
 * R_{i-1}. twist = 0 means α = 0 exactly (Rot_x is the identity). Rn, on may
 * not alias Rp, op. */
#ifndef WT_KIN_STEP_SFX_DONE
#define WT_KIN_STEP_SFX_DONE
static inline void WT_SFX(kin_step)(const real Rp[9], const real op[3], real ct, real st, int twist, real ca,
                                    real sa, real a, real d, real Rn[9], real on[3])
{
    for (int r = 0; r < 3; ++r) {
        const real x = Rp[3 * r + 0], y = Rp[3 * r + 1], z = Rp[3 * r + 2];
        const real c0 = ct * x + st * y;
        const real c1 = ct * y - st * x;
        Rn[3 * r + 0] = c0;
        if (twist) {
            Rn[3 * r + 1] = ca * c1 + sa * z;
            Rn[3 * r + 2] = ca * z - sa * c1;
        } else {
            Rn[3 * r + 1] = c1;
            Rn[3 * r + 2] = z;
        }
        on[r] = op[r] + a * c0 + d * z;
    }
}

/* The same for θ = 0 exactly (a prismatic joint without a DH angle: the
 * rtt's slides): no Rot_z. */
static inline void WT_SFX(kin_step_slide)(const real Rp[9], const real op[3], int twist, real ca, real sa, real a,
                                          real d, real Rn[9], real on[3])
{
    for (int r = 0; r < 3; ++r) {
        const real x = Rp[3 * r + 0], y = Rp[3 * r + 1], z = Rp[3 * r + 2];
        Rn[3 * r + 0] = x;
        if (twist) {
            Rn[3 * r + 1] = ca * y + sa * z;
            Rn[3 * r + 2] = ca * z - sa * y;
        } else {
            Rn[3 * r + 1] = y;
            Rn[3 * r + 2] = z;
        }
        on[r] = op[r] + a * x + d * z;
    }
}
#endif
