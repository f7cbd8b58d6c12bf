#!/bin/bash
# weldtrack ik / path: the paper's worked examples through the command line
# (values parsed from --json), statuses and exit codes, bad arguments named.
set -u
. "$(dirname "$0")/lib.sh"

PY=python3
[ -x "$(dirname "$0")/../../.venv/bin/python" ] && PY="$(dirname "$0")/../../.venv/bin/python"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

# jcheck DESCRIPTION FILE PYTHON-EXPR   (j = the parsed JSON; the expression must be true)
jcheck() {
  local what=$1 file=$2 expr=$3; checks=$((checks+1))
  if ! "$PY" -c "import json,sys,math; j=json.load(open(sys.argv[1])); sys.exit(0 if ($expr) else 1)" "$file" 2>"$tmp/pyerr"; then
    echo "FAIL: $what: $expr"; cat "$tmp/pyerr"; fails=$((fails+1))
  fi
}

expect_exit 0 "$WELDTRACK" ik --help
expect_exit 0 "$WELDTRACK" path --help
expect_out "--method paper" "$WELDTRACK" ik --help
expect_out "IGNORES JOINT LIMITS" "$WELDTRACK" ik --help
expect_out "Table 1" "$WELDTRACK" path --help

# ---- §3.2: iterates from (0, 0, 50), ±0.001 (q1) and ±0.01 (q2, q3)
"$WELDTRACK" ik --robot rtt --target 30,100,120 --q0 0,0,50 --method paper --json > "$tmp/a.json" 2>/dev/null
check "paper ik exits 0" test $? -eq 0
jcheck "status ok" "$tmp/a.json" 'j["status"] == "ok"'
jcheck "q(1)" "$tmp/a.json" 'abs(j["trace"][0][0]+0.600)<=1e-3 and abs(j["trace"][0][1]-120)<=1e-2 and abs(j["trace"][0][2]-100.00)<=1e-2'
jcheck "q(2)" "$tmp/a.json" 'abs(j["trace"][1][0]+0.283)<=1e-3 and abs(j["trace"][1][1]-120)<=1e-2 and abs(j["trace"][1][2]-99.47)<=1e-2'
jcheck "q(3)" "$tmp/a.json" 'abs(j["trace"][2][0]+0.292)<=1e-3 and abs(j["trace"][2][1]-120)<=1e-2 and abs(j["trace"][2][2]-104.40)<=1e-2'
jcheck "converged" "$tmp/a.json" 'abs(j["q"][0]+0.29146)<=1e-5 and abs(j["q"][1]-120)<=1e-4 and abs(j["q"][2]-104.4031)<=1e-4'
jcheck "closed form" "$tmp/a.json" 'abs(j["q"][0]-math.atan2(-30,100))<=1e-5 and abs(j["q"][2]-math.hypot(30,100))<=1e-4'
jcheck "iterations = trace rows" "$tmp/a.json" 'j["iterations"] == len(j["trace"]) == 5'
jcheck "outside the rtt limits, said" "$tmp/a.json" 'j["in_limits"] is False'
expect_out "outside the joint limits" "$WELDTRACK" ik --robot rtt --target 30,100,120 --q0 0,0,50 --method paper
expect_out "q(3)    (-0.291878, 120, 104.399)" "$WELDTRACK" ik --robot rtt --target 30,100,120 --q0 0,0,50 --method paper --trace

