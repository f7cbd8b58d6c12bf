/* seam_run.inc — the sampling loop of `weldtrack seam`, written once for
 * both precisions (included twice by cmd_seam.c with N, R, SPEC_INIT, WCFG,
 * RUN_FN defined). */
static int RUN_FN(const wt_seamspec *sp, const seam_opts *o)
{
    static N(wt_seam) sm;
    static N(wt_travel) tr;
    const unsigned cap = 1u << 18;
    N(wt_seam_node) *tab = malloc(cap * sizeof *tab);
    if (!tab) { cli_err("seam", "out of memory"); return WT_EXIT_FAIL; }
    char err[600];
    if (SPEC_INIT(sp, &sm, tab, cap, err, sizeof err)) {
        cli_err("seam", "%s: %s", o->seam_arg, err);
        free(tab);
        return WT_EXIT_USAGE;
    }
    if (o->overlap > 0 && !N(wt_seam_is_closed)(&sm)) {
        cli_err("seam", "--overlap %g: only a closed seam can be welded past its start", o->overlap);
        free(tab);
        return WT_EXIT_USAGE;
    }
    const N(wt_travel_limits) lim = { (R)o->speed, (R)o->accel, (R)o->jerk };
    wt_status st = N(wt_travel_plan_seam)(&tr, &lim, &sm, (R)o->overlap);
    if (st != WT_OK) {
        cli_err("seam", "cannot plan the travel: %s", wt_status_str(st));
        free(tab);
        return WT_EXIT_FAIL;
    }
    const double L = (double)N(wt_seam_length)(&sm), total = (double)tr.total_s;
    const double T = o->has_duration ? o->duration : total;
    const double nrows_d = floor(T / o->dt + 1e-9) + 1;
    if (nrows_d > 5e6) {
        cli_err("seam", "--dt %g over %g s gives %.3g rows (more than 5e6): use a larger --dt", o->dt, T, nrows_d);
        free(tab);
        return WT_EXIT_USAGE;
    }
    /* rows at k·dt, and a last one at exactly T when T is not on the grid */
    const long ngrid = (long)nrows_d;
    const int extra = T - (double)(ngrid - 1) * o->dt > 1e-9 * o->dt;
    const long nrows = ngrid + extra;
    const uint32_t nseg = N(wt_seam_segments)(&sm);
    if (o->fmt == FMT_SUMMARY) {
        N(wt_seam_point) p0, p1;
        N(wt_seam_eval)(&sm, 0, &p0);
        N(wt_seam_eval)(&sm, (R)L, &p1);
        printf("seam %s (%s): length %.9g m, %s, %u segment%s, %u table nodes\n", sp->kind,
               wt_seam_kind_str(sp->def.kind), L, N(wt_seam_is_closed)(&sm) ? "closed" : "open", nseg,
               nseg == 1 ? "" : "s", N(wt_seam_nodes_used)(&sm));
        printf("start (%.6g, %.6g, %.6g) m, end (%.6g, %.6g, %.6g) m%s\n", (double)p0.p_m[0], (double)p0.p_m[1],
               (double)p0.p_m[2], (double)p1.p_m[0], (double)p1.p_m[1], (double)p1.p_m[2],
               sp->has_placement ? "" : " (workpiece frame: no placement keys)");
        if (sp->points) {
            char fit[1024];
            wt_points_describe(sp->points, fit, sizeof fit);
            printf("%s\n", fit);
        }
        printf("travel %.6g m/s (accel %.6g m/s², jerk %.6g m/s³): total %.9g s, ramp %.6g s, peak %.6g m/s\n",
               o->speed, o->accel, o->jerk, total,
               (double)(2 * tr.seg[0].tj_s + tr.seg[0].ta_s), (double)tr.seg[0].v_peak_m_s);
        printf("torch: work %.6g deg%s, travel %.6g deg; %s%s\n", sp->torch.work_rad * 180 / M_PI,
               sp->torch.bisect ? " from the bisector" : "", sp->torch.travel_rad * 180 / M_PI,
               o->weave_arg ? "weave " : "no weave", o->weave_arg ? o->weave_arg : "");
        printf("%ld samples at dt %g s (--csv or --json to print them)\n", nrows, o->dt);
        free(tab);
        return WT_EXIT_OK;
    }
    jw_t jw;
    if (o->fmt == FMT_CSV) {
        printf("%s\n", SEAM_COLUMNS);
    } else {
        jw_init(&jw, stdout);
        jw_obj(&jw);
        jw_key(&jw, "seam"); jw_obj(&jw);
        jw_key(&jw, "kind"); jw_str(&jw, wt_seam_kind_str(sp->def.kind));
        jw_key(&jw, "length_m"); jw_num(&jw, L);
        jw_key(&jw, "closed"); jw_bool(&jw, N(wt_seam_is_closed)(&sm));
        jw_key(&jw, "placement"); jw_bool(&jw, sp->has_placement);
        jw_key(&jw, "nodes"); jw_int(&jw, N(wt_seam_nodes_used)(&sm));
        if (sp->points) {
            const wt_points_fit *f = sp->points;
            jw_key(&jw, "fit"); jw_obj(&jw);
            jw_key(&jw, "source"); jw_str(&jw, f->source);
            jw_key(&jw, "rows"); jw_int(&jw, f->n_rows);
            jw_key(&jw, "duplicates"); jw_int(&jw, f->n_dup);
            jw_key(&jw, "spans"); jw_int(&jw, (long)f->nspans);
            jw_key(&jw, "corners"); jw_int(&jw, f->n_corners);
            jw_key(&jw, "dev_max_m"); jw_num(&jw, f->dev_max_m);
            jw_key(&jw, "dev_max_row"); jw_int(&jw, f->dev_max_row);
            jw_key(&jw, "dev_rms_m"); jw_num(&jw, f->dev_rms_m);
            jw_key(&jw, "blend_cut_max_m"); jw_num(&jw, f->blend_cut_max_m);
            jw_key(&jw, "planar"); jw_bool(&jw, f->planar);
            jw_key(&jw, "angle_dev_max_rad"); if (f->has_angles) jw_num(&jw, f->ang_dev_max_rad); else jw_null(&jw);
            jw_end(&jw);
        }
        jw_key(&jw, "segments"); jw_arr(&jw);
        for (uint32_t k = 0; k < nseg; ++k) {
            R s0, len;
            int link;
            N(wt_seam_segment)(&sm, k, &s0, &len, &link);
            jw_obj(&jw);
            jw_key(&jw, "s0_m"); jw_num(&jw, (double)s0);
            jw_key(&jw, "length_m"); jw_num(&jw, (double)len);
            jw_key(&jw, "link"); jw_bool(&jw, link);
            jw_end(&jw);
        }
        jw_end(&jw);
        jw_end(&jw);
        jw_key(&jw, "travel"); jw_obj(&jw);
        jw_key(&jw, "speed_m_s"); jw_num(&jw, o->speed);
        jw_key(&jw, "accel_m_s2"); jw_num(&jw, o->accel);
        jw_key(&jw, "jerk_m_s3"); jw_num(&jw, o->jerk);
        jw_key(&jw, "total_s"); jw_num(&jw, total);
        jw_end(&jw);
        jw_key(&jw, "precision"); jw_str(&jw, sizeof(R) == 4 ? "f32" : "f64");
        jw_key(&jw, "columns"); jw_arr(&jw);
        {
            char cols[] = SEAM_COLUMNS, *save = NULL;
            for (char *c = strtok_r(cols, ",", &save); c; c = strtok_r(NULL, ",", &save)) jw_str(&jw, c);
        }
        jw_end(&jw);
        jw_key(&jw, "rows"); jw_arr(&jw);
    }
    for (long k = 0; k < nrows; ++k) {
        const double t = k < ngrid ? (double)k * o->dt : T;
        N(wt_travel_state) ts;
        N(wt_seam_point) pt;
        N(wt_seam_motion) mo;
        st = N(wt_travel_eval)(&tr, (R)t, &ts);
        if (st == WT_OK) st = N(wt_seam_eval)(&sm, ts.s_m, &pt);
        if (st == WT_OK) st = N(wt_seam_motion_at)(&pt, ts.sd_m_s, ts.sdd_m_s2, &mo);
        R p[3], v[3], a[3];
        if (st == WT_OK) {
            N(wt_weave_offset) wo;
            st = N(wt_weave_eval)(WCFG(o), (R)t, ts.s_m, ts.sd_m_s, ts.sdd_m_s2, (R)L, &wo);
            if (st == WT_OK) st = N(wt_weave_apply)(&pt, ts.sd_m_s, ts.sdd_m_s2, &wo, p, v, a);
        }
        if (st != WT_OK) {
            if (o->fmt == FMT_JSON) { jw_end(&jw); jw_end(&jw); jw_finish(&jw); }
            cli_err("seam", "evaluation failed at t = %g s: %s", t, wt_status_str(st));
            free(tab);
            return WT_EXIT_FAIL;
        }
        const double row[25] = { t, (double)ts.s_m, (double)p[0], (double)p[1], (double)p[2],
                                 (double)pt.t[0], (double)pt.t[1], (double)pt.t[2],
                                 (double)pt.n[0], (double)pt.n[1], (double)pt.n[2],
                                 (double)pt.b[0], (double)pt.b[1], (double)pt.b[2],
                                 (double)pt.kappa_per_m, (double)pt.tau_per_m,
                                 (double)v[0], (double)v[1], (double)v[2],
                                 (double)a[0], (double)a[1], (double)a[2],
                                 (double)mo.w[0], (double)mo.w[1], (double)mo.w[2] };
        if (o->fmt == FMT_CSV) {
            for (int i = 0; i < 25; ++i) printf(i ? ",%.12g" : "%.12g", row[i]);
            putchar('\n');
        } else {
            jw_num_arr(&jw, row, 25);
        }
    }
    if (o->fmt == FMT_JSON) {
        jw_end(&jw);
        jw_end(&jw);
        jw_finish(&jw);
    }
    free(tab);
    return WT_EXIT_OK;
}
