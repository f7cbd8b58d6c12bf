#!/usr/bin/env python3
"""Instruction-count regression gates of the Cortex-M4F control cycle
(make test: arm-ctl-check). Counts under QEMU -icount are deterministic, so
each gate is the measured value plus a small margin; a change that costs more
fails here and the gate is raised (or the cost removed) deliberately, in the
gates file, with the reason in the commit.

    check_gates.py GATES BENCH_LOG [PROFILE]

GATES lines: `RUN METRIC LIMIT  # comment`, where METRIC is
  total.p99, total.mean, ..., STAGE.p99 (setpoint, ik, law, rest)
                  from the "bench-ctl-json" lines of BENCH_LOG, or
  calls.double    calls per weld cycle of soft-float double helpers
                  (__aeabi_d*, __*df*, __aeabi_*2d), from PROFILE
  calls.libm      calls per weld cycle of libm's float functions
                  (sinf, cosf, atan2f, acosf, floorf, fmaxf, ...)
  calls.NAME      calls per weld cycle of the function NAME
PROFILE is tests/bench/qemu_prof.c's output with one section per run
(prof_on_RUN). Prints every gate with its value; exit 1 if any fails or a
value is missing."""
import json
import re
import sys

DOUBLE = re.compile(r"^(__aeabi_d\w+|__aeabi_\w*2d|__\w+df[23]|__extendsfdf2|__truncdfsf2|__float\w*df|__fix\w*df\w*)$")
LIBM = re.compile(r"^(sinf|cosf|tanf|atan2f|atanf|acosf|asinf|expf|logf|powf|floorf|ceilf|fmodf|fmaxf|fminf|"
                  r"sqrtf|hypotf|sin|cos|atan2|acos|asin|exp|log|pow|floor|ceil|fmod|sqrt)$")


def bench_values(path):
    runs = {}
    with open(path, errors="replace") as f:
        for line in f:
            if line.startswith("bench-ctl-json "):
                d = json.loads(line[len("bench-ctl-json "):])
                runs[d["run"]] = d
    return runs


def profile_calls(path):
    """{run: {function: calls per cycle}}"""
    out, cur = {}, None
    with open(path, errors="replace") as f:
        for line in f:
            m = re.match(r"qemu_prof section prof_on_(\w+):", line)
            if m:
                cur = out.setdefault(m.group(1), {})
                continue
            parts = line.split()
            if cur is not None and len(parts) == 4:
                try:
                    cur[parts[3]] = float(parts[1])
                except ValueError:
                    pass
    return out


def main():
    if len(sys.argv) not in (3, 4):
        print(__doc__)
        return 2
    gates_path, log_path = sys.argv[1], sys.argv[2]
    runs = bench_values(log_path)
    prof = profile_calls(sys.argv[3]) if len(sys.argv) == 4 else None
    bad = 0
    n = 0
    with open(gates_path) as f:
        for raw in f:
            line = raw.split("#", 1)[0].strip()
            if not line:
                continue
            run, metric, limit = line.split()
            limit = float(limit)
            n += 1
            value = None
            if metric.startswith("calls."):
                if prof is None:
                    continue  # no profile given: only the count gates
                calls = prof.get(run)
                what = metric[len("calls."):]
                if calls is not None:
                    if what == "double":
                        value = sum(v for k, v in calls.items() if DOUBLE.match(k))
                    elif what == "libm":
                        value = sum(v for k, v in calls.items() if LIBM.match(k))
                    else:
                        value = calls.get(what, 0.0)
            else:
                stage, stat = metric.split(".")
                d = runs.get(run, {}).get(stage)
                if d is not None:
                    value = d.get(stat)
            if value is None:
                print("gate %-10s %-14s <= %8g: NO VALUE (the benchmark did not report it)" % (run, metric, limit))
                bad += 1
            elif value > limit:
                print("gate %-10s %-14s <= %8g: %10.2f FAILED" % (run, metric, limit, value))
                bad += 1
            else:
                print("gate %-10s %-14s <= %8g: %10.2f ok" % (run, metric, limit, value))
    if n == 0:
        print("no gates in %s" % gates_path)
        return 1
    print("m4f gates: %s" % ("FAILED" if bad else "all within their limits"))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
