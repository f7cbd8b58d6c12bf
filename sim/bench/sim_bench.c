/* sim_bench — real-time factor of lockstep simulation for every preset at
 * 1 kHz control with 0.1 ms physics steps (the defaults), the arm driven by
 * slow sinusoidal voltages (motors, friction and rotor inertia on).
 * Targets: >= 100x real time for the 2-3 axis robots (issue 16), >= 10x for ur5.
 * A benchmark, not a test: it prints numbers and always exits 0 unless the
 * simulator fails.
 *
 *   sim_bench [--dt S] [--torch-body]   other physics steps / the end effector
 *                                       as an ODE body of its own on a fixed
 *                                       joint (not merged into link n)
 *   sim_bench --per-link                a body per link, hinges and sliders
 *                                       (no cylindrical base: sim.h)
 *   sim_bench --robot NAME              one preset only (for profiling)
 *   sim_bench --json PATH               also write {"sim_rtf": {robot: RTF(cpu)}, …}
 *                                       (make bench merges it into
 *                                       build/bench/results.json) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "robotfile.h"
#include "sim.h"

static double clock_s(clockid_t id)
{
    struct timespec t;
    clock_gettime(id, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int main(int argc, char **argv)
{
    wt_sim_config cfg;
    wt_sim_config_default(&cfg);
    cfg.brakes_engaged_at_start = 0; /* the arm moves */
    const char *only = NULL, *json = NULL;
    for (int i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "--torch-body")) cfg.merge_end_effector = 0;
        else if (!strcmp(argv[i], "--per-link")) cfg.cylindrical_base = 0;
        else if (!strcmp(argv[i], "--dt") && i + 1 < argc) cfg.dt_s = atof(argv[++i]);
        else if (!strcmp(argv[i], "--robot") && i + 1 < argc) only = argv[++i];
        else if (!strcmp(argv[i], "--json") && i + 1 < argc) json = argv[++i];
        else { fprintf(stderr, "usage: sim_bench [--dt S] [--torch-body] [--per-link] [--robot NAME] [--json PATH]\n"); return 2; }
    }
    const long spp = (long)(cfg.period_s / cfg.dt_s + 0.5);
    printf("sim benchmark: lockstep, period 1 ms, physics step %g ms%s%s (machine may be shared)\n", cfg.dt_s * 1e3,
           cfg.merge_end_effector ? "" : ", torch + payload as a body of its own on a fixed joint",
           cfg.cylindrical_base ? "" : ", a body per link (no cylindrical base)");
    printf("  %-10s %6s %8s %8s %9s %8s %8s %9s\n", "robot", "joints", "sim_s", "wall_s", "us/step", "RTF",
           "cpu_s", "RTF(cpu)");
    int fails = 0, ran = 0;
    char js_rtf[1024] = "", js_wall[1024] = "", js_us[1024] = "";
    for (int p = 0; wt_robot_preset_names[p]; ++p) {
        const char *name = wt_robot_preset_names[p];
        if (only && strcmp(only, name)) continue;
        ++ran;
        wt_robot_desc d;
        char err[512];
        if (wt_robot_preset(name, &d, err, sizeof err)) { fprintf(stderr, "%s\n", err); return 1; }
        wt_sim *s;
        if (wt_sim_create(&d, &cfg, &s, err, sizeof err)) { fprintf(stderr, "%s\n", err); return 1; }
        const int n = d.robot.n;
        const double T = n > 3 ? 1.0 : 2.0;
        const long periods = (long)(T / 1e-3);
        double best = 1e30, best_cpu = 1e30;
        for (int rep = 0; rep < 7; ++rep) {
            const double t0 = clock_s(CLOCK_MONOTONIC), c0 = clock_s(CLOCK_THREAD_CPUTIME_ID);
            for (long k = 0; k < periods; ++k) {
                double u[WT_MAX_JOINTS];
                const double t = (double)k * 1e-3;
                for (int i = 0; i < n; ++i) u[i] = 0.05 * d.robot.j[i].motor.supply_V * sin(2 * M_PI * 0.5 * t + i);
                wt_sim_set_voltages(s, u, n);
                if (wt_sim_step_period(s)) { fprintf(stderr, "%s: step failed\n", name); ++fails; break; }
            }
            const double w = clock_s(CLOCK_MONOTONIC) - t0, cpu = clock_s(CLOCK_THREAD_CPUTIME_ID) - c0;
            if (w < best) best = w;
            if (cpu < best_cpu) best_cpu = cpu;
        }
        printf("  %-10s %6d %8.2f %8.3f %9.2f %7.1fx %8.3f %8.1fx\n", name, n, T, best,
               best / ((double)periods * (double)spp) * 1e6, T / best, best_cpu, T / best_cpu);
        const char *sep = js_rtf[0] ? ", " : "";
        snprintf(js_rtf + strlen(js_rtf), sizeof js_rtf - strlen(js_rtf), "%s\"%s\": %.2f", sep, name, T / best_cpu);
        snprintf(js_wall + strlen(js_wall), sizeof js_wall - strlen(js_wall), "%s\"%s\": %.2f", sep, name, T / best);
        snprintf(js_us + strlen(js_us), sizeof js_us - strlen(js_us), "%s\"%s\": %.3f", sep, name,
                 best_cpu / ((double)periods * (double)spp) * 1e6);
        wt_sim_destroy(s);
    }
    if (!ran) {
        fprintf(stderr, "sim_bench: no preset named '%s'\n", only);
        return 2;
    }
    printf("  targets: >= 100x (2-3 axes), >= 10x (ur5); best of 7 runs each; RTF(cpu) uses this\n"
           "  thread's CPU time, less sensitive to other load on a shared machine\n");
    if (json) {
        FILE *f = fopen(json, "w");
        if (!f) { fprintf(stderr, "sim_bench: cannot write %s\n", json); return 1; }
        fprintf(f, "{\"sim_rtf\": {%s}, \"sim_rtf_wall\": {%s}, \"sim_us_per_step\": {%s}, \"sim_dt_s\": %g}\n", js_rtf,
                js_wall, js_us, cfg.dt_s);
        fclose(f);
    }
    return fails ? 1 : 0;
}
