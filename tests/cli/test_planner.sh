#!/bin/bash
# The job planner (issue 11 §1, host/plan.h) and the honest summary (§3),
# through `weldtrack run --json`: one object on every outcome with status,
# reason and, where they apply, joint (robot-file name), s_m,
# max_feasible_speed_m_s, min_manipulability; speed_scaled_s and
# speed_min_m_s for --speed-limit auto; seam_err_* against the actual
# (moved) seam; null for what was not measured.
set -u
. "$(dirname "$0")/lib.sh"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

json_check() { # FILE 'python expression over d' DESCRIPTION
  checks=$((checks+1))
  if ! python3 -c "import json,sys; d=json.load(open('$1')); sys.exit(0 if ($2) else 1)"; then
    echo "FAIL: $3: $2 -- $(cat "$1")"; fails=$((fails+1))
  fi
}
run_rc() { # RC NAME ARGS...  -> $tmp/NAME.json, the exit code must be RC
  local want=$1 name=$2; shift 2
  "$WELDTRACK" run "$@" --quiet --json > "$tmp/$name.json" 2> "$tmp/$name.err"
  local rc=$?; checks=$((checks+1))
  [ $rc -eq "$want" ] || { echo "FAIL: $name: exit $rc, want $want: $(cat "$tmp/$name.err") $(cat "$tmp/$name.json")"; fails=$((fails+1)); }
}
NOTHING="d['pos_err_rms_m'] is None and d['seam_err_max_m'] is None and d['weld_time_s'] is None and d['cycles']==0"
SADDLE=(--robot ur5 --seam "saddle R=0.1 r=0.05 angle=90" --torch "work=45")

# 1. a 3-D seam on a planar robot: refused naming the point and the dimension
run_rc 1 planar3d --robot rr_planar --seam "helix R=0.05 b=0.01 turns=2"
json_check $tmp/planar3d.json "d['status']=='refused' and 'off in z' in d['reason'] and 'does not track' in d['reason'] and abs(d['s_m']-0.005)<1e-9 and $NOTHING" "rr_planar, a 3-D helix: refused at s = 5 mm, z named"
run_rc 1 gantry3d --robot pp_gantry --seam "saddle R=0.1 r=0.05 angle=90"
json_check $tmp/gantry3d.json "d['status']=='refused' and 'does not track' in d['reason']" "pp_gantry, a saddle: refused"
# torch angles on a position-only robot: it carries the torch as mounted
run_rc 1 rtt_torch --robot rtt --seam "helix R=0.05 b=0.01 turns=1" --torch "work=30"
json_check $tmp/rtt_torch.json "d['status']=='refused' and 'does not track orientation' in d['reason'] and '30.0 deg' in d['reason'] and d['s_m']==0 and $NOTHING" "rtt, a 30-degree work angle: refused, orientation named"
# ... in its plane within 0.5 mm it welds, and the error shows the z it cannot follow
run_rc 0 planar_tilt --robot rr_planar --seam "line A=0,0,0 B=0.1,0.05,0.0004"
json_check $tmp/planar_tilt.json "d['status']=='completed' and 3.9e-4 < d['pos_err_max_m'] < 4.2e-4" "rr_planar, a line rising 0.4 mm: welds, the error (every dimension) says 0.4 mm"

# 2. a speed beyond the joint limits: refused naming the point, the joint and the feasible speed
run_rc 1 fast "${SADDLE[@]}" --speed 0.06
json_check $tmp/fast.json "d['status']=='refused' and d['joint']=='wrist_3' and 0.052 < d['max_feasible_speed_m_s'] < 0.0545 and 0.15 < d['s_m'] < 0.25 and 'highest feasible speed' in d['reason'] and $NOTHING" "ur5 saddle at 60 mm/s: wrist_3 named, 53 mm/s feasible"
run_rc 1 faster "${SADDLE[@]}" --speed 0.5
json_check $tmp/faster.json "d['status']=='refused' and 0 < d['s_m'] <= $(python3 -c "import json; print(json.load(open('$tmp/fast.json'))['s_m'])") and 'a ramp' in d['reason'] and abs(d['max_feasible_speed_m_s'] - $(python3 -c "import json; print(json.load(open('$tmp/fast.json'))['max_feasible_speed_m_s'])")) < 1e-4" "ur5 saddle at 0.5 m/s: already in the start ramp (at rest at s = 0), the same feasible speed"
# ... and the feasible speed holds: welded without a velocity fault
run_rc 0 feasible "${SADDLE[@]}" --speed 0.052
json_check $tmp/feasible.json "d['status']=='completed' and d['faults']==[] and d['pos_err_max_m'] < 2e-4" "ur5 saddle at 52 mm/s: welded"

