#!/bin/bash
# Issue 18: the torch is axisymmetric — 5-D tasks with the spin about the
# torch axis chosen by the spin planner (host/spinplan.h).
#   - kr5arc (tests/data/spin/kr5arc.robot: a KUKA-class arm, A4 ±165°,
#     A6 ±350°, 45° swan-neck torch, tool_symmetric 1): a pipe saddle at a
#     45° work angle, a one-turn helix and a full circle on a plate are
#     refused before anything moves with spin=fixed ("joint-limit") and
#     welded with the spin free (the robot's default) at 10 mm/s within
#     RMS <= 0.05 mm, max <= 0.2 mm, torch-axis error <= 1 mrad RMS (true
#     TCP from the simulator); the circle's spin unwinds the whole turn.
#   - from the run's CSV: the spin profile is continuous (per-cycle step and
#     second difference bounded) and every joint within its vel_max.
#   - spin=fixed reproduces today's numbers: the ur5 (tool_symmetric 0)
#     default and --torch spin=fixed give the same CSV, cycle for cycle.
#   - spin=DEG turns the torch by a constant angle; ur5 with spin=free;
#     the ur5's two-turn demo helix (a wrist_1 windup the spin cannot undo,
#     docs/seams.md §torch spin) is refused cleanly, naming the point.
#   - ik --pose … --spin free|DEG; path --seam with the spin free; bad input
#     exits 2.
set -u
. "$(dirname "$0")/lib.sh"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
KR=$ROOT/tests/data/spin/kr5arc.robot
PY=python3

json_check() { # FILE 'python expression over d' DESCRIPTION
  checks=$((checks+1))
  if ! $PY -c "import json,sys; d=json.load(open('$1')); sys.exit(0 if ($2) else 1)"; then
    echo "FAIL: $3: $2 -- $(cat "$1")"; fails=$((fails+1))
  fi
}
run_json() { # NAME WANT_EXIT ARGS...  -> $tmp/NAME.json
  local name=$1 want=$2; shift 2
  "$WELDTRACK" run "$@" --quiet --json > "$tmp/$name.json" 2> "$tmp/$name.err"
  local rc=$?
  checks=$((checks+1))
  if [ $rc -ne "$want" ]; then echo "FAIL: run $name exit $rc (want $want): $(cat "$tmp/$name.err") $(cat "$tmp/$name.json")"; fails=$((fails+1)); fi
}
KEYS="['spin_min_deg','spin_max_deg','axis_err_rms_rad','axis_err_max_rad','min_limit_margin_rad','min_manipulability']"

# ---- kr5arc: refused with the spin fixed, welded with it free
SADDLE="saddle R=0.1 r=0.05 angle=90"
HELIX="helix R=0.05 b=0.01 turns=1 origin=0.8,0,0.3"
CIRCLE="arc R=0.05 sweep=360"
i=0
for c in "saddle|$SADDLE|work=45" "helix|$HELIX|work=60" "circle|$CIRCLE|work=0"; do
  IFS='|' read -r n seam tq <<< "$c"
  run_json ${n}_fixed 1 --robot-file "$KR" --seam "$seam" --torch "$tq spin=fixed" --speed 0.01
  json_check $tmp/${n}_fixed.json "d['status']=='refused' and 'joint-limit' in d['reason'] and d['cycles']==0" "kr5arc $n refused with spin=fixed"
  json_check $tmp/${n}_fixed.json "all(k in d and d[k] is None for k in $KEYS)" "kr5arc $n refusal: the issue-18 keys null"
  # the robot file's default (tool_symmetric 1) is the free spin
  out=(); [ $n = circle ] && out=(--out "$tmp/circle_out")
  run_json ${n}_free 0 --robot-file "$KR" --seam "$seam" --torch "$tq" --speed 0.01 "${out[@]}"
  json_check $tmp/${n}_free.json "d['status']=='completed' and d['faults']==[]" "kr5arc $n completes with the spin free"
  json_check $tmp/${n}_free.json "d['pos_err_rms_m'] <= 5e-5 and d['pos_err_max_m'] <= 2e-4" "kr5arc $n position error"
  json_check $tmp/${n}_free.json "d['axis_err_rms_rad'] <= 1e-3 and d['axis_err_max_rad'] < 0.01" "kr5arc $n torch-axis error"
  json_check $tmp/${n}_free.json "d['speed_err_rel'] <= 0.01 and d['weld_time_s'] > 25" "kr5arc $n travel speed, whole seam"
  json_check $tmp/${n}_free.json "d['min_limit_margin_rad'] > 0.05 and d['min_manipulability'] > 0.01 and d['spin_min_deg'] <= d['spin_max_deg']" "kr5arc $n margins and spin range"
done
# the circle's travel direction turns a whole turn about the vertical torch:
# the planned spin takes it back (a fixed spin winds the wrist, refused above)
json_check $tmp/circle_free.json "300 <= d['spin_max_deg'] - d['spin_min_deg'] <= 420" "kr5arc circle: the spin unwinds the turn"

