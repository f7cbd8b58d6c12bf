#!/bin/bash
# weldtrack run, in process (lockstep): the closed-loop acceptance of the
# controller on the simulated arm, with the bounds of the issue:
#   rtt helix (R 0.05 m, pitch 0.01 m, 2 turns, 10 mm/s) and ur5 saddle
#   (R 0.1, r 0.05, 90°, torch at 45°): after the start ramp, position error
#   RMS <= 0.1 mm and max <= 0.3 mm (true TCP from the simulator), travel
#   speed within 1 %; pp_gantry force mode: force error RMS within 5 % of N_pr
#   after settling; every preset: the cycle's own p99 execution time below
#   25 % of the 1 ms period (a wide-margin guard; the numbers go to make bench),
#   no deadline fault (isolated overruns are tolerated by design), no faults. Also: refusal of an unreachable seam, bad
#   arguments, and the torch-mass comparison (errors larger without it).
set -u
. "$(dirname "$0")/lib.sh"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

# json_check FILE 'python expression over d' DESCRIPTION
json_check() {
  checks=$((checks+1))
  if ! python3 -c "import json,sys; d=json.load(open('$1')); sys.exit(0 if ($2) else 1)"; then
    echo "FAIL: $3: $2 -- $(cat "$1")"; fails=$((fails+1))
  fi
}

run_json() { # NAME ARGS...  -> $tmp/NAME.json
  local name=$1; shift
  "$WELDTRACK" run "$@" --quiet --json > "$tmp/$name.json" 2> "$tmp/$name.err"
  local rc=$?
  checks=$((checks+1))
  if [ $rc -ne 0 ]; then echo "FAIL: run $name exit $rc: $(cat "$tmp/$name.err") $(cat "$tmp/$name.json")"; fails=$((fails+1)); fi
}

run_json helix --robot rtt --seam "helix R=0.05 b=0.01 turns=2" --speed 0.01
json_check $tmp/helix.json "d['status']=='completed' and d['faults']==[]" "rtt helix completes"
json_check $tmp/helix.json "d['pos_err_rms_m'] <= 1e-4 and d['pos_err_max_m'] <= 3e-4" "rtt helix position error"
json_check $tmp/helix.json "d['speed_err_rel'] <= 0.01" "rtt helix travel speed"
json_check $tmp/helix.json "d['weld_time_s'] > 60" "rtt helix welds the whole 0.63 m at 10 mm/s"

run_json saddle --robot ur5 --seam "saddle R=0.1 r=0.05 angle=90" --torch "work=45" --speed 0.01
json_check $tmp/saddle.json "d['status']=='completed' and d['faults']==[]" "ur5 saddle completes"
json_check $tmp/saddle.json "d['pos_err_rms_m'] <= 1e-4 and d['pos_err_max_m'] <= 3e-4" "ur5 saddle position error"
json_check $tmp/saddle.json "d['speed_err_rel'] <= 0.01" "ur5 saddle travel speed"
json_check $tmp/saddle.json "'ori_err_rms_rad' in d and d['ori_err_max_rad'] < 0.01" "ur5 saddle orientation error reported and small"

run_json force --robot pp_gantry --seam "curve shape=ellipse a=0.1 b=0.07" --force 40 --speed 0.01
json_check $tmp/force.json "d['status']=='completed' and d['faults']==[]" "pp_gantry force mode completes"
json_check $tmp/force.json "d['force_err_rms_N'] <= 0.05*40" "pp_gantry force error within 5 % of N_pr"

# Timing: the design, not zero outliers. The controller tolerates isolated
# overruns (FAULT only after deadline_n = 10 in a row, WT_R_DEADLINE); thread
# CPU time still counts a vCPU the host has descheduled (a loaded 2-core VM
# once gave one 2.1 ms cycle in 38 000). So: no fault (no deadline fault in
# particular), and the cycle's own p99 below 25 % of the period — a guard
# with a wide margin both ways (measured p99 3-35 µs on a quiet host, up to
# 75 µs with stress-ng --cpu 4 on the 2 cores: the test passes loaded); the
# misses are printed, not asserted.
no_deadline_fault="d['faults']==[] and not any('deadline' in f for f in d['faults'])"
run_json rr --robot rr_planar --seam "curve shape=circle R=0.05" --duration 3
run_json rp --robot rp_helix --seam "helix R=0.05 b=0.01 turns=1" --duration 3
run_json pp --robot pp_gantry --seam "line A=0,0,0 B=0.1,0.05,0" --duration 3
for n in helix saddle force rr pp rp; do
  json_check $tmp/$n.json "$no_deadline_fault and d['cycle_us_p99'] < 250" "$n: no deadline fault, cycle p99 < 25 % of 1 ms"
  python3 -c "import json; d=json.load(open('$tmp/$n.json')); print(f\"   $n: {d['deadline_misses']} isolated overruns in {d['cycles']} cycles, p99 {d['cycle_us_p99']:.1f} us\")"
