#!/bin/bash
# The robust law on a plant that is not its model (issue 11 §2): weldtrack
# run in process, the torch in the controller's model, the simulated arm with
# one model error at a time (run --plant, host/plantspec.h):
#   link masses and inertias +30 % and -30 %, an unmodelled 3 kg payload,
#   joint friction x2 with stiction 1.5 x Coulomb, motor torque constant -10 %,
#   encoder noise (0.5 counts on top of the quantisation at the robot file's
#   resolution, which every run has), and all of them at once;
# rtt helix (R 0.05 m, pitch 0.01 m, 2 turns) and ur5 saddle (R 0.1, r 0.05,
# 90 deg, torch at 45 deg) at 10 mm/s: after the start ramp, position error
# RMS <= 0.05 mm and max <= 0.2 mm on the simulator's true TCP, completed, no
# faults. Before this law (the paper's computed torque alone, --dob off)
# the same runs never start: the torch does not settle at the start pose.
# ir16 (robots/ir16.robot, an industrial six-axis arm with 10-15 N m of
# Coulomb friction on its main axes) welds a line, an arc and a saddle
# within the same bounds. docs/dynamics.md §4.1, docs/run.md "Model errors".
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

HELIX=(--robot rtt --seam "helix R=0.05 b=0.01 turns=2" --speed 0.01)
SADDLE=(--robot ur5 --seam "saddle R=0.1 r=0.05 angle=90" --torch "work=45" --speed 0.01)
BOUNDS="d['status']=='completed' and d['faults']==[] and d['pos_err_rms_m'] <= 5e-5 and d['pos_err_max_m'] <= 2e-4"
declare -A PLANT=(
  [mass_up]="mass=1.3 inertia=1.3"
  [mass_down]="mass=0.7 inertia=0.7"
  [payload]="payload=3"
  [friction]="friction=2 stiction=1.5"
  [kt]="kt=0.9"
  [encoder]="noise=0.5"
  [all]="mass=1.3 inertia=1.3 payload=3 friction=2 stiction=1.5 kt=0.9 noise=0.5"
)
# Every error at once, and the torch left out of the model (below), sag at the
# brake release and lag in the fast approach move before the observer has
# caught up: measured on the TCP up to 0.9 mm (rtt, all), 1.98 mm (ur5, all),
# 2.3 mm (rtt, no torch: its approach runs phi1 at 0.5 rad/s). The approach is
# supervised in joint space against err_abort_m / lever_j with lever_j the
# joint's LONGEST possible reach (firmware/wt_ctl_sup.c: rtt's phi1 2 m where
# the arm works at 0.67 m, so 1.0 mrad), which the default 2 mm trips; these
# runs allow 5 mm (10 mm without the torch) there. The weld's bounds asserted
# are the same. Every error at once also needs a faster observer: with the
# default ω_d = 80/s the ur5 saddle (started in the branch the UR closed-form
# IK picks) peaks at 0.218 mm as all six joints break away at the weld's
# start against 3x the model's Coulomb friction; ω_d = 120/s (stable for
# true/model inertia >= 0.5 with one period of delay, scripts/dob_stability.py)
# holds 0.150 mm.
declare -A ABORT=([all]="--abort-error 0.005 --dob 120")
for c in mass_up mass_down payload friction kt encoder all; do
  # shellcheck disable=SC2086
  run_rc 0 "helix_$c" "${HELIX[@]}" --plant "${PLANT[$c]}" ${ABORT[$c]:-}
  json_check "$tmp/helix_$c.json" "$BOUNDS" "rtt helix, plant $c (${PLANT[$c]})"
  # shellcheck disable=SC2086
  run_rc 0 "saddle_$c" "${SADDLE[@]}" --plant "${PLANT[$c]}" ${ABORT[$c]:-}
  json_check "$tmp/saddle_$c.json" "$BOUNDS and d['ori_err_max_rad'] < 2e-3" "ur5 saddle, plant $c (${PLANT[$c]})"
