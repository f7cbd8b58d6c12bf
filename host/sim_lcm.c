/* sim_lcm.c — `weldtrack sim --io lcm` (sim_lcm.h). */
#include "sim_lcm.h"

#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "job.h"
#include "run.h"
#include "wt_lcm_link.h"

static volatile sig_atomic_t g_stop;
static void on_signal(int sig)
{
    (void)sig;
    g_stop = 1;
}

static void install_signals(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
}

/* The joint state after the last period: sensors + truth. */
static int fill_state(wt_sim *s, int n, wt_lcm_joint_state *js)
{
    wt_sim_sensors se;
    wt_sim_truth tr;
    int rc = wt_sim_read(s, &se);
    if (rc == 0) rc = wt_sim_truth_get(s, &tr);
    if (rc < 0) return rc;
    memset(js, 0, sizeof *js);
    js->utime = llround(se.t_s * 1e6);
    js->n_joints = n;
    for (int j = 0; j < n; ++j) {
        const int64_t c = se.counts[j];
        js->enc_counts[j] = c > INT32_MAX ? INT32_MAX : c < INT32_MIN ? INT32_MIN : (int32_t)c;
        js->q[j] = tr.q[j];
        js->qd[j] = tr.qd[j];
        js->current_A[j] = se.current_A[j];
    }
    js->has_tool_force = true;
    for (int k = 0; k < 3; ++k) js->tool_force_N[k] = se.force_N[k];
    js->normal_force_N = se.normal_force_N;
    return 0;
}

/* Voltages and brakes of a command. */
static int apply(wt_sim *s, int n, const wt_lcm_motor_cmd *c)
{
    if (c->n_joints != n) {
        cli_err("sim", "--io lcm: a motor command for %d joints; the simulated arm has %d (another robot?)",
                c->n_joints, n);
        return -EINVAL;
    }
    uint32_t brakes = 0;
    for (int j = 0; j < n; ++j)
        if (c->brake[j]) brakes |= 1u << j;
    int rc = wt_sim_set_voltages(s, c->voltage_V, n);
    if (rc == 0) rc = wt_sim_set_brakes(s, brakes);
    return rc;
}

static wt_host_job g_wp; /* the workpiece edge (the sim's curve callback reads it) */