# ---- the singular start (0, 0, 0): reported, exit 1
expect_exit 1 "$WELDTRACK" ik --robot rtt --target 30,100,120 --q0 0,0,0 --method paper
expect_err "singular" "$WELDTRACK" ik --robot rtt --target 30,100,120 --q0 0,0,0 --method paper
"$WELDTRACK" ik --robot rtt --target 30,100,120 --q0 0,0,0 --method paper --json > "$tmp/s.json" 2>/dev/null
check "singular --json exits 1" test $? -eq 1
jcheck "singular status" "$tmp/s.json" 'j["status"] == "singular" and j["iterations"] == 0 and j["trace"] == [] and j["q"] == [0, 0, 0]'
# the robust solver respects the rtt's limits: the unit-free target is beyond them
expect_exit 1 "$WELDTRACK" ik --robot rtt --target 30,100,120 --q0 0,0,50
expect_err "joint-limit" "$WELDTRACK" ik --robot rtt --target 30,100,120 --q0 0,0,50 --method dls
"$WELDTRACK" ik --robot rtt --target 30,100,120 --json > "$tmp/l.json" 2>/dev/null
jcheck "dls joint-limit, inside the limits" "$tmp/l.json" 'j["status"] == "joint-limit" and j["in_limits"] and j["q"][1] == 1 and j["q"][2] == 1'

# ---- DLS in metres, every preset; the answer's TCP is the target
"$WELDTRACK" ik --robot rtt --target -0.3,0.5,0.7 --json > "$tmp/r.json" 2>/dev/null
jcheck "rtt dls" "$tmp/r.json" 'j["status"] == "ok" and j["error"] <= 1e-5 and abs(j["q"][1]-0.7) <= 1e-5 and abs(j["q"][2]-math.hypot(0.3,0.5)) <= 1e-5'
"$WELDTRACK" ik --robot rr_planar --target 0.5,0.3 --json > "$tmp/p.json" 2>/dev/null
jcheck "rr_planar x,y" "$tmp/p.json" 'j["status"] == "ok" and abs(j["tcp"][0]-0.5) <= 1e-5 and abs(j["tcp"][1]-0.3) <= 1e-5'
expect_exit 0 "$WELDTRACK" ik --robot pp_gantry --target 0.2,0.5,0
"$WELDTRACK" ik --robot rp_helix --target 0.08,0.1,0 --json > "$tmp/h.json" 2>/dev/null
check "rp_helix off the cylinder exits 1" test $? -eq 1
jcheck "rp_helix unreachable, best point and distance" "$tmp/h.json" 'j["status"] == "unreachable" and abs(j["error"]-0.03) <= 1e-5 and abs(j["tcp"][0]-0.05) <= 1e-5'
"$WELDTRACK" ik --robot ur5 --pose 0.4,0.1,0.3,3.14159,0,0 --json > "$tmp/u.json" 2>/dev/null
jcheck "ur5 pose" "$tmp/u.json" 'j["status"] == "ok" and j["error"] <= 1e-5 and j["error_rot"] <= 1e-5 and j["in_limits"]'
"$WELDTRACK" ik --robot ur5 --pose 0.4,0.1,0.3,3.14159,0,0 --method paper --q0 0.5,-3,1.3,0.2,-1.6,2 --json > "$tmp/u6.json" 2>/dev/null
jcheck "ur5 paper method (six T elements)" "$tmp/u6.json" 'j["status"] == "ok" and j["error"] <= 1e-4'
"$WELDTRACK" ik --robot ur5 --target 0.4,0.1,0.3 --json > "$tmp/ut.json" 2>/dev/null
jcheck "ur5 --target: position only" "$tmp/ut.json" 'j["status"] == "ok" and j["task"] == "x y z" and j["error"] <= 1e-5'
# (a position target: a full pose of the ur5 is answered by its closed form with 0 iterations)
expect_exit 1 "$WELDTRACK" ik --robot ur5 --target 0.4,0.1,0.3 --max-iter 1
expect_err "max-iterations" "$WELDTRACK" ik --robot ur5 --target 0.4,0.1,0.3 --max-iter 1
"$WELDTRACK" ik --robot ur5 --pose 0.4,0.1,0.3,3.14159,0,0 --max-iter 1 --json > "$tmp/u1.json" 2>/dev/null
jcheck "ur5 pose with --max-iter 1: the closed form" "$tmp/u1.json" 'j["status"] == "ok" and j["error"] <= 1e-5 and j["error_rot"] <= 1e-5'

