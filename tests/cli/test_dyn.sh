#!/bin/bash
# weldtrack dyn: inverse dynamics and voltages at a state; JSON shape and values
# against hand computations from the robot files; bad input exits 2 naming the argument.
set -u
. "$(dirname "$0")/lib.sh"
PY=python3

expect_exit 0 "$WELDTRACK" dyn --help
for r in rtt rr_planar pp_gantry rp_helix ur5; do
  expect_exit 0 "$WELDTRACK" dyn --robot "$r"
  expect_exit 0 "$WELDTRACK" dyn --robot "$r" --json
done
expect_out "tau" "$WELDTRACK" dyn --robot rtt
expect_out "saturated at the supply" "$WELDTRACK" dyn --robot rtt --qdd 1000,1000,1000

# JSON has exactly the documented keys and shapes
check "json keys and shapes" $PY -c '
import json, subprocess, sys
o = json.loads(subprocess.check_output([sys.argv[1], "dyn", "--robot", "ur5", "--json",
    "--q", "0.3,-1.2,1.5,-1.9,-1.4,0.2", "--qd", "0.2,-0.1,0.3,0.1,-0.2,0.1", "--qdd", "1,0.5,-1,2,0,1"]))
for k in ("tau", "M", "c", "g", "u", "saturated"):
    assert k in o, k
n = 6
assert len(o["tau"]) == n and len(o["c"]) == n and len(o["g"]) == n and len(o["u"]) == n
assert len(o["M"]) == n and all(len(row) == n for row in o["M"])
# tau = M qdd + c + g, M symmetric
for i in range(n):
    s = o["c"][i] + o["g"][i] + sum(o["M"][i][j] * o["qdd"][j] for j in range(n))
    assert abs(s - o["tau"][i]) < 1e-9 * (1 + abs(s)), (i, s, o["tau"][i])
    for j in range(n):
        assert abs(o["M"][i][j] - o["M"][j][i]) < 1e-12
' "$WELDTRACK"

# pp_gantry at rest: the y axis carries link 1 (6 kg), link 2 (3 kg), torch
# (2.5 kg) and payload (0.2 kg) against 9.81 m/s²; M11 adds gear²·J_rotor.
check "pp_gantry gravity and mass by hand" $PY -c '
import json, subprocess, sys, math
o = json.loads(subprocess.check_output([sys.argv[1], "dyn", "--robot", "pp_gantry", "--json"]))
assert abs(o["tau"][0] - 11.7 * 9.81) < 1e-4, o["tau"]
# not exactly 0: alpha = pi/2 as a float is off by 4.4e-8 rad, times 55.9 N
assert abs(o["tau"][1]) < 1e-5, o["tau"]
J = 628.3185 ** 2 * 6e-5
assert abs(o["M"][0][0] - (11.7 + J)) < 1e-3, o["M"]
assert abs(o["M"][1][1] - (5.7 + J)) < 1e-3, o["M"]
n = json.loads(subprocess.check_output([sys.argv[1], "dyn", "--robot", "pp_gantry", "--json", "--no-ee"]))
assert abs(n["tau"][0] - 9.0 * 9.81) < 1e-4, n["tau"]
assert n["model_ee"] is False
' "$WELDTRACK"

# rtt at rest: the carriage holds 4 + 2.5 + 3 + 0.3 kg; the voltage is R/(k kM)·τ
check "rtt voltage by hand" $PY -c '
import json, subprocess, sys
o = json.loads(subprocess.check_output([sys.argv[1], "dyn", "--robot", "rtt", "--json"]))
tau = 9.8 * 9.81
assert abs(o["tau"][1] - tau) < 1e-4, o["tau"]
u = 0.8 / (628.3185 * 0.12) * tau
assert abs(o["u"][1] - u) < 1e-4, (o["u"], u)
assert o["saturated"] == [False, False, False]
# moving: back-EMF k·kw·qd and viscous friction join in
o = json.loads(subprocess.check_output([sys.argv[1], "dyn", "--robot", "rtt", "--json", "--qd", "0,0.02,0"]))
u = 0.8 / (628.3185 * 0.12) * (o["tau"][1] + 20 * 0.02 + 4) + 628.3185 * 0.12 * 0.02
assert abs(o["u"][1] - u) < 1e-4, (o["u"], u)
' "$WELDTRACK"

# bad input: exit 2, the argument named
expect_exit 2 "$WELDTRACK" dyn
expect_exit 2 "$WELDTRACK" dyn --robot nope
expect_exit 2 "$WELDTRACK" dyn --robot rtt --q 1,2
expect_err "--q: '1,2' has 2 values, expected 3" "$WELDTRACK" dyn --robot rtt --q 1,2
expect_exit 2 "$WELDTRACK" dyn --robot rtt --qd 1,nan,2
expect_err "--qd: 'nan' is not a finite number" "$WELDTRACK" dyn --robot rtt --qd 1,nan,2
expect_err "--qdd: 'inf' is not a finite number" "$WELDTRACK" dyn --robot rtt --qdd inf,0,0
expect_exit 2 "$WELDTRACK" dyn --robot rtt --qdd
expect_err "--qdd needs a value" "$WELDTRACK" dyn --robot rtt --qdd
expect_exit 2 "$WELDTRACK" dyn --robot rtt --qd-band -1
expect_err "--qd-band" "$WELDTRACK" dyn --robot rtt --qd-band -1
expect_exit 2 "$WELDTRACK" dyn --robot rtt --bogus
expect_err "unknown argument '--bogus'" "$WELDTRACK" dyn --robot rtt --bogus
expect_exit 2 "$WELDTRACK" dyn --robot rtt --robot-file robots/rtt.robot

tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
printf 'robot bad\njoint revolute\n dh 0 0 0 0\n limits -1 1\n mass -2\n' > "$tmp/bad.robot"
expect_exit 2 "$WELDTRACK" dyn --robot-file "$tmp/bad.robot"
expect_err "$tmp/bad.robot:5: mass is negative" "$WELDTRACK" dyn --robot-file "$tmp/bad.robot"
# a joint without a motor: dynamics still, u is null for it
printf 'robot free\njoint revolute\n dh 0.3 0 0 0\n limits -3 3\n mass 1\n com -0.15 0 0\n' > "$tmp/free.robot"
expect_exit 0 "$WELDTRACK" dyn --robot-file "$tmp/free.robot" --json
expect_out '"u":[null]' "$WELDTRACK" dyn --robot-file "$tmp/free.robot" --json
finish