int wt_sim_lcm_run(wt_sim *s, const wt_robot_desc *d, const wt_sim_lcm_opts *o)
{
    const int n = d->robot.n;
    if (o->workpiece) {
        wt_job_args a;
        memset(&a, 0, sizeof a);
        a.seam_spec = o->workpiece;
        a.speed_m_s = 0.01;
        char err[1024];
        if (wt_host_job_prepare(&g_wp, d, &a, err, sizeof err)) {
            cli_err("sim", "--workpiece: %s", err);
            return WT_EXIT_USAGE;
        }
        if (g_wp.spec.def.kind != WT_SEAM_CURVE) {
            cli_err("sim", "--workpiece: the edge is a planar curve ('curve shape=...'), not a %s", g_wp.spec.kind);
            return WT_EXIT_USAGE;
        }
        if (wt_run_sim_workpiece(s, &g_wp) < 0) {
            cli_err("sim", "--workpiece: the simulator refused the edge");
            return WT_EXIT_FAIL;
        }
    }
    wt_lcm_link *l;
    int rc = wt_lcm_link_open(&l, o->url, WT_LCM_BIT(WT_LCM_MOTOR_CMD));
    if (rc < 0) {
        cli_err("sim", "--io lcm: cannot open LCM on %s: %s%s", o->url ? o->url : "the default URL", strerror(-rc),
                rc == -ECONNREFUSED ? " (a bad URL, or no multicast route: see scripts/netns-run.sh)" : "");
        return WT_EXIT_FAIL;
    }
    install_signals();
    const double T = wt_sim_get_config(s)->period_s;
    const int64_t T_us = llround(T * 1e6);
    int ex = WT_EXIT_OK;
    uint64_t steps = 0, rt_overruns = 0;
    const char *why = "signal";
    if (!o->realtime) {
        int64_t last = wt_lcm_mono_us();
        const int64_t idle_us = llround(o->idle_s * 1e6);
        while (!g_stop) {
            wt_lcm_motor_cmd c;
            rc = wt_lcm_lockstep_wait_cmd(l, &c, 50000);
            if (rc == -ETIMEDOUT) {
                if (wt_lcm_mono_us() - last > idle_us) {
                    why = "idle";
                    break;
                }
                continue;
            }
            if (rc < 0) {
                cli_err("sim", "--io lcm: receiving: %s", strerror(-rc));
                ex = WT_EXIT_FAIL;
                break;
            }
            last = wt_lcm_mono_us();
            if (apply(s, n, &c) < 0) {
                ex = WT_EXIT_FAIL;
                break;
            }
            rc = wt_sim_step_period(s);
            wt_lcm_joint_state js;
            if (rc == 0) rc = fill_state(s, n, &js);
            if (rc < 0) {
                cli_err("sim", "--io lcm: simulation failed after %llu periods: %s", (unsigned long long)steps,
                        wt_sim_strerror(rc));
                ex = WT_EXIT_FAIL;
                break;
            }
            ++steps;
            rc = wt_lcm_lockstep_reply(l, &js, NULL);
            if (rc < 0) {
                cli_err("sim", "--io lcm: publishing: %s", strerror(-rc));
                ex = WT_EXIT_FAIL;
                break;
            }
        }
    } else {
        int64_t next = wt_lcm_mono_us() + T_us;
        while (!g_stop) {
            for (;;) {
                const int64_t left = next - wt_lcm_mono_us();
                if (left <= 0 || g_stop) break;
                if (wt_lcm_link_poll(l, left) < 0) break;
            }
            if (g_stop) break;
            wt_lcm_motor_cmd c;
            if (wt_lcm_take(l, WT_LCM_MOTOR_CMD, &c, NULL) == 1 && apply(s, n, &c) < 0) {
                ex = WT_EXIT_FAIL;
                break;
            }
            rc = wt_sim_step_period(s);
            wt_lcm_joint_state js;
            if (rc == 0) rc = fill_state(s, n, &js);
            if (rc < 0) {
                cli_err("sim", "--io lcm: simulation failed after %llu periods: %s", (unsigned long long)steps,
                        wt_sim_strerror(rc));
                ex = WT_EXIT_FAIL;
                break;
            }
            ++steps;
            if (wt_lcm_publish(l, WT_LCM_JOINT_STATE, &js, NULL) < 0) {
                cli_err("sim", "--io lcm: publishing failed");
                ex = WT_EXIT_FAIL;
                break;
            }
            const int64_t now = wt_lcm_mono_us();
            if (now > next + T_us) {
                ++rt_overruns;
                next = now + T_us;
            } else {
                next += T_us;
            }
        }
    }
    if (o->verbose) {
        wt_lcm_rx_stats rs;
        wt_lcm_rx_stats_get(l, WT_LCM_MOTOR_CMD, &rs);
        wt_sim_stats ss;
        wt_sim_get_stats(s, &ss);
        fprintf(stderr,
                "weldtrack sim: lcm %s: %llu periods; motor commands received %llu, lost %llu, out of order %llu, "
                "invalid %llu; clipped %llu, overruns %llu; exit: %s\n",
                o->realtime ? "realtime" : "lockstep", (unsigned long long)steps, (unsigned long long)rs.received,
                (unsigned long long)rs.lost, (unsigned long long)rs.out_of_order, (unsigned long long)rs.invalid,
                (unsigned long long)ss.clipped_inputs, (unsigned long long)rt_overruns,
                ex ? "failure" : why);
    }
    wt_lcm_link_close(l);
    if (o->workpiece) wt_host_job_free(&g_wp);
    return ex;
}