# ---- the run's CSV: the spin profile continuous, joints within vel_max
checks=$((checks+1))
if ! $PY - "$tmp/circle_out/run.csv" "$KR" "$tmp/circle_free.json" <<'EOF'
import csv, json, math, sys, re
rows = list(csv.DictReader(open(sys.argv[1])))
vmax = [float(m) for m in re.findall(r'^\s*vel_max\s+(\S+)', open(sys.argv[2]).read(), re.M)]
summ = json.load(open(sys.argv[3]))
psi = [float(r['spin_rad']) for r in rows]
step = max(abs(b - a) for a, b in zip(psi, psi[1:]))
# as a function of s while welding (the time law's ramps are not the
# profile's): psi interpolated at every 1 mm of s, its second difference —
# a kink of the profile (dpsi/ds jumping by J rad/m) shows as J * 1 mm, the
# profile's own curvature (psi'' of a few 100 rad/m^2) as < 1e-3
ws = [(float(r['s']), float(r['spin_rad'])) for r in rows if r['phase'] == 'weld']
grid, j = [], 0
for k in range(int(ws[0][0] * 1000) + 1, int(ws[-1][0] * 1000)):
    s = k / 1000.0
    while ws[j + 1][0] < s: j += 1
    (s0, p0), (s1, p1) = ws[j], ws[j + 1]
    grid.append(p0 + (p1 - p0) * (s - s0) / (s1 - s0) if s1 > s0 else p0)
d2 = max(abs(c - 2 * b + a) for a, b, c in zip(grid, grid[1:], grid[2:]))
qd = max(abs(float(r['qd%d' % j])) / vmax[j] for r in rows for j in range(6))
weld = [p for p, r in zip(psi, rows) if r['phase'] == 'weld']
lo, hi = math.degrees(min(weld)), math.degrees(max(weld))
ok = step < 5e-4 and d2 < 5e-3 and qd < 1.0 and abs(lo - summ['spin_min_deg']) < 1 and abs(hi - summ['spin_max_deg']) < 1
print('spin step %.3g rad/cycle, 2nd difference at 1 mm %.3g, max |qd|/vel_max %.3f, weld spin %.2f..%.2f deg (summary %.2f..%.2f)'
      % (step, d2, qd, lo, hi, summ['spin_min_deg'], summ['spin_max_deg']))
sys.exit(0 if ok else 1)
EOF
then echo "FAIL: circle CSV: spin profile continuity / joint speeds"; fails=$((fails+1)); fi

# ---- spin=fixed reproduces today's numbers (ur5: tool_symmetric 0)
U5=(--robot ur5 --seam "$SADDLE" --speed 0.01 --duration 6)
"$WELDTRACK" run "${U5[@]}" --torch "work=45" --quiet --out "$tmp/u_def" > /dev/null 2>&1
"$WELDTRACK" run "${U5[@]}" --torch "work=45 spin=fixed" --quiet --out "$tmp/u_fix" > /dev/null 2>&1
"$WELDTRACK" run "${U5[@]}" --torch "work=45 spin=0" --quiet --out "$tmp/u_0" > /dev/null 2>&1
strip() { cut -d, -f1-20,22- "$1"; } # all but cycle_us (the host's timing)
check "ur5 spin=fixed: the same cycles as the default" cmp <(strip $tmp/u_def/run.csv) <(strip $tmp/u_fix/run.csv)
check "ur5 spin=0: the same cycles as spin=fixed" cmp <(strip $tmp/u_0/run.csv) <(strip $tmp/u_fix/run.csv)
check "ur5 spin=fixed: spin 0 in every row" $PY -c "
import csv,sys; sys.exit(0 if all(float(r['spin_rad'])==0 for r in csv.DictReader(open('$tmp/u_fix/run.csv'))) else 1)"

# ---- spin=DEG: a constant turn about the torch axis
run_json u_deg 0 "${U5[@]}" --torch "work=45 spin=30" --out "$tmp/u_deg"
json_check $tmp/u_deg.json "d['status']=='stopped' and abs(d['spin_min_deg']-30)<1e-4 and abs(d['spin_max_deg']-30)<1e-4" "ur5 spin=30: the spin range is 30 deg"
json_check $tmp/u_deg.json "d['pos_err_rms_m'] <= 5e-5 and d['axis_err_rms_rad'] <= 1e-3" "ur5 spin=30 tracks"
check "ur5 spin=30: the CSV's spin 30 deg while welding" $PY -c "
import csv,math,sys; r=[float(x['spin_rad']) for x in csv.DictReader(open('$tmp/u_deg/run.csv')) if x['phase']=='weld']
sys.exit(0 if r and all(abs(v-math.radians(30))<1e-6 for v in r) else 1)"

