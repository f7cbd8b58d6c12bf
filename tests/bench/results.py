#!/usr/bin/env python3
"""Collect the benchmarks of `make bench` into one JSON file (a contract:
scripts read it; keep the names).

    results.py --out build/bench/results.json \
        [--kdl build/bench/kdl.json] [--sim build/bench/sim.json] \
        [--m4f build/arm/m4f/bench-ctl.log] [--m3 build/arm/m3/bench_fixed.log]

Keys (a benchmark that did not run gives null, never a made-up number):
  m4f_instr        per run ("rtt", "ur5", "rtt_10khz", "ur5_10khz"): p50, p99,
                   max, mean instructions per weld cycle on the Cortex-M4F
                   (QEMU -icount), and "stages": setpoint, ik, law, rest, each
                   {p50, p99, max, mean}; ik_iter_mean, ik_iter_max
  m3_instr         the Cortex-M3, per robot: "q31" — the fixed-point path's
                   stages (ik_q31: the IK tracking call, law_voltage_q31: the
                   voltage law, with their float twins soft-float, *_f32), and
                   "float_soft" — the whole float cycle compiled for the M3
                   (soft float) with the same per-stage split as m4f_instr
  kdl_ratio        fk, jacobian, rnea, mass, ik_warm, ik_cold (weldtrack / KDL
                   time, ur5; < 1 is faster), and the rest the KDL bench wrote
  ik_warm_us       weldtrack's warm IK per solve along the saddle at 1 kHz
  ik_cold_success  restarts, no_restarts (random seeds; *_fixed_seed beside)
  host_cycle_us    per robot p50, p99 (the control cycle on the host)
  sim_rtf          per robot, the simulator's real-time factor
Every line is also printed as a table."""
import argparse
import json
import os
import sys


def load_json(path):
    if not path or not os.path.exists(path):
        return None
    with open(path) as f:
        return json.load(f)


def m4f_runs(path):
    if not path or not os.path.exists(path):
        return None
    runs = {}
    with open(path, errors="replace") as f:
        for line in f:
            if line.startswith("bench-ctl-json "):
                d = json.loads(line[len("bench-ctl-json "):])
                key = d.pop("run")
                total = d.pop("total")
                stages = {s: d.pop(s) for s in ("setpoint", "ik", "law", "rest")}
                runs[key] = dict(total, stages=stages, **d)
    return runs or None


def m3_stages(fixed_log, float_log):
    """The Cortex-M3 path per robot: the fixed-point stages (bench_fixed) and,
    for the whole float cycle compiled soft-float, its per-stage split (the
    M3 build of bench_ctl)."""
    out = {}
    if fixed_log and os.path.exists(fixed_log):
        with open(fixed_log, errors="replace") as f:
            for line in f:
                if line.startswith("bench-fixed-json "):
                    d = json.loads(line[len("bench-fixed-json "):])
                    d.pop("core", None)
                    out.setdefault(d.pop("robot"), {})["q31"] = d
    soft = m4f_runs(float_log)
    for run, d in (soft or {}).items():
        out.setdefault(run, {})["float_soft"] = d
    return out or None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", required=True)
    ap.add_argument("--kdl")
    ap.add_argument("--sim")
    ap.add_argument("--m4f")
    ap.add_argument("--m3")
    ap.add_argument("--m3-float")
    a = ap.parse_args()
    kdl = load_json(a.kdl) or {}
    sim = load_json(a.sim) or {}
    res = {
        "m4f_instr": m4f_runs(a.m4f),
        "m3_instr": m3_stages(a.m3, a.m3_float),
        "kdl_ratio": kdl.get("kdl_ratio"),
        "ik_warm_us": kdl.get("ik_warm_us"),
        "ik_cold_success": kdl.get("ik_cold_success"),
        "host_cycle_us": kdl.get("host_cycle_us"),
        "sim_rtf": sim.get("sim_rtf"),
        "details": {
            "kdl_ns": kdl.get("kdl_ns"),
            "ik_warm": kdl.get("ik_warm"),
            "ik_cold_us": kdl.get("ik_cold_us"),
            "kdl_version": kdl.get("kdl_version"),
            "sim_rtf_wall": sim.get("sim_rtf_wall"),
            "sim_us_per_step": sim.get("sim_us_per_step"),
        },
    }
    os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
    with open(a.out, "w") as f:
        json.dump(res, f, indent=2)
        f.write("\n")
    print("== benchmark results (%s)" % a.out)
    m = res["m4f_instr"] or {}
    if m:
        print("  Cortex-M4F instructions per weld cycle (p50 / p99 / mean):")
        for k, v in m.items():
            st = v["stages"]
            print("    %-10s %6d / %6d / %6d   setpoint %5d/%5d  ik %5d/%5d  law %5d/%5d  rest %5d/%5d" % (
                k, v["p50"], v["p99"], v["mean"], st["setpoint"]["p50"], st["setpoint"]["p99"], st["ik"]["p50"],
                st["ik"]["p99"], st["law"]["p50"], st["law"]["p99"], st["rest"]["p50"], st["rest"]["p99"]))
    for robot, v in (res["m3_instr"] or {}).items():
        q = v.get("q31")
        if q:
            print("  Cortex-M3 %-10s fixed point: IK %d (soft float %d), voltage law %d (soft float %d)" % (
                robot, q["ik_q31"], q["ik_f32"], q["law_voltage_q31"], q["law_voltage_f32"]))
        fs = v.get("float_soft")
        if fs:
            st = fs["stages"]
            print("  Cortex-M3 %-10s float cycle, soft float: %d / %d   setpoint %d  ik %d/%d  law %d  rest %d" % (
                robot, fs["p50"], fs["p99"], st["setpoint"]["p50"], st["ik"]["p50"], st["ik"]["p99"],
                st["law"]["p50"], st["rest"]["p50"]))
    for key in ("kdl_ratio", "ik_warm_us", "ik_cold_success", "host_cycle_us", "sim_rtf"):
        print("  %-16s %s" % (key, json.dumps(res[key])))
    return 0


if __name__ == "__main__":
    sys.exit(main())