done

# up to 10 kHz: the same controller at a 0.1 ms period (5 s of the helix);
# the guard is half the period.
run_json fast --robot rtt --seam "helix R=0.05 b=0.01 turns=2" --rate 10000 --duration 5
json_check $tmp/fast.json "d['status']=='stopped' and d['faults']==[] and d['pos_err_rms_m'] <= 1e-4" "rtt at 10 kHz"
json_check $tmp/fast.json "$no_deadline_fault and d['cycle_us_p99'] < 50" "10 kHz: no deadline fault, cycle p99 within half the 0.1 ms period"
python3 -c "import json; d=json.load(open('$tmp/fast.json')); print(f\"   10 kHz: {d['deadline_misses']} isolated overruns in {d['cycles']} cycles, p99 {d['cycle_us_p99']:.1f} us\")"

# the paper's point: without the torch mass in the model the error is larger
# (the paper's computed torque alone, --dob off: the robust law's disturbance
# observer absorbs a missing torch; tests/cli/test_robust.sh)
run_json helix_off --robot rtt --seam "helix R=0.05 b=0.01 turns=2" --duration 10 --model-ee-mass off --abort-error 0.1 --start-tol 0.1 --dob off
json_check $tmp/helix_off.json "d['pos_err_rms_m'] > 10*$(python3 -c "import json; print(json.load(open('$tmp/helix.json'))['pos_err_rms_m'])")" "torch mass left out: error at least 10x larger"
# ur5 without the torch: with the default 1 mrad start tolerance the torch never
# settles on the start pose (the weld is aborted before the arc); with
# --start-tol-rad 0.1 it welds, with a much larger orientation error
run_fault() { # NAME ARGS...  (the run is expected to exit 1)
  local name=$1; shift
  "$WELDTRACK" run "$@" --quiet --json > "$tmp/$name.json" 2> "$tmp/$name.err"
  local rc=$?; checks=$((checks+1))
  [ $rc -eq 1 ] || { echo "FAIL: $name: exit $rc, expected 1: $(cat "$tmp/$name.err")"; fails=$((fails+1)); }
}
run_fault saddle_off_tol --robot ur5 --seam "saddle R=0.1 r=0.05 angle=90" --torch "work=45" --duration 10 --model-ee-mass off --abort-error 0.1 --start-tol 0.1 --dob off
json_check $tmp/saddle_off_tol.json "d['status']=='aborted' and d['weld_time_s']==0 and any('did not settle' in f for f in d['faults'])" "ur5 without the torch: not settled at the start pose, no arc"
run_json saddle_off --robot ur5 --seam "saddle R=0.1 r=0.05 angle=90" --torch "work=45" --duration 10 --model-ee-mass off --abort-error 0.1 --start-tol 0.1 --start-tol-rad 0.1 --dob off
json_check $tmp/saddle_off.json "d['status']=='stopped' and d['weld_time_s'] > 2 and d['ori_err_rms_rad'] > 10*$(python3 -c "import json; print(json.load(open('$tmp/saddle.json'))['ori_err_rms_rad'])")" "ur5 without the torch, --start-tol-rad 0.1: welds, orientation error at least 10x larger"

