// wt_arc.cpp — the GMAW CV power source model (sim/wt_arc.h).
#include "wt_arc.h"

#include <cmath>
#include <cstdio>

namespace {

// Seeded normal deviates: splitmix64 + Box-Muller, the same generator as
// laser's sim/wt_rng.h (not in int yet). ARC-ADAPTER: switch to
// wt_sim_rng_normal once sim/wt_rng.h is in int.
uint64_t rng_u64(uint64_t *s)
{
    uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

double rng_normal(uint64_t *s)
{
    double u = (double)(rng_u64(s) >> 11) * 0x1.0p-53;
    if (u < 1e-300) u = 1e-300;
    double v = (double)(rng_u64(s) >> 11) * 0x1.0p-53;
    return std::sqrt(-2.0 * std::log(u)) * std::cos(6.283185307179586 * v);
}

int bad(char *why, size_t whylen, const char *field, double v, const char *range)
{
    if (why && whylen) std::snprintf(why, whylen, "process: %s = %g outside %s", field, v, range);
    return -1;
}

bool in(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }

} // namespace

extern "C" {

void wt_arc_cfg_default(wt_arc_cfg *c, double wfs_m_s, double voltage_V, double ctwd_m)
{
    c->wfs_m_s = wfs_m_s;
    c->voltage_V = voltage_V;
    c->ctwd_m = ctwd_m;
    c->k_wfs_A_s_m = 1860.0;
    c->slope_A_m = -7000.0;
    c->tau_s = 0.015;
    c->ripple_A = 15.0;
    c->r_ohm = 0.01;
    c->i_min_A = 20.0;
    c->strike_max_m = 2.0 * ctwd_m;
    c->lose_m = 3.0 * ctwd_m;
    c->ignite_s = 0.02;
    c->stickout_m = ctwd_m;
    c->search_V = 48.0;
    c->touch_A = 0.5;
    c->fail_strikes = 0;
    c->seed = 0x61726331ull;
}

int wt_arc_check(const wt_arc_cfg *c, char *why, size_t whylen)
{
    if (!c) return bad(why, whylen, "cfg", 0, "(NULL)");
    if (!in(c->wfs_m_s, 1e-6, 0.5)) return bad(why, whylen, "wfs_m_s", c->wfs_m_s, "(0, 0.5] m/s");
    if (!in(c->voltage_V, 10, 50)) return bad(why, whylen, "voltage_V", c->voltage_V, "[10, 50] V");
    if (!in(c->ctwd_m, 0.005, 0.04)) return bad(why, whylen, "ctwd_m", c->ctwd_m, "[0.005, 0.04] m");
    if (!in(c->k_wfs_A_s_m, 1e-6, 1e5)) return bad(why, whylen, "k_wfs_A_s_m", c->k_wfs_A_s_m, "(0, 1e5]");
    if (!in(c->slope_A_m, -20000, -1000)) return bad(why, whylen, "slope_A_m", c->slope_A_m, "[-20000, -1000] A/m");
    if (!in(c->tau_s, 0.001, 0.1)) return bad(why, whylen, "tau_s", c->tau_s, "[0.001, 0.1] s");
    if (!in(c->ripple_A, 0, 100)) return bad(why, whylen, "ripple_A", c->ripple_A, "[0, 100] A");
    if (!in(c->r_ohm, 0, 0.1)) return bad(why, whylen, "r_ohm", c->r_ohm, "[0, 0.1] ohm");
    if (!in(c->i_min_A, 0, 100)) return bad(why, whylen, "i_min_A", c->i_min_A, "[0, 100] A");
    if (!in(c->strike_max_m, c->ctwd_m, 0.2)) return bad(why, whylen, "strike_max_m", c->strike_max_m, "[ctwd, 0.2] m");
    if (!in(c->lose_m, c->ctwd_m, 0.2)) return bad(why, whylen, "lose_m", c->lose_m, "[ctwd, 0.2] m");
    if (!in(c->ignite_s, 0, 1)) return bad(why, whylen, "ignite_s", c->ignite_s, "[0, 1] s");
    if (!in(c->stickout_m, 0.001, 0.04)) return bad(why, whylen, "stickout_m", c->stickout_m, "[0.001, 0.04] m");
    if (!in(c->search_V, 5, 200)) return bad(why, whylen, "search_V", c->search_V, "[5, 200] V");
    if (!in(c->touch_A, 0, 10)) return bad(why, whylen, "touch_A", c->touch_A, "[0, 10] A");
    return 0;
}

int wt_arc_init(wt_arc *a, const wt_arc_cfg *c, char *why, size_t whylen)
{
    if (!a) return bad(why, whylen, "state", 0, "(NULL)");
    if (wt_arc_check(c, why, whylen) != 0) return -1;
    a->cfg = *c;
    a->i_A = 0.0;
    a->t_strike_s = -1.0;
    a->burning = 0;
    a->striking = 0;
    a->lost = 0;
    a->strikes = 0;
    a->rng = c->seed;
    return 0;
}

double wt_arc_static_A(const wt_arc_cfg *c, double wfs_m_s, double ctwd_m)
{
    double wfs = wfs_m_s >= 0.0 ? wfs_m_s : c->wfs_m_s;
    double i = c->k_wfs_A_s_m * wfs + c->slope_A_m * (ctwd_m - c->ctwd_m);
    return i > c->i_min_A ? i : c->i_min_A;
}

void wt_arc_step(wt_arc *a, double dt_s, double ctwd_m, const wt_arc_cmd *cmd, wt_arc_meas *out)
{
    const wt_arc_cfg *c = &a->cfg;
    wt_arc_mode mode = cmd ? cmd->mode : WT_ARC_OFF;
    double wfs = (cmd && cmd->wfs_m_s >= 0.0) ? cmd->wfs_m_s : c->wfs_m_s;
    double vset = (cmd && cmd->voltage_V > 0.0) ? cmd->voltage_V : c->voltage_V;
    bool surface = std::isfinite(ctwd_m);
    double noise = rng_normal(&a->rng);
    out->touch = 0;

    if (mode != WT_ARC_WELD) {
        a->burning = 0;
        a->striking = 0;
        a->lost = 0;
        a->i_A = 0.0;
        out->current_true_A = 0.0;
        if (mode == WT_ARC_SEARCH) {
            out->touch = (uint8_t)(surface && ctwd_m <= c->stickout_m);
            out->current_A = out->touch ? c->touch_A : 0.0;
            out->voltage_V = out->touch ? 0.0 : c->search_V;
        } else {
            out->current_A = 0.0;
            out->voltage_V = 0.0;
        }
        out->burning = 0;
        out->strikes = a->strikes;
        return;
    }

    if (!a->burning && !a->striking && !a->lost) { // a new strike
        a->striking = 1;
        a->t_strike_s = 0.0;
        a->strikes++;
    }
    if (a->striking) {
        a->t_strike_s += dt_s;
        bool ok = surface && ctwd_m > 0.0 && ctwd_m <= c->strike_max_m && a->strikes > c->fail_strikes;
        if (ok && a->t_strike_s >= c->ignite_s) {
            a->striking = 0;
            a->burning = 1;
        }
    } else if (!(surface && ctwd_m > 0.0 && ctwd_m <= c->lose_m)) {
        a->burning = 0; // lost: no restrike by itself, until the weld is commanded off and on again
        a->lost = 1;
        a->i_A = 0.0;
    }

    if (a->burning) {
        double is = wt_arc_static_A(c, wfs, ctwd_m);
        a->i_A += (is - a->i_A) * (1.0 - std::exp(-dt_s / c->tau_s));
        double i0 = c->k_wfs_A_s_m * wfs;
        double im = a->i_A + c->ripple_A * noise;
        out->current_A = im > 0.0 ? im : 0.0;
        out->current_true_A = a->i_A;
        out->voltage_V = vset - c->r_ohm * (a->i_A - i0) + c->r_ohm * c->ripple_A * noise;
    } else {
        a->i_A = 0.0;
        out->current_A = 0.0;
        out->current_true_A = 0.0;
        // striking: open-circuit voltage (the set voltage here); lost: 0
        out->voltage_V = a->striking ? vset : 0.0;
    }
    out->burning = a->burning;
    out->strikes = a->strikes;
}

} // extern "C"