done
# the table for the log (RMS / max in mm)
python3 - "$tmp" <<'EOF'
import json, sys
t = sys.argv[1]
for c in ["mass_up", "mass_down", "payload", "friction", "kt", "encoder", "all"]:
    r = [json.load(open(f"{t}/{j}_{c}.json")) for j in ("helix", "saddle")]
    print(f"  {c:10s} rtt helix {1e3*r[0]['pos_err_rms_m']:.4f} / {1e3*r[0]['pos_err_max_m']:.4f} mm"
          f"   ur5 saddle {1e3*r[1]['pos_err_rms_m']:.4f} / {1e3*r[1]['pos_err_max_m']:.4f} mm")
EOF

# before: the paper's law alone cannot even start with a model error
run_rc 1 helix_payload_paper "${HELIX[@]}" --plant "payload=3" --dob off
json_check "$tmp/helix_payload_paper.json" "d['status']=='aborted' and d['weld_time_s']==0 and any('did not settle' in f or 'phi1' in f for f in d['faults'])" "the paper's law, 3 kg payload: not settled (or lagging in the approach), no arc"
run_rc 1 saddle_friction_paper "${SADDLE[@]}" --plant "friction=2 stiction=1.5" --dob off
json_check "$tmp/saddle_friction_paper.json" "d['status']=='aborted' and d['weld_time_s']==0 and any('did not settle' in f or 'off its reference' in f for f in d['faults'])" "the paper's law, friction x2: not settled (or lagging in the approach), no arc"
# the robust law without the torch in its model: the observer carries its weight
run_rc 0 helix_no_torch "${HELIX[@]}" --model-ee-mass off --duration 15 --abort-error 0.01
json_check "$tmp/helix_no_torch.json" "d['status']=='stopped' and d['faults']==[] and d['pos_err_rms_m'] <= 5e-5" "robust law, torch left out of the model: still within 0.05 mm"

# an industrial arm with realistic friction: a line, an arc and a saddle
IR=(--robot-file "$(dirname "$0")/../../robots/ir16.robot" --speed 0.01)
run_rc 0 ir_line "${IR[@]}" --seam "line A=0,-0.15,0 B=0,0.15,0"
json_check "$tmp/ir_line.json" "$BOUNDS and d['ori_err_max_rad'] < 2e-3" "ir16 line"
run_rc 0 ir_arc "${IR[@]}" --seam "arc R=0.1 sweep=180"
json_check "$tmp/ir_arc.json" "$BOUNDS and d['ori_err_max_rad'] < 2e-3" "ir16 arc"
# (spin=fixed: the spin planner of issue 18 finds no continuous spin from this start, s = 5 mm)
run_rc 0 ir_saddle "${IR[@]}" --seam "saddle R=0.1 r=0.05 angle=90 origin=1.1,0,0.35 rot=0,0,-135" --torch spin=fixed
json_check "$tmp/ir_saddle.json" "$BOUNDS and d['ori_err_max_rad'] < 2e-3" "ir16 saddle"
run_rc 1 ir_line_paper "${IR[@]}" --seam "line A=0,-0.15,0 B=0,0.15,0" --dob off --torch spin=fixed
json_check "$tmp/ir_line_paper.json" "d['status']=='aborted' and any('did not settle' in f for f in d['faults'])" "ir16 with the paper's law: its friction stops the start settle"

# usage: a plant the simulator cannot be built with is refused before the run
expect_exit 2 "$WELDTRACK" run --robot rtt --seam helix --plant "weight=2"
expect_err "unknown key 'weight'" "$WELDTRACK" run --robot rtt --seam helix --plant "weight=2"
expect_exit 2 "$WELDTRACK" run --robot rtt --seam helix --plant "mass=20"
expect_exit 2 "$WELDTRACK" run --robot rtt --seam helix --plant "stiction=0.5"
expect_exit 2 "$WELDTRACK" run --robot rtt --seam helix --plant "mass=1,1"
expect_err "has 3 joints" "$WELDTRACK" run --robot rtt --seam helix --plant "mass=1,1"
expect_exit 2 "$WELDTRACK" run --robot rtt --seam helix --plant "mass=1.3 mass=1.2"
expect_exit 2 "$WELDTRACK" run --robot rtt --seam helix --plant "mass=1.3" --transport lcm
expect_exit 2 "$WELDTRACK" run --robot rtt --seam helix --dob -1
expect_exit 2 "$WELDTRACK" run --robot rtt --seam helix --dob fast
finish
