#!/usr/bin/env python3
"""Independent decoding of weldtrack LCM traffic (the Python lcm-gen types and
the lcm wheel's bindings), compared field by field with what the C side says
it sent (JSON lines from tests/lcm/wt_lcm_tool).

  lcm_check.py log FILE EXPECT           read an LCM log with lcm.EventLog
  lcm_check.py sub URL EXPECT TIMEOUT_S  subscribe to WELDTRACK_.* on URL until
                                         every expected message arrived (or the
                                         timeout), e.g. while lcm-logplayer replays
  lcm_check.py json GOT EXPECT           compare JSON lines (e.g. from SpyCheck)

The generated types live in $WT_LCM_PY (build/gen/python). Every event must be
on a weldtrack channel (the test's probe channel WT_TEST_PROBE aside), decode with the type of its channel (the decoder checks
the fingerprint), and equal the expected message exactly (doubles bit for bit).
Exit 0 if all match, 1 otherwise (each mismatch printed).
"""
import json
import math
import os
import select
import sys
import time

sys.path.insert(0, os.environ.get("WT_LCM_PY", "build/gen/python"))
import lcm  # noqa: E402
import weldtrack  # noqa: E402

# The integration test's readiness probe for lcm-logger; skipped in logs.
PROBE = "WT_TEST_PROBE"

CHANNEL_TYPE = {
    "WELDTRACK_JOINT_STATE": weldtrack.joint_state_t,
    "WELDTRACK_MOTOR_CMD": weldtrack.motor_cmd_t,
    "WELDTRACK_CTRL_CMD": weldtrack.ctrl_cmd_t,
    "WELDTRACK_CTRL_STATUS": weldtrack.ctrl_status_t,
    "WELDTRACK_SETPOINT": weldtrack.setpoint_t,
    "WELDTRACK_HEARTBEAT": weldtrack.heartbeat_t,
}


def load_expect(path):
    with open(path) as f:
        return [json.loads(line) for line in f if line.strip()]


def decode(channel, data):
    t = CHANNEL_TYPE.get(channel)
    if t is None:
        raise ValueError(f"channel {channel} is not weldtrack's")
    m = t.decode(data)  # ValueError on a fingerprint mismatch
    fields = {}
    for name in t.__slots__:
        v = getattr(m, name)
        if isinstance(v, (bytes, bytearray)):
            v = list(v)  # a byte array: its values 0..255, as the C tool prints them
        elif isinstance(v, (list, tuple)):
            v = list(v)
        fields[name] = v
    return {"channel": channel, "type": "weldtrack." + t.__name__, "fields": fields}


def same(a, b):
    """Exact equality; bools and ints distinct; floats bit for bit (-0.0 != 0.0)."""
    if isinstance(a, list) or isinstance(b, list):
        return isinstance(a, list) and isinstance(b, list) and len(a) == len(b) and all(
            same(x, y) for x, y in zip(a, b))
    if isinstance(a, bool) or isinstance(b, bool):
        return isinstance(a, bool) and isinstance(b, bool) and a == b
    if isinstance(a, float) or isinstance(b, float):
        return float(a) == float(b) and math.copysign(1, float(a)) == math.copysign(1, float(b))
    return a == b


def compare(got, want, what):
    """got, want: lists of {"channel","type","fields"}. Returns the number of problems."""
    bad = 0
    if len(got) != len(want):
        print(f"{what}: {len(got)} messages, expected {len(want)}")
        bad += 1
    for i, (g, w) in enumerate(zip(got, want)):
        for key in ("channel", "type"):
            if g[key] != w[key]:
                print(f"{what}: message {i}: {key} {g[key]!r}, expected {w[key]!r}")
                bad += 1
        gf, wf = g["fields"], w["fields"]
        if set(gf) != set(wf):
            print(f"{what}: message {i} ({w['type']}): fields {sorted(gf)} != {sorted(wf)}")
            bad += 1
            continue
        for k in wf:
            if not same(gf[k], wf[k]):
                print(f"{what}: message {i} ({w['type']}) field {k}: {gf[k]!r}, expected {wf[k]!r}")
                bad += 1
        if bad > 20:
            print(f"{what}: too many differences, stopping")
            break
    return bad


def cmd_log(path, expect):
    want = load_expect(expect)
    got, bad = [], 0
    last_t = None
    for n, ev in enumerate(lcm.EventLog(path, "r")):
        if ev.channel == PROBE:
            continue
        if ev.eventnum != n:
            print(f"log: event {n} numbered {ev.eventnum}")
            bad += 1
        if last_t is not None and ev.timestamp < last_t:
            print(f"log: event {n} earlier than the previous one")
            bad += 1
        last_t = ev.timestamp
        try:
            got.append(decode(ev.channel, ev.data))
        except ValueError as e:
            print(f"log: event {n} on {ev.channel}: does not decode: {e}")
            bad += 1
    bad += compare(got, want, "log")
    if not bad:
        kinds = sorted({w["type"] for w in want})
        print(f"log: {len(got)} events of {len(kinds)} types decode with the Python types and match")
    return 1 if bad else 0


def cmd_sub(url, expect, timeout_s):
    want = load_expect(expect)
    lc = lcm.LCM(url)
    got, errors = [], []

    def handler(channel, data):
        try:
            got.append(decode(channel, data))
        except ValueError as e:
            errors.append(f"{channel}: {e}")

    lc.subscribe("WELDTRACK_.*", handler)
    # tell the caller we listen (the publisher starts after this line)
    print("sub: listening", flush=True)
    deadline = time.monotonic() + timeout_s
    while len(got) + len(errors) < len(want) and time.monotonic() < deadline:
        r, _, _ = select.select([lc.fileno()], [], [], max(0.0, deadline - time.monotonic()))
        if r:
            lc.handle()
    for e in errors:
        print("sub: undecodable:", e)
    bad = len(errors) + compare(got, want, "sub")
    if not bad:
        print(f"sub: received {len(got)} messages on {url}; all decode and match")
    return 1 if bad else 0


def cmd_json(got_path, expect):
    got, want = load_expect(got_path), load_expect(expect)
    bad = compare(got, want, os.path.basename(got_path))
    if not bad:
        print(f"json: {len(got)} messages match")
    return 1 if bad else 0


def main(argv):
    if len(argv) == 4 and argv[1] == "log":
        return cmd_log(argv[2], argv[3])
    if len(argv) == 5 and argv[1] == "sub":
        return cmd_sub(argv[2], argv[3], float(argv[4]))
    if len(argv) == 4 and argv[1] == "json":
        return cmd_json(argv[2], argv[3])
    print(__doc__, file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
