#!/bin/bash
# tests/lcm/test_transport.sh — the two-process system over LCM: `weldtrack
# ctrl --hal lcm` + `weldtrack sim --io lcm`, supervised by `weldtrack run
# --transport lcm` (which makes its own private network namespace for each
# run) or by tests/lcm/sup_check.py. Run inside scripts/netns-run.sh (make
# lcm-transport-tests does), so nothing here can send multicast on the host's
# network even where a run could not make its own namespace.
#
#  - the rtt helix of tests/cli/test_run.sh over LCM, lockstep, with the same
#    bounds: position error RMS <= 0.1 mm, max <= 0.3 mm (true TCP), travel
#    speed within 1 %, completed without faults; every cycle recorded
#  - a refused job (unreachable seam): exit 1, the reason over the status
#    channel (read back from the run's --log with the Python types; the log
#    also decodes with lcm-spy's decoder, SpyCheck)
#  - a killed simulator: the controller's sensor watchdog faults, run exits 1
#    naming both
#  - Ctrl-C (SIGINT) during a run: exit 1, "interrupted"
#  - the controller's command handling (sup_check.py cmds): ENABLE+START back
#    to back, STOP, refusals naming the bad key / the unreachable point,
#    REJECTED, the heartbeat watchdog, CLEAR_FAULT; real-time mode
#  - the simulator's idle timeout and SIGTERM; the controller's SIGTERM
#  - force mode over LCM (the --workpiece edge), --seam-file, --out
#  - the planner's --speed-limit auto (the job's SCALE section) and --config
#    (Q_START) over LCM, the slowing the same as in process; reasons with
#    units over LCM
#  - after every case: no weldtrack process left over (the processes of this
#    script carry an environment marker, so other runs on the machine do not
#    count)
set -u
cd "$(dirname "$0")/../.."
BUILD=${BUILD:-build}; VENV=${VENV:-.venv}
if [ "${WT_IN_NETNS:-}" != 1 ]; then
  echo "tests/lcm/test_transport.sh: not inside scripts/netns-run.sh: refusing to send multicast on the host network" >&2
  exit 1
fi
W=$(realpath "$BUILD/bin/weldtrack")
PY=$VENV/bin/python
export WT_LCM_PY=$BUILD/gen/python
URL='udpm://239.255.76.67:7667?ttl=0'
export WT_TEST_MARK="wt-lcm-transport-$$"
T=$(mktemp -d "${TMPDIR:-/tmp}/wt-lcm-transport.XXXXXX")

fails=0; checks=0
ok()  { checks=$((checks+1)); echo "ok: $*"; }
bad() { checks=$((checks+1)); fails=$((fails+1)); echo "FAIL: $*"; }

