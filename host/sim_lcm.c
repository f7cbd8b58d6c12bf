/* sim_lcm.c — `weldtrack sim --io lcm` (sim_lcm.h). */
#include "sim_lcm.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "stopsig.h"
#include "wt_clock.h"
#include "wt_lcm_link.h"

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

/* One simulator run over LCM. */
typedef struct {
    wt_sim *s;
    int n;
    const wt_sim_lcm_opts *o;
    wt_lcm_link *l;
    uint64_t steps, rt_overruns;
    const char *why;            /* why the loop ended: "signal", "idle", "failure" */
} simlcm;

/* Advance one period and fill the joint state it ends with. 0, or -1 (said). */
static int step(simlcm *c, wt_lcm_joint_state *js)
{
    int rc = wt_sim_step_period(c->s);
    if (rc == 0) rc = fill_state(c->s, c->n, js);
    if (rc < 0) {
        cli_err("sim", "--io lcm: simulation failed after %llu periods: %s", (unsigned long long)c->steps,
                wt_sim_strerror(rc));
        return -1;
    }
    ++c->steps;
    return 0;
}

/* Lockstep: one period per motor command, answered at once. */
static int run_lockstep(simlcm *c)
{
    int64_t last = wt_mono_us();
    const int64_t idle_us = llround(c->o->idle_s * 1e6);
    while (!wt_stopsig()) {
        wt_lcm_motor_cmd cmd;
        int rc = wt_lcm_lockstep_wait_cmd(c->l, &cmd, 50000);
        if (rc == -ETIMEDOUT) {
            if (wt_mono_us() - last <= idle_us) continue;
            c->why = "idle";
            return WT_EXIT_OK;
        }
        if (rc < 0) {
            cli_err("sim", "--io lcm: receiving: %s", strerror(-rc));
            return WT_EXIT_FAIL;
        }
        last = wt_mono_us();
        wt_lcm_joint_state js;
        if (apply(c->s, c->n, &cmd) < 0 || step(c, &js) < 0) return WT_EXIT_FAIL;
        if ((rc = wt_lcm_lockstep_reply(c->l, &js, NULL)) < 0) {
            cli_err("sim", "--io lcm: publishing: %s", strerror(-rc));
            return WT_EXIT_FAIL;
        }
    }
    return WT_EXIT_OK;
}

/* Real time: a period every period_s of the wall clock with the newest command. */
static int run_realtime(simlcm *c)
{
    const int64_t T_us = llround(wt_sim_get_config(c->s)->period_s * 1e6);
    int64_t next = wt_mono_us() + T_us;
    while (!wt_stopsig()) {
        for (int64_t left; (left = next - wt_mono_us()) > 0 && !wt_stopsig();)
            if (wt_lcm_link_poll(c->l, left) < 0) break;
        if (wt_stopsig()) break;
        wt_lcm_motor_cmd cmd;
        if (wt_lcm_take(c->l, WT_LCM_MOTOR_CMD, &cmd, NULL) == 1 && apply(c->s, c->n, &cmd) < 0) return WT_EXIT_FAIL;
        wt_lcm_joint_state js;
        if (step(c, &js) < 0) return WT_EXIT_FAIL;
        if (wt_lcm_publish(c->l, WT_LCM_JOINT_STATE, &js, NULL) < 0) {
            cli_err("sim", "--io lcm: publishing failed");
            return WT_EXIT_FAIL;
        }
        const int64_t now = wt_mono_us();
        if (now > next + T_us) {
            ++c->rt_overruns;
            next = now + T_us;
        } else {
            next += T_us;
        }
    }
    return WT_EXIT_OK;
}

int wt_sim_lcm_run(wt_sim *s, const wt_robot_desc *d, const wt_sim_lcm_opts *o)
{
    int ex;
    simlcm c = { s, d->robot.n, o, NULL, 0, 0, "signal" };
    const int rc = wt_lcm_link_open(&c.l, o->url, WT_LCM_BIT(WT_LCM_MOTOR_CMD));
    if (rc < 0) {
        cli_err("sim", "--io lcm: cannot open LCM on %s: %s%s", o->url ? o->url : "the default URL", strerror(-rc),
                rc == -ECONNREFUSED ? " (a bad URL, or no multicast route: see scripts/netns-run.sh)" : "");
        return WT_EXIT_FAIL;
    }
    wt_stopsig_install(NULL);
    ex = o->realtime ? run_realtime(&c) : run_lockstep(&c);
    if (o->verbose) {
        wt_lcm_rx_stats rs;
        wt_lcm_rx_stats_get(c.l, WT_LCM_MOTOR_CMD, &rs);
        wt_sim_stats ss;
        wt_sim_get_stats(s, &ss);
        fprintf(stderr,
                "weldtrack sim: lcm %s: %llu periods; motor commands received %llu, lost %llu, out of order %llu, "
                "invalid %llu; clipped %llu, overruns %llu; exit: %s\n",
                o->realtime ? "realtime" : "lockstep", (unsigned long long)c.steps, (unsigned long long)rs.received,
                (unsigned long long)rs.lost, (unsigned long long)rs.out_of_order, (unsigned long long)rs.invalid,
                (unsigned long long)ss.clipped_inputs, (unsigned long long)c.rt_overruns, ex ? "failure" : c.why);
    }
    wt_lcm_link_close(c.l);
    return ex;
}