# 3. the auto time-scaling run: slowed where it must, by how much, and where
run_rc 0 auto "${SADDLE[@]}" --speed 0.06 --speed-limit auto
json_check $tmp/auto.json "d['status']=='completed' and d['faults']==[] and 0.3 < d['speed_scaled_s'] < 2 and 0.051 < d['speed_min_m_s'] < 0.0533 and d['joint']=='wrist_3' and 'slowed' in d['reason'] and d['pos_err_max_m'] < 2e-4" "ur5 saddle at 60 mm/s, --speed-limit auto: welded, slowed to ~52 mm/s"
# slowed from within the start ramp (0.1 m/s is never reached before the stretch): still measured
run_rc 0 auto_ramp "${SADDLE[@]}" --speed 0.1 --speed-limit auto
json_check $tmp/auto_ramp.json "d['status']=='completed' and d['pos_err_max_m'] < 2e-4 and d['speed_scaled_s'] > 1 and 0.051 < d['speed_min_m_s'] < 0.0533" "ur5 saddle at 0.1 m/s, --speed-limit auto: the weld measured, slowed"
run_rc 0 noscale --robot rtt --seam "helix R=0.05 b=0.01 turns=1" --speed-limit auto --duration 8
json_check $tmp/noscale.json "d['speed_scaled_s']==0 and abs(d['speed_min_m_s']-0.01) < 2e-5 and d['max_feasible_speed_m_s'] is None" "a feasible seam is not slowed"
expect_exit 2 "$WELDTRACK" run "${SADDLE[@]}" --speed-limit sometimes
# a weave given in metres where mm were meant: a usage error (the weave range table, wt_weave.h);
# one inside the table that the arm cannot do at any travel speed: refused, the weave named
expect_exit 2 "$WELDTRACK" run "${SADDLE[@]}" --weave "zigzag amp=2 freq=1"
expect_err "amp=2" "$WELDTRACK" run "${SADDLE[@]}" --weave "zigzag amp=2 freq=1"
run_rc 1 weave_big "${SADDLE[@]}" --weave "sine amp=0.05 freq=20"
json_check $tmp/weave_big.json "d['status']=='refused' and 'the weave (sine, amplitude 0.05 m, 20 Hz)' in d['reason'] and d['joint'] is not None and d['max_feasible_speed_m_s'] is None and $NOTHING" "a 50 mm, 20 Hz weave: refused, the weave named"

# 4. a singular seam: refused with its manipulability; --singular warn welds and says so
SING=(--robot ur5 --seam "arc R=0.05 normal=0,1,0" --torch "work=-60" --speed 0.008)
run_rc 1 singular "${SING[@]}"
json_check $tmp/singular.json "d['status']=='refused' and 'singularity' in d['reason'] and 0 < d['min_manipulability'] < 0.02 and 0.1 < d['s_m'] < 0.16 and $NOTHING" "ur5 arc about the wrist: refused near the singularity"
run_rc 0 singular_warn "${SING[@]}" --singular warn
json_check $tmp/singular_warn.json "d['status']=='completed' and d['reason'].startswith('warning') and 0 < d['min_manipulability'] < 0.02" "--singular warn: welded, the warning and how close in the summary"
run_rc 0 upright --robot ur5 --seam "arc R=0.05 normal=0,1,0" --speed 0.008
json_check $tmp/upright.json "d['status']=='completed' and d['min_manipulability'] > 0.1" "the same arc with the torch upright: far from it"

# 5. start configurations
run_rc 0 config --robot ur5 --seam "line A=0,0,0 B=0.05,0,0" --config elbow=down,wrist=flip --duration 4
json_check $tmp/config.json "d['status'] in ('completed', 'stopped') and d['faults']==[]" "ur5 from elbow=down,wrist=flip"
expect_exit 2 "$WELDTRACK" run --robot ur5 --seam "line A=0,0,0 B=0.05,0,0" --config elbow=sideways
expect_err "elbow=sideways" "$WELDTRACK" run --robot ur5 --seam "line A=0,0,0 B=0.05,0,0" --config elbow=sideways
expect_exit 2 "$WELDTRACK" run --robot ur5 --seam "line A=0,0,0 B=0.05,0,0" --q0 0,0,0
expect_exit 2 "$WELDTRACK" run --robot ur5 --seam "line A=0,0,0 B=0.05,0,0" --q0 0,0,0,0,0,9
expect_err "joint wrist_3" "$WELDTRACK" run --robot ur5 --seam "line A=0,0,0 B=0.05,0,0" --q0 0,0,0,0,0,9
expect_exit 2 "$WELDTRACK" run --robot ur5 --seam "line A=0,0,0 B=0.05,0,0" --q0 0,0,0,0,0,0 --config wrist=flip
expect_exit 1 "$WELDTRACK" run --robot rtt --seam "line A=0,0,0 B=0.05,0,0" --config elbow=up

