/* wt_seam_points.inc — the POINTS kind of wt_seam_impl.inc (fitted spline
 * spans, wt_spline.h): init and the jets at one arc length. Included by
 * wt_seam_impl.inc after its helpers and `assemble`; not a header. */

#define PDEF WT_SFX(wt_seam_points_def)

static uint32_t find_seg(const SEAM *sm, real s);

static wt_status points_init(SEAM *sm)
{
    PDEF *d = &sm->def.u.points;
    if (!d->spans || d->nspans == 0 || d->nseg < 1 || d->nseg > WT_SEAM_MAX_SEG) return WT_E_ARG;
    if (!v_finite(d->normal, 3) || !v_finite(d->plane_n, 3)) return WT_E_NONFINITE;
    if (d->seg_span0[0] != 0) return WT_E_ARG;
    for (uint32_t k = 0; k + 1 < d->nseg; ++k)
        if (!(d->seg_span0[k + 1] > d->seg_span0[k])) return WT_E_ARG;
    if (d->seg_span0[d->nseg - 1] >= d->nspans) return WT_E_ARG;
    real end;
    wt_status st = WT_SFX(wt_spline_check)(d->spans, d->nspans, &end);
    if (st != WT_OK) return st;
    if (r_abs(d->spans[0].s0_m) > WT_C(1e-9)) return WT_E_ARG;
    if (!d->outward && !(v_unit(d->normal) > ZERO)) return WT_E_ARG;
    if (d->planar && !(v_unit(d->plane_n) > ZERO)) return WT_E_ARG;
    for (uint32_t k = 0; k < d->nseg; ++k) {
        SSEG *g = &sm->seg[k];
        const uint32_t a = d->seg_span0[k], b = k + 1 < d->nseg ? d->seg_span0[k + 1] : d->nspans;
        g->s0_m = d->spans[a].s0_m;
        g->length_m = (b < d->nspans ? d->spans[b].s0_m : end) - g->s0_m;
        g->node0 = a;
        g->nodes = b - a;
        g->dir = 1;
        g->is_link = 0;
        if (!(g->length_m > ZERO)) return WT_E_ARG;
    }
    sm->nseg = d->nseg;
    sm->length_m = end;
    sm->planar = (uint8_t)(d->planar ? 1 : 0);
    if (d->planar) v_copy(sm->bfix, d->plane_n);
    return WT_OK;
}

static wt_status points_point(const SEAM *sm, real s, SPT *out)
{
    const PDEF *d = &sm->def.u.points;
    const uint32_t k = find_seg(sm, s);
    const SSEG *g = &sm->seg[k];
    WT_SFX(wt_spline_jet) q;
    wt_status st = WT_SFX(wt_spline_eval)(d->spans + g->node0, g->nodes, s, &q);
    if (st != WT_OK) return st;
    jet J;
    jet_clear(&J);
    v_copy(J.p, q.p);
    v_copy(J.d1, q.d1);
    v_copy(J.d2, q.d2);
    v_copy(J.d3, q.d3);
    v_copy(J.d4, q.d4);
    J.planar = sm->planar;
    v_copy(J.bfix, sm->bfix);
    real g0[3], g1[3], g2[3];
    if (d->outward) { /* ns = −e_N = −p''/|p''| */
        v_scale(g0, q.d2, -ONE);
        v_scale(g1, q.d3, -ONE);
        v_scale(g2, q.d4, -ONE);
    } else { /* ns = r⊥t/|r⊥t|: g = r − (r·t)t and its s-derivatives */
        const real *r = d->normal;
        const real a0 = v_dot(r, q.d1), a1 = v_dot(r, q.d2), a2 = v_dot(r, q.d3);
        for (int i = 0; i < 3; ++i) {
            g0[i] = r[i] - a0 * q.d1[i];
            g1[i] = -a1 * q.d1[i] - a0 * q.d2[i];
            g2[i] = -a2 * q.d1[i] - 2 * a1 * q.d2[i] - a0 * q.d3[i];
        }
    }
    if ((st = WT_SFX(wt_unit_jet)(g0, g1, g2, J.n, J.n1, J.n2)) != WT_OK) return st;
    assemble(sm, &J, s, ONE, 0, k, out);
    for (int i = 0; i < 2; ++i) {
        out->taught_rad[i] = q.ang[i];
        out->dtaught[i] = q.dang[i];
        out->ddtaught[i] = q.ddang[i];
    }
    return WT_OK;
}

#undef PDEF
