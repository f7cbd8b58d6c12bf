#!/bin/bash
# weldtrack dyn: inverse dynamics and voltages at a state; JSON shape and values
# against hand computations from the robot files; bad input exits 2 naming the argument.
set -u
. "$(dirname "$0")/lib.sh"
PY=python3
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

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

# Hand checks against the numbers in the robot files themselves (parsed here,
# independently of the C reader).
cat > "$tmp/wt_robot_values.py" <<'PYEOF'
import re
def values(path):
    """robot-level keys and a list of per-joint dicts, numbers only"""
    top, joints = {}, []
    for line in open(path):
        line = line.split("#")[0].split()
        if not line: continue
        k, v = line[0], line[1:]
        if k == "joint": joints.append({}); continue
        try: nums = [float(x) for x in v]
        except ValueError: continue
        (joints[-1] if joints else top)[k] = nums
    return top, joints
PYEOF

# pp_gantry at rest: the y axis carries link 1, link 2, torch and payload
# against gravity; M11 adds gear²·J_rotor.
check "pp_gantry gravity and mass by hand" env PYTHONPATH="$tmp" $PY -c '
import json, subprocess, sys
from wt_robot_values import values
top, j = values("robots/pp_gantry.robot")
m1, m2 = j[0]["mass"][0], j[1]["mass"][0]
mee = top["torch_mass"][0] + top["payload_mass"][0]
g = -top["gravity"][1]
o = json.loads(subprocess.check_output([sys.argv[1], "dyn", "--robot", "pp_gantry", "--json"]))
assert abs(o["tau"][0] - (m1 + m2 + mee) * g) < 1e-4, o["tau"]
# not exactly 0: alpha = pi/2 as a float is off by 4.4e-8 rad, times ~60 N
assert abs(o["tau"][1]) < 1e-5, o["tau"]
Jr = [jj["motor"][4] ** 2 * jj["rotor_inertia"][0] for jj in j]
assert abs(o["M"][0][0] - (m1 + m2 + mee + Jr[0])) < 1e-3, o["M"]
assert abs(o["M"][1][1] - (m2 + mee + Jr[1])) < 1e-3, o["M"]
n = json.loads(subprocess.check_output([sys.argv[1], "dyn", "--robot", "pp_gantry", "--json", "--no-ee"]))
assert abs(n["tau"][0] - (m1 + m2) * g) < 1e-4, n["tau"]
assert n["model_ee"] is False
' "$WELDTRACK"

# rtt at rest: the carriage holds itself, the arm, the torch and the wire; the
# voltage is R/(k kM)·τ; moving, back-EMF k·kw·q̇ and friction join in.
check "rtt voltage by hand" env PYTHONPATH="$tmp" $PY -c '
import json, subprocess, sys
from wt_robot_values import values
top, j = values("robots/rtt.robot")
R, L, kM, kw, k = j[1]["motor"]
kv, tc = j[1]["friction"]
tau = (j[1]["mass"][0] + j[2]["mass"][0] + top["torch_mass"][0] + top["payload_mass"][0]) * 9.81
o = json.loads(subprocess.check_output([sys.argv[1], "dyn", "--robot", "rtt", "--json"]))
assert abs(o["tau"][1] - tau) < 1e-4, o["tau"]
assert abs(o["u"][1] - R / (k * kM) * tau) < 1e-4, o["u"]
assert o["saturated"] == [False, False, False]
o = json.loads(subprocess.check_output([sys.argv[1], "dyn", "--robot", "rtt", "--json", "--qd", "0,0.02,0"]))
u = R / (k * kM) * (o["tau"][1] + kv * 0.02 + tc) + k * kw * 0.02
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

printf 'robot bad\njoint revolute\n dh 0 0 0 0\n limits -1 1\n mass -2\n' > "$tmp/bad.robot"
expect_exit 2 "$WELDTRACK" dyn --robot-file "$tmp/bad.robot"
expect_err "$tmp/bad.robot:5: mass is negative" "$WELDTRACK" dyn --robot-file "$tmp/bad.robot"
# a joint without a motor: dynamics still, u is null for it
printf 'robot free\njoint revolute\n dh 0.3 0 0 0\n limits -3 3\n mass 1\n com -0.15 0 0\n' > "$tmp/free.robot"
expect_exit 0 "$WELDTRACK" dyn --robot-file "$tmp/free.robot" --json
expect_out '"u":[null]' "$WELDTRACK" dyn --robot-file "$tmp/free.robot" --json
finish