# ---- the ur5 with the spin free; its two-turn demo helix is refused cleanly
run_json u_free 0 --robot ur5 --seam "$SADDLE" --torch "work=45 spin=free" --speed 0.01 --duration 12
json_check $tmp/u_free.json "d['status']=='stopped' and d['faults']==[] and d['pos_err_rms_m'] <= 5e-5 and d['axis_err_rms_rad'] <= 1e-3" "ur5 saddle with the spin free"
run_json u_helix2 1 --robot ur5 --seam "helix R=0.05 b=0.01 turns=2" --torch "spin=free" --speed 0.01
json_check $tmp/u_helix2.json "d['status']=='refused' and 'spin planner' in d['reason'] and 'reaches s = 0.' in d['reason'] and 'arm branches tried' in d['reason']" "ur5 two-turn helix: refused by the planner, naming the point"

# ---- ik --pose ... --spin
P=0.95,0,0.3,3.14159,0,0
check "ik --spin free converges" "$WELDTRACK" ik --robot-file "$KR" --pose $P --spin free
"$WELDTRACK" ik --robot-file "$KR" --pose $P --spin free --json > $tmp/ik_free.json 2>/dev/null
"$WELDTRACK" ik --robot-file "$KR" --pose $P --spin fixed --json > $tmp/ik_fix.json 2>/dev/null
json_check $tmp/ik_free.json "d['status']=='ok' and d['error'] < 1e-5 and -180 <= d['spin_deg'] <= 180 and d['limit_margin_rad'] > 0" "ik --spin free: a solution, its spin and margin"
checks=$((checks+1))
if ! $PY -c "
import json,sys; a=json.load(open('$tmp/ik_free.json')); b=json.load(open('$tmp/ik_fix.json'))
sys.exit(0 if b['status']!='ok' or a['limit_margin_rad'] >= min(b['limit_margin_rad'], 0.5) - 1e-9 else 1)"; then
  echo "FAIL: ik --spin free keeps at least the fixed spin's limit margin"; fails=$((fails+1)); fi
"$WELDTRACK" ik --robot-file "$KR" --pose $P --spin 90 --json > $tmp/ik_90.json 2>/dev/null
json_check $tmp/ik_90.json "abs(d['spin_deg']-90) < 1e-9" "ik --spin 90"
expect_exit 2 "$WELDTRACK" ik --robot rtt --target 0.3,0.2,0.4 --spin free
expect_exit 2 "$WELDTRACK" ik --robot-file "$KR" --pose $P --spin sideways
expect_err "must be free, fixed or an angle" "$WELDTRACK" ik --robot-file "$KR" --pose $P --spin sideways

# ---- path --seam: the planned spin (kr5arc's default) along the circle; fixed fails
check "path --seam circle: the spin free solves every point" "$WELDTRACK" path --robot-file "$KR" --seam "$CIRCLE" --steps 20
expect_exit 1 "$WELDTRACK" path --robot-file "$KR" --seam "$CIRCLE" --torch "spin=fixed" --steps 20
expect_err "joint-limit" "$WELDTRACK" path --robot-file "$KR" --seam "$CIRCLE" --torch "spin=fixed" --steps 20

# ---- ctrl --job (a job of the controller process itself) plans the spin too:
# the circle passes the preload with tool_symmetric 1 (fails only for want of a
# bus here), and is refused before anything moves with tool_symmetric 0
sed 's/^tool_symmetric 1/tool_symmetric 0/' "$KR" > $tmp/kr0.robot
expect_err "--can-if wtnonexist0" "$WELDTRACK" ctrl --hal can --robot-file "$KR" --can-if wtnonexist0 --job "$CIRCLE"
expect_err "refused before anything moved" "$WELDTRACK" ctrl --hal can --robot-file $tmp/kr0.robot --can-if wtnonexist0 --job "$CIRCLE"

# ---- a job file's [torch] spin
cat > $tmp/job.toml <<T
[robot]
file = "$KR"
[seam]
spec = "$CIRCLE"
[torch]
spin = "fixed"
[travel]
speed = 0.01
T
expect_exit 1 "$WELDTRACK" run --job $tmp/job.toml --quiet
expect_err "joint-limit" "$WELDTRACK" run --job $tmp/job.toml --quiet
sed -i 's/^spin = "fixed"/spin = "sideways"/' $tmp/job.toml
expect_exit 2 "$WELDTRACK" run --job $tmp/job.toml --quiet
expect_err "job.toml:6: [torch] spin" "$WELDTRACK" run --job $tmp/job.toml --quiet

# ---- bad input
expect_exit 2 "$WELDTRACK" run --robot-file "$KR" --seam "$CIRCLE" --torch "spin=sideways"
expect_err "spin=sideways" "$WELDTRACK" run --robot-file "$KR" --seam "$CIRCLE" --torch "spin=sideways"
expect_exit 2 "$WELDTRACK" run --robot rtt --seam helix --torch "spin=free"
expect_err "six-axis" "$WELDTRACK" run --robot rtt --seam helix --torch "spin=free"
sed 's/^tool_symmetric 1/tool_symmetric 2/' "$KR" > $tmp/bad.robot
expect_exit 2 "$WELDTRACK" robot --robot-file $tmp/bad.robot
expect_err "tool_symmetric" "$WELDTRACK" robot --robot-file $tmp/bad.robot
finish