# the weldtrack processes this script started (directly or not) still alive
ours() {
  local e p
  for e in /proc/[0-9]*/environ; do
    p=${e#/proc/}; p=${p%/environ}
    [ "$(cat /proc/$p/comm 2>/dev/null)" = weldtrack ] || continue
    tr '\0' '\n' < "$e" 2>/dev/null | grep -qx "WT_TEST_MARK=$WT_TEST_MARK" || continue
    echo "$p $(tr '\0' ' ' < /proc/$p/cmdline)"
  done
}
no_leftovers() { # CASE
  local left; left=$(ours)
  if [ -z "$left" ]; then ok "$1: no weldtrack process left over"
  else bad "$1: left over: $left"; kill -9 $(echo "$left" | awk '{print $1}') 2>/dev/null; fi
}
cleanup() { local p; for p in $(ours | awk '{print $1}'); do kill -9 "$p" 2>/dev/null; done; rm -rf "$T"; }
trap cleanup EXIT

# json_check FILE 'python expression over d' DESCRIPTION
json_check() {
  if python3 -c "import json,sys; d=json.load(open('$1')); sys.exit(0 if ($2) else 1)" 2>/dev/null; then ok "$3"
  else bad "$3: $2 -- $(cat "$1")"; fi
}
# wait_pid PID SECONDS: wait for PID to exit within SECONDS; its status in $rc
wait_pid() {
  local i=0
  while kill -0 "$1" 2>/dev/null && [ $i -lt $(($2 * 20)) ]; do sleep 0.05; i=$((i+1)); done
  if kill -0 "$1" 2>/dev/null; then rc=999; kill -9 "$1"; wait "$1" 2>/dev/null; return 1; fi
  wait "$1"; rc=$?
}
# child_of_run PATTERN: pid of our weldtrack process whose command line matches
child_pid() { ours | grep -- "$1" | awk '{print $1}' | head -1; }

echo "== the rtt helix over LCM (ctrl + sim as two processes, lockstep)"
t0=$(date +%s.%N)
"$W" run --robot rtt --seam "helix R=0.05 b=0.01 turns=2" --speed 0.01 --transport lcm --json \
  > "$T/helix.json" 2> "$T/helix.err"; rc=$?
wall=$(python3 -c "print(f'{$(date +%s.%N) - $t0:.1f}')")
if [ $rc -eq 0 ]; then ok "run --transport lcm exit 0 (${wall} s)"; else bad "run exit $rc: $(cat "$T/helix.err")"; fi
json_check "$T/helix.json" "d['transport']=='lcm' and d['status']=='completed' and d['faults']==[]" "rtt helix over LCM completes"
json_check "$T/helix.json" "d['pos_err_rms_m'] <= 1e-4 and d['pos_err_max_m'] <= 3e-4" "rtt helix over LCM: position error RMS <= 0.1 mm, max <= 0.3 mm"
json_check "$T/helix.json" "d['speed_err_rel'] <= 0.01" "rtt helix over LCM: travel speed within 1 %"
json_check "$T/helix.json" "d['weld_time_s'] > 60" "rtt helix over LCM: the whole 0.63 m welded"
# every cycle recorded: after the plant's first answer only a cycle after a
# lockstep timeout may lack a true state; the supervisor lost nothing
line=$(grep "weldtrack run: lcm" "$T/helix.err")
echo "   $line"
python3 - "$line" "$T/helix.json" <<'EOF' && ok "every cycle recorded with its true state; no message lost or out of order" || bad "recording: $line"
import json, re, sys
l, d = sys.argv[1], json.load(open(sys.argv[2]))
n, nt = map(int, re.search(r"(\d+) cycles recorded \(\d+ before the plant's first answer, (\d+) without", l).groups())
to = int(re.search(r"(\d+) lockstep timeouts", l).group(1))
lost = [int(x) for x in re.findall(r"lost (\d+)", l)] + [int(x) for x in re.findall(r"out of order (\d+)", l)]
sys.exit(0 if n == d["cycles"] and nt <= to and not any(lost) and n > 60000 else 1)
EOF
python3 -c "import json; d=json.load(open('$T/helix.json')); print(f\"   {d['sim_time_s']:.1f} s simulated in {d['wall_time_s']:.1f} s: {d['sim_time_s']/d['wall_time_s']:.1f}x real time; position error RMS {1e3*d['pos_err_rms_m']:.4f} mm, max {1e3*d['pos_err_max_m']:.4f} mm, speed {100*d['speed_err_rel']:.2f} %\")"
no_leftovers "helix"

echo "== a refused job: the reason over the status channel"
"$W" run --robot rtt --seam "helix R=0.05 b=0.01 turns=2 origin=3,0,0" --transport lcm --json --quiet \
  --log "$T/refused.lcmlog" > "$T/refused.json" 2> "$T/refused.err"; rc=$?
if [ $rc -eq 1 ]; then ok "unreachable seam: exit 1"; else bad "unreachable seam: exit $rc: $(cat "$T/refused.err")"; fi
json_check "$T/refused.json" "d['status']=='refused' and 'unreachable: seam point s = 0.0000 m' in d['reason']" "the summary: refused, naming the unreachable point"
if grep -q "the controller refused the job: start refused: unreachable: seam point s = 0.0000 m" "$T/refused.err"; then
  ok "stderr names it: $(head -c 160 "$T/refused.err")..."
else bad "stderr: $(cat "$T/refused.err")"; fi
"$PY" tests/lcm/sup_check.py log "$T/refused.lcmlog" --state 1 --reason 18 --text "unreachable: seam point s = 0.0000 m" --ack-start \
  && ok "the run's log: ctrl_status_t READY / UNREACHABLE with the text, acknowledging the START" \
  || bad "the refused run's log"
SPY_CP="${LCM_JAR:?}:$BUILD/lcm/spycheck"
if CLASSPATH=$(realpath "$BUILD/lcmtypes/weldtrack_types.jar") java -Djava.net.preferIPv4Stack=true -Xmx128m -cp "$SPY_CP" \
     SpyCheck --log "$T/refused.lcmlog" "$T/refused_spy.jsonl" > "$T/refused_spy.out" 2>&1; then
  ok "SpyCheck (lcm-spy's decoder): every event of the run's log decodes: $(tail -1 "$T/refused_spy.out")"
else bad "SpyCheck on the run's log: $(tail -3 "$T/refused_spy.out")"; fi
no_leftovers "refused"

echo "== a killed simulator: the controller's sensor watchdog"
"$W" run --robot rtt --seam "helix R=0.05 b=0.01 turns=2" --transport lcm --json --quiet --log "$T/killed.lcmlog" \
  > "$T/killed.json" 2> "$T/killed.err" &
run=$!
sim=""
for i in $(seq 1 100); do sim=$(child_pid " sim "); [ -n "$sim" ] && break; sleep 0.05; done
sleep 1.5   # enabled, started, tracking
if [ -n "$sim" ] && kill -9 "$sim"; then
  t0=$(date +%s.%N)
  wait_pid $run 20
  dt=$(python3 -c "print(f'{$(date +%s.%N) - $t0:.1f}')")
  if [ $rc -eq 1 ]; then ok "sim killed: run exit 1 after ${dt} s"; else bad "sim killed: run exit $rc: $(cat "$T/killed.err")"; fi
  json_check "$T/killed.json" "d['status']=='fault' and any(f.startswith('sensor watchdog') for f in d['faults'])" "the controller faulted on its sensor watchdog"
  json_check "$T/killed.json" "any(f == 'weldtrack sim (pid $sim) was killed by signal 9 (Killed)' for f in d['faults'])" "the summary names the dead simulator"
  grep -q "weldtrack sim (pid $sim) was killed by signal 9" "$T/killed.err" && ok "stderr names it" || bad "stderr: $(cat "$T/killed.err")"
  "$PY" tests/lcm/sup_check.py log "$T/killed.lcmlog" --state 5 --reason 1 --text "sensor watchdog" \
    && ok "the run's log: ctrl_status_t FAULT / SENSOR_TIMEOUT" || bad "the killed run's log"
else
  bad "no simulator process to kill"; kill "$run"; wait "$run"
fi
no_leftovers "killed simulator"

echo "== Ctrl-C during a run"
"$W" run --robot rtt --seam "helix R=0.05 b=0.01 turns=2" --transport lcm --json --quiet \
  > "$T/int.json" 2> "$T/int.err" &
run=$!
sleep 1.5
kill -INT $run
wait_pid $run 10
if [ $rc -eq 1 ]; then ok "SIGINT: run exit 1"; else bad "SIGINT: run exit $rc: $(cat "$T/int.err")"; fi
json_check "$T/int.json" "d['status']=='interrupted'" "SIGINT: summary 'interrupted'"
no_leftovers "SIGINT"

echo "== the controller's commands, by an independent supervisor (Python)"
"$W" sim --robot rr_planar --io lcm --lcm-url "$URL" 2> "$T/sim1.err" & s=$!
"$W" ctrl --hal lcm --robot rr_planar --lcm-url "$URL" --heartbeat-timeout 0.5 2> "$T/ctrl1.err" & c=$!
"$PY" tests/lcm/sup_check.py cmds "$URL" && ok "command handling over LCM" || bad "command handling over LCM"
kill -TERM $c; t0=$(date +%s.%N); wait_pid $c 5
dt=$(python3 -c "print(f'{$(date +%s.%N) - $t0:.2f}')")
[ $rc -eq 0 ] && ok "ctrl: SIGTERM: exit 0 after ${dt} s" || bad "ctrl: SIGTERM: exit $rc: $(cat "$T/ctrl1.err")"
kill -TERM $s; t0=$(date +%s.%N); wait_pid $s 5
dt=$(python3 -c "print(f'{$(date +%s.%N) - $t0:.2f}')")
[ $rc -eq 0 ] && ok "sim: SIGTERM: exit 0 after ${dt} s" || bad "sim: SIGTERM: exit $rc: $(cat "$T/sim1.err")"
no_leftovers "commands"

echo "== real time: both processes on the wall clock"
"$W" sim --robot rr_planar --io lcm --lcm-url "$URL" --realtime 2> "$T/sim2.err" & s=$!
"$W" ctrl --hal lcm --robot rr_planar --lcm-url "$URL" --realtime 2> "$T/ctrl2.err" & c=$!
"$PY" tests/lcm/sup_check.py realtime "$URL" && ok "real-time mode" || bad "real-time mode"
kill -TERM $c $s; wait_pid $c 5; wait_pid $s 5
no_leftovers "realtime"

echo "== the simulator alone: idle timeout"
t0=$(date +%s.%N)
"$W" sim --robot rr_planar --io lcm --lcm-url "$URL" --idle-timeout 0.3 --verbose 2> "$T/sim3.err" & s=$!
wait_pid $s 5
dt=$(python3 -c "print(f'{$(date +%s.%N) - $t0:.2f}')")
# 0.3 s plus one 50 ms wait plus start-up; 3 s allows a loaded machine
if [ $rc -eq 0 ] && grep -q "exit: idle" "$T/sim3.err" && python3 -c "import sys; sys.exit(0 if $dt < 3 else 1)"; then
  ok "sim --idle-timeout 0.3: exit 0 after ${dt} s"
else bad "sim idle: exit $rc after ${dt} s: $(cat "$T/sim3.err")"; fi
"$W" sim --robot rr_planar --io lcm --lcm-url "$URL" --workpiece "helix R=0.05" 2> "$T/sim4.err"; rc=$?
[ $rc -eq 2 ] && grep -q "workpiece.*curve" "$T/sim4.err" && ok "sim --workpiece of a non-curve: exit 2: $(cat "$T/sim4.err")" \
  || bad "sim --workpiece helix: exit $rc: $(cat "$T/sim4.err")"
no_leftovers "sim alone"

echo "== force mode over LCM (the workpiece edge in the simulator process)"
"$W" run --robot pp_gantry --seam "curve shape=ellipse a=0.1 b=0.07" --force 40 --speed 0.01 --duration 8 \
  --transport lcm --json --quiet > "$T/force.json" 2> "$T/force.err"; rc=$?
[ $rc -eq 0 ] && ok "pp_gantry force mode over LCM: exit 0" || bad "force mode: exit $rc: $(cat "$T/force.err")"
json_check "$T/force.json" "d['status']=='stopped' and d['faults']==[] and d['weld_time_s'] > 3" "force mode: welds, stopped at --duration"
json_check "$T/force.json" "0 < d['force_err_rms_N'] <= 0.05*40" "force mode: normal force error within 5 % of N_pr"
no_leftovers "force"

echo "== --seam-file and --out over LCM"
printf '# a seam file: two lines, comments\ncurve shape=circle   # the kind\n  R=0.05\n' > "$T/circle.seam"
"$W" run --robot rr_planar --seam-file "$T/circle.seam" --duration 2 --transport lcm --json --quiet \
  --out "$T/out" > "$T/file.json" 2> "$T/file.err"; rc=$?
[ $rc -eq 0 ] && ok "--seam-file over LCM: exit 0" || bad "--seam-file: exit $rc: $(cat "$T/file.err")"
json_check "$T/file.json" "d['status']=='stopped' and abs(d['length_m'] - 0.31416) < 1e-3" "--seam-file: the circle of the file"
for f in run.csv run.lcmlog path3d.png error.png voltages.png; do
  [ -s "$T/out/$f" ] && ok "--out wrote $f" || bad "--out did not write $f"
done
"$PY" tests/lcm/sup_check.py log "$T/out/run.lcmlog" --state 2 >/dev/null \
  && ok "--out run.lcmlog is the live log (decodes, has TRACKING statuses)" || bad "--out run.lcmlog"
no_leftovers "seam file"

echo "== a points seam over LCM: the fitted table travels, not the file's name"
# the seam file names its points relative to its own folder: a controller
# that parsed the text (in its own working directory) would not find them
mkdir -p "$T/pts"
"$PY" -c '
import math, sys
with open(sys.argv[1], "w") as f:
    for i in range(201):
        ph = 4 * math.pi * i / 200
        f.write("%.12f,%.12f,%.12f\n" % (0.05 * math.cos(ph), 0.02 / (2 * math.pi) * ph, 0.05 * math.sin(ph)))
' "$T/pts/helix.csv"
printf 'points file=helix.csv normal=outward\n' > "$T/pts/helix.seam"
"$W" run --robot rtt --seam-file "$T/pts/helix.seam" --duration 3 --json --quiet > "$T/pts_in.json" 2> "$T/pts_in.err"
(cd / && "$W" run --robot rtt --seam-file "$T/pts/helix.seam" --duration 3 --transport lcm --json --quiet) \
  > "$T/pts.json" 2> "$T/pts.err"; rc=$?
[ $rc -eq 0 ] && ok "points seam over LCM: exit 0" || bad "points seam over LCM: exit $rc: $(cat "$T/pts.err")"
json_check "$T/pts.json" "d['status']=='stopped' and d['faults']==[] and d['weld_time_s'] > 2 and d['pos_err_max_m'] <= 0.3e-3" \
  "points seam: welds within the in-process bounds (max <= 0.3 mm)"
"$PY" - "$T/pts_in.json" "$T/pts.json" <<'PYEOF' && ok "points seam: the same seam as in process (length to 1e-9 m)" || bad "points seam: another seam over LCM"
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
print("   length in process %.9f m, over LCM %.9f m; RMS %.4f / %.4f mm" % (a["length_m"], b["length_m"], 1e3 * a["pos_err_rms_m"], 1e3 * b["pos_err_rms_m"]))
sys.exit(0 if abs(a["length_m"] - b["length_m"]) < 1e-9 else 1)
PYEOF
no_leftovers "points"

echo "== the planner over LCM: the slowed time law (SCALE) and the start configuration (Q_START) travel with the job"
SAD=(--robot ur5 --seam "saddle R=0.1 r=0.05 angle=90" --torch "work=45" --speed 0.06 --speed-limit auto)
"$W" run "${SAD[@]}" --json --quiet > "$T/auto_in.json" 2> "$T/auto_in.err"
"$W" run "${SAD[@]}" --transport lcm --json --quiet > "$T/auto.json" 2> "$T/auto.err"; rc=$?
[ $rc -eq 0 ] && ok "--speed-limit auto over LCM: exit 0" || bad "--speed-limit auto over LCM: exit $rc: $(cat "$T/auto.err")"
json_check "$T/auto.json" "d['status']=='completed' and d['faults']==[] and 0.3 < d['speed_scaled_s'] < 2 and 0.051 < d['speed_min_m_s'] < 0.0533 and d['pos_err_max_m'] < 3e-4" \
  "ur5 saddle at 60 mm/s over LCM: slowed to ~52 mm/s, no velocity fault"
"$PY" - "$T/auto_in.json" "$T/auto.json" <<'PYEOF' && ok "--speed-limit auto: the same slowing as in process" || bad "--speed-limit auto: another time law over LCM"
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
print("   slowed %.3f s to %.2f mm/s in process, %.3f s to %.2f mm/s over LCM" % (a["speed_scaled_s"], 1e3 * a["speed_min_m_s"], b["speed_scaled_s"], 1e3 * b["speed_min_m_s"]))
sys.exit(0 if abs(a["speed_scaled_s"] - b["speed_scaled_s"]) < 0.02 and abs(a["speed_min_m_s"] - b["speed_min_m_s"]) < 2e-4 else 1)
PYEOF
"$W" run --robot ur5 --seam "line A=0,0,0 B=0.03,0,0" --config elbow=down,wrist=flip --transport lcm --json --quiet \
  --out "$T/config" > "$T/config.json" 2> "$T/config.err"; rc=$?
[ $rc -eq 0 ] && ok "--config over LCM: exit 0" || bad "--config over LCM: exit $rc: $(cat "$T/config.err")"
json_check "$T/config.json" "d['status']=='completed' and d['faults']==[] and d['pos_err_max_m'] < 1e-4" "ur5 from elbow=down,wrist=flip over LCM: welded"
# wrist=flip: joint 5 welds with the sign opposite to the robot file's home (-90 deg)
"$PY" -c 'import csv, sys
rows = [r for r in csv.DictReader(open(sys.argv[1])) if r["phase"] == "weld"]
sys.exit(0 if rows and all(float(r["q4"]) > 0.5 for r in rows) else 1)' "$T/config/run.csv" \
  && ok "--config over LCM: the controller welded in the flipped wrist (q5 > 0 throughout)" || bad "--config over LCM: not the flipped wrist"
no_leftovers "planner"

echo "== reasons with units over LCM, as in process (the supervisor knows the controller's options)"
TIGHT=(--robot rtt --seam "helix R=0.05 b=0.01 turns=2" --abort-error 0.00002 --duration 2)
"$W" run "${TIGHT[@]}" --transport lcm --json --quiet > "$T/tight.json" 2> "$T/tight.err"
json_check "$T/tight.json" "d['status'] in ('aborted', 'fault') and 'mrad off its reference' in d['reason'] and '0.020 mm' in d['reason'] and '--abort-error' in d['reason']" \
  "a following error over LCM names the joint, mrad, the 0.020 mm limit and the option"
# --dob reaches the controller process: the paper's law alone cannot settle ir16 (its friction)
"$W" run --robot-file robots/ir16.robot --seam "line A=0,-0.15,0 B=0,0.15,0" --dob off --torch spin=fixed --transport lcm --json --quiet \
  > "$T/dob.json" 2> "$T/dob.err"
json_check "$T/dob.json" "d['status']=='aborted' and 'did not settle' in d['reason'] and ' mm' in d['reason'] and 'mrad' in d['reason'] and '--start-tol' in d['reason'] and d['pos_err_rms_m'] is None" \
  "ir16 with --dob off over LCM: not settled, the residual and the tolerance in mm / mrad, the options named"
no_leftovers "reasons"

echo "$((checks - fails)) passed, $fails failed"
[ $fails -eq 0 ]