# disturbances from the simulator (fault tests of the whole loop)
run_fault frozen --robot rtt --seam "helix R=0.05 b=0.01 turns=2" --duration 12 --inject dropout=all@8
json_check $tmp/frozen.json "d['status']=='fault' and any('sensor watchdog' in f for f in d['faults'])" "sensor frames stop: watchdog fault"
run_fault stuck --robot rtt --seam "helix R=0.05 b=0.01 turns=2" --duration 12 --inject dropout=2@8
json_check $tmp/stuck.json "d['status']=='fault' and any('encoder implausible' in f for f in d['faults']) and d['sim_time_s'] < 8.1" "one encoder frozen in the weld: FAULT (back-EMF check) within 100 cycles"
# issue 15: a frozen ur5 encoder in the approach used to end "stopped", the tool ~1 m off
run_fault ur5_frozen --robot ur5 --seam "saddle R=0.1 r=0.05 angle=90" --duration 5 --inject dropout=1@1 --out "$tmp/ur5_frozen"
json_check $tmp/ur5_frozen.json "d['status']=='fault' and any('back-EMF (joint 1,' in f for f in d['faults']) and d['sim_time_s'] < 1.01" "ur5 encoder 1 frozen in the approach: FAULT within 10 cycles"
run_fault jump --robot rtt --seam "helix R=0.05 b=0.01 turns=2" --duration 12 --inject jump=3,40@8
json_check $tmp/jump.json "d['status']=='fault' and any('back-EMF (joint 3,' in f for f in d['faults']) and d['sim_time_s'] < 8.003" "an encoder count jump: FAULT in the cycle that reads it"
run_json payload --robot rtt --seam "helix R=0.05 b=0.01 turns=2" --duration 15 --inject payload=3@10 --dob off
json_check $tmp/payload.json "d['status']=='stopped' and d['pos_err_rms_m'] > 10*$(python3 -c "import json; print(json.load(open('$tmp/helix.json'))['pos_err_rms_m'])")" "an unmodelled 3 kg payload raises the error (the paper's law)"
run_json qs --robot rtt --seam "helix R=0.05 b=0.01 turns=2" --duration 15 --inject quickstop@8
json_check $tmp/qs.json "d['status']=='stopped' and 'quick stop commanded' in d['faults']" "quick stop from the supervisor"
run_json offset --robot pp_gantry --seam "curve shape=ellipse a=0.1 b=0.07" --force 40 --inject offset=0.002,0.001,0@20
json_check $tmp/offset.json "d['status']=='completed' and d['force_err_rms_N'] <= 0.05*40" "a 2 mm workpiece offset: force mode regains contact"
expect_exit 2 "$WELDTRACK" run --robot rtt --seam helix --inject bogus@1
expect_exit 2 "$WELDTRACK" run --robot rtt --seam helix --inject dropout=9@1
expect_exit 2 "$WELDTRACK" run --robot rtt --seam helix --inject jump=4,10@1
expect_exit 2 "$WELDTRACK" run --robot rtt --seam helix --inject jump=1,0.5@1
expect_err "jump=J,COUNTS" "$WELDTRACK" run --robot rtt --seam helix --inject jump=1@1
expect_exit 2 "$WELDTRACK" run --robot rtt --seam helix --inject payload=3
expect_exit 2 "$WELDTRACK" run --robot rtt --seam helix --inject payload=3@1 --transport lcm

# refusals and bad input
expect_exit 1 "$WELDTRACK" run --robot rtt --seam "helix R=0.05 b=0.01 turns=2 origin=3,0,0" --quiet
expect_err "refused before anything moved" "$WELDTRACK" run --robot rtt --seam "helix R=0.05 b=0.01 turns=2 origin=3,0,0" --quiet
expect_err "unreachable: seam point s = 0.0000 m" "$WELDTRACK" run --robot rtt --seam "helix R=0.05 b=0.01 turns=2 origin=3,0,0" --quiet
# a seam the arm cannot follow continuously (the ur5's wrist would wind past
# ±2π around two turns of a helix): refused with the point, never a branch jump
expect_exit 1 "$WELDTRACK" run --robot ur5 --seam "helix R=0.05 b=0.01 turns=2" --quiet
expect_err "joint-limit" "$WELDTRACK" run --robot ur5 --seam "helix R=0.05 b=0.01 turns=2" --quiet
expect_exit 2 "$WELDTRACK" run --robot rtt --seam "helix R=-1" --quiet
expect_err "R=-1" "$WELDTRACK" run --robot rtt --seam "helix R=-1" --quiet
expect_exit 2 "$WELDTRACK" run --robot rtt --seam "helix" --speed nan
expect_exit 2 "$WELDTRACK" run --robot rtt --seam "helix" --transport pigeon
expect_exit 2 "$WELDTRACK" run --robot rtt --seam "helix" --force 40
expect_err "force mode needs a two-axis Cartesian robot" "$WELDTRACK" run --robot rtt --seam "curve" --force 40
expect_exit 2 "$WELDTRACK" run --robot rtt
expect_exit 0 "$WELDTRACK" run --help

# --out writes the CSV, the LCM log and the plots
run_json out --robot rr_planar --seam "curve shape=circle R=0.05" --duration 2 --out "$tmp/out"
for f in run.csv run.lcmlog path3d.png error.png voltages.png; do
  check "--out wrote $f" test -s "$tmp/out/$f"
done
finish