# 6. honest results: the workpiece moves for every seam, the summary measures against it
run_rc 1 moved --robot rtt --seam "helix R=0.05 b=0.01 turns=2" --duration 20 --inject offset=0.003,0,0@10
json_check $tmp/moved.json "d['status']=='off-seam' and d['pos_err_max_m'] < 1e-4 and 2.95e-3 < d['seam_err_max_m'] < 3.1e-3 and 'off the actual seam' in d['reason']" "3 mm offset at 10 s: the controller tracks its reference, the seam error shows 3 mm: off-seam"
run_rc 0 nudged --robot rtt --seam "helix R=0.05 b=0.01 turns=2" --duration 20 --inject offset=0.0005,0,0@10
json_check $tmp/nudged.json "d['status']=='stopped' and 4.9e-4 < d['seam_err_max_m'] < 5.5e-4 and d['seam_err_rms_m'] > 10 * d['pos_err_rms_m']" "0.5 mm offset: within the tolerance, the seam error says 0.5 mm"
run_rc 0 turned --robot rtt --seam "helix R=0.05 b=0.01 turns=2" --duration 20 --inject rot=0,0,2@10
# independently: 2 degrees about the helix axis move its points by R·2π/180 = 1.745 mm
json_check $tmp/turned.json "1.74e-3 < d['seam_err_max_m'] < 1.80e-3" "rot=0,0,2 about the seam's origin: 1.75 mm on the 50 mm helix"
run_rc 0 force_moved --robot pp_gantry --seam "curve shape=ellipse a=0.1 b=0.07" --force 40 --inject offset=0.002,0.001,0@20
json_check $tmp/force_moved.json "d['status']=='completed' and d['seam_err_max_m'] < 1.5e-3" "force mode follows the moved edge: the seam error stays at the tool-tip radius"
run_rc 0 still --robot rtt --seam "helix R=0.05 b=0.01 turns=1" --duration 6
json_check $tmp/still.json "d['seam_err_rms_m']==d['pos_err_rms_m'] and d['seam_err_max_m']==d['pos_err_max_m']" "nothing moved: the seam error is the position error"
# an abort: the reason carries its numbers with their units, the tolerance and what to change
run_rc 1 unsettled --robot-file "$(dirname "$0")/../../robots/ir16.robot" --seam "line A=0,-0.15,0 B=0,0.15,0" --dob off --torch spin=fixed
json_check $tmp/unsettled.json "d['status']=='aborted' and ' mm' in d['reason'] and 'mrad' in d['reason'] and 'tolerance' in d['reason'] and '--start-tol' in d['reason'] and d['pos_err_rms_m'] is None" "not settled: residual and tolerance in mm / mrad, the options named"
expect_exit 2 "$WELDTRACK" run --robot rtt --seam helix --inject rot=0,0,120@1
expect_exit 2 "$WELDTRACK" run --robot rtt --seam helix --inject rot=1,2@1
expect_exit 2 "$WELDTRACK" run --robot rtt --seam helix --inject rot=0,0,2@1 --transport lcm
# the command line's conventions (host/commands.def) hold for these options too
expect_exit 0 "$WELDTRACK" run --robot rtt --seam "line A=0,0,0 B=0.05,0,0" --speed-limit=auto --dob=off --duration 1 --quiet
expect_exit 2 "$WELDTRACK" run --robot rtt --seam "line A=0,0,0 B=0.05,0,0" --dob 80 --dob 60 --duration 1 --quiet
expect_exit 2 "$WELDTRACK" run --robot ur5 --seam "line A=0,0,0 B=0.05,0,0" --config wrist=flip --config elbow=up --duration 1 --quiet
# the controller process takes the observer's rate too (run passes --dob on; tests/lcm/test_transport.sh)
expect_exit 2 "$WELDTRACK" ctrl --hal lcm --robot rtt --dob fast
expect_err "--dob 'fast'" "$WELDTRACK" ctrl --hal lcm --robot rtt --dob fast
expect_exit 2 "$WELDTRACK" ctrl --hal lcm --robot rtt --dob 900
finish