# ---- bad arguments: named, exit 2
expect_exit 2 "$WELDTRACK" ik --robot rtt
expect_err "exactly one of --target" "$WELDTRACK" ik --robot rtt
expect_err "exactly one of --target" "$WELDTRACK" ik --robot rtt --target 1,2,3 --pose 1,2,3,0,0,0
expect_exit 2 "$WELDTRACK" ik --target 1,2,3
expect_err "unknown robot 'nope'" "$WELDTRACK" ik --robot nope --target 1,2,3
expect_err "--target: 'nan' is not a finite number" "$WELDTRACK" ik --robot rtt --target 1,nan,3
expect_err "--target: '1,2' has 2 values, expected x,y,z" "$WELDTRACK" ik --robot rtt --target 1,2
expect_err "--q0: '1,2' has 2 values, expected 3" "$WELDTRACK" ik --robot rtt --target 0,0.5,0.5 --q0 1,2
expect_err "--method: 'newton' is not one of paper, dls" "$WELDTRACK" ik --robot rtt --target 0,0.5,0.5 --method newton
expect_err "--tol: '-1' is not a positive number" "$WELDTRACK" ik --robot rtt --target 0,0.5,0.5 --tol -1
expect_err "--max-iter: '0' is not an integer" "$WELDTRACK" ik --robot rtt --target 0,0.5,0.5 --max-iter 0
expect_err "--pose: robot rtt tracks only x y z" "$WELDTRACK" ik --robot rtt --pose 0,0.5,0.5,0,0,0
expect_err "--pose: '1,2,3' has 3 values, expected 6" "$WELDTRACK" ik --robot ur5 --pose 1,2,3
expect_err "unknown argument '--bogus'" "$WELDTRACK" ik --robot rtt --target 0,0.5,0.5 --bogus
expect_err "--target needs a value" "$WELDTRACK" ik --robot rtt --target
expect_exit 2 "$WELDTRACK" ik --robot rtt --target 0,0.5,0.5 --q0

# ---- Table 1 through `path` (ERRATA: ±0.002 rad, ±0.01)
"$WELDTRACK" path --robot rtt --line 30,100,120:-50,-50,60 --steps 10 --q0 0,0,50 --method paper --json > "$tmp/t.json" 2>/dev/null
check "path exits 0" test $? -eq 0
jcheck "11 points" "$tmp/t.json" 'j["status"] == "ok" and [p["l"] for p in j["points"]] == list(range(11))'
jcheck "targets on the line" "$tmp/t.json" 'all(abs(p["target"][k]-(a+p["l"]*(b-a)/10))<=1e-4 for p in j["points"] for k,(a,b) in enumerate([(30,-50),(100,-50),(120,60)]))'
jcheck "converged q1, q3" "$tmp/t.json" 'all(abs(j["points"][l]["q"][0]-a)<=2e-3 and abs(j["points"][l]["q"][2]-b)<=1e-2 for l,a,b in [(1,-0.253,87.80),(2,-0.197,71.39),(3,-0.109,55.33),(4,0.050,40.05),(6,1.064,20.59),(8,2.103,39.45),(10,2.356,70.71)])'
jcheck "q2 = z" "$tmp/t.json" 'all(abs(p["q"][1]-p["target"][2])<=1e-4 for p in j["points"])'
jcheck "predictions q1(0)" "$tmp/t.json" 'all(abs(j["points"][l]["q_pred"][0]-a)<=2e-3 for l,a in [(1,-0.292),(2,-0.215),(6,0.711),(8,2.458),(10,2.429)])'
jcheck "point 0 seeded by --q0" "$tmp/t.json" 'j["points"][0]["q_pred"] == [0, 0, 50]'
jcheck "iterations and traces" "$tmp/t.json" 'all(2 <= p["iterations"] <= 6 and len(p["trace"]) == p["iterations"] for p in j["points"])'
expect_out "l=10  target (-50, -50, 60)" "$WELDTRACK" path --robot rtt --line 30,100,120:-50,-50,60 --steps 10 --q0 0,0,50 --method paper
"$WELDTRACK" path --robot ur5 --line 0.4,0.1,0.3:0.4,-0.2,0.3 --steps 6 --rot 3.14159,0,0 --json > "$tmp/ul.json" 2>/dev/null
jcheck "ur5 line with constant orientation" "$tmp/ul.json" 'j["status"] == "ok" and len(j["points"]) == 7 and all(p["error"] <= 1e-5 and p["in_limits"] for p in j["points"])'
# a line leaving the workspace stops at the first failed point, exit 1
"$WELDTRACK" path --robot rtt --line 0,0.5,0.5:0,0.5,1.5 --steps 4 --json > "$tmp/f.json" 2>/dev/null
check "path failure exits 1" test $? -eq 1
# (z = 0.5, 0.75, 1.0 = the carriage's limit, 1.25: l = 3 fails)
jcheck "stops at the failed point" "$tmp/f.json" 'j["status"] == "joint-limit" and len(j["points"]) == 4 and j["points"][-1]["status"] == "joint-limit" and j["points"][2]["status"] == "ok"'
expect_err "point l=3: joint-limit" "$WELDTRACK" path --robot rtt --line 0,0.5,0.5:0,0.5,1.5 --steps 4
# bad arguments
expect_exit 2 "$WELDTRACK" path --robot rtt --steps 10
expect_err "give exactly one of --line x,y,z:x,y,z, --seam SPEC or --seam-file F" "$WELDTRACK" path --robot rtt --steps 10
expect_err "--steps N is required" "$WELDTRACK" path --robot rtt --line 0,0.5,0.5:0,0.6,0.5
expect_err "--line: '1,2,3' is not x,y,z:x,y,z" "$WELDTRACK" path --robot rtt --line 1,2,3 --steps 2
expect_err "--line end: '4,5' has 2 values, expected 3" "$WELDTRACK" path --robot rtt --line 1,2,3:4,5 --steps 2
expect_err "--steps: '0' is not an integer" "$WELDTRACK" path --robot rtt --line 0,0.5,0.5:0,0.6,0.5 --steps 0
expect_err "--rot: robot rtt tracks only x y z" "$WELDTRACK" path --robot rtt --line 0,0.5,0.5:0,0.6,0.5 --steps 2 --rot 0,0,0
expect_err "unknown argument '--target'" "$WELDTRACK" path --robot rtt --target 1,2,3
# path along any seam (the seam issue): the IK with the predictor per point
tmpp=$(mktemp)
"$WELDTRACK" path --robot rtt --seam "helix R=0.05 b=0.01 turns=2" --steps 100 --json > "$tmpp"
checks=$((checks+1))
python3 - "$tmpp" <<'PY' || { echo "FAIL: path --seam helix on rtt"; fails=$((fails+1)); }
import json, sys
d = json.load(open(sys.argv[1]))
pts = d["points"]
assert d["status"] == "ok" and len(pts) == 101
assert all(p["status"] == "ok" and p["error"] < 2e-5 for p in pts)
assert abs(pts[-1]["s"] - 0.6286) < 1e-3
# the predictor keeps the per-point work small after the first points
assert max(p["iterations"] for p in pts[2:]) <= 4
PY
"$WELDTRACK" path --robot ur5 --seam "saddle R=0.1 r=0.05 angle=90" --torch "work=45" --steps 40 --json > "$tmpp"
checks=$((checks+1))
python3 -c "import json,sys; d=json.load(open('$tmpp')); assert d['status']=='ok' and len(d['points'])==41" || { echo "FAIL: path --seam saddle on ur5"; fails=$((fails+1)); }
rm -f "$tmpp"
expect_exit 1 "$WELDTRACK" path --robot rtt --seam "helix origin=5,0,0" --steps 10
expect_exit 2 "$WELDTRACK" path --robot rtt --seam "helix R=-1" --steps 10
expect_err "R=-1" "$WELDTRACK" path --robot rtt --seam "helix R=-1" --steps 10
expect_exit 2 "$WELDTRACK" path --robot rtt --seam "helix" --line 0,0,0:1,1,1 --steps 10
expect_exit 2 "$WELDTRACK" path --robot ur5 --seam "saddle" --rot 0,0,0 --steps 10
finish
