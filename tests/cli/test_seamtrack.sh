#!/bin/bash
# Seam tracking with the laser line sensor (issue 12 §4–§5), in process:
# `weldtrack run --sensor "laser …" --workpiece "…"` on a part that is not
# where the program says. Bounds against the ACTUAL seam (the simulator's
# truth), after the start:
#  - ur5 line fillet, 2 mm / 1° fit-up and a 2 mm bow: without the sensor
#    the error equals the fit-up error (checked against an independent
#    computation of the actual seam below); with it RMS <= 0.1 mm, max <= 0.3 mm;
#  - the same with a V-groove joint; with 30 ms latency and 5 % outliers;
#  - a correction beyond its limit stops the weld ("seam lost", aborted); no joint
#    in view at the start refuses the weld ("seam not found"); --out's run.csv
#    has the actual seam;
#  - a silent sensor trips its watchdog (fault);
#  - the ur5 saddle at 45° and a helix on displaced, distorted parts: RMS <= 0.15 mm,
#    max <= 0.4 mm (the saddle also blind, for the number beside it);
#  - the line fillet over LCM (two processes, features on WELDTRACK_SEAM_FEATURE);
#  - usage: bad keys, a transport without a seam sensor (CAN), sensor_dropout without a sensor.
set -u
. "$(dirname "$0")/lib.sh"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
W=$WELDTRACK
LINE="line A=0,0,0 B=0.2,0,0"
PART="offset=0,0.002,0 rot=0,0,1 bow=0.002"

run_json() { # NAME WANT_EXIT ARGS...
  local name=$1 want=$2; shift 2
  "$W" run --quiet --json "$@" > "$tmp/$name.json" 2> "$tmp/$name.err"
  local rc=$?; checks=$((checks+1))
  if [ $rc -ne "$want" ]; then echo "FAIL: $name: exit $rc, want $want: $(tail -3 "$tmp/$name.err") $(cat "$tmp/$name.json")"; fails=$((fails+1)); fi
}
json_check() { # NAME 'python expression over d' DESCRIPTION
  checks=$((checks+1))
  if ! python3 -c "import json,sys; d=json.load(open('$tmp/$1.json')); sys.exit(0 if ($2) else 1)" 2>/dev/null; then
    echo "FAIL: $1: $3: $2 -- $(cat "$tmp/$1.json")"; fails=$((fails+1))
  fi
}
say() { python3 -c "import json; d=json.load(open('$tmp/$1.json')); print('  $1:', d['status'], *['%s=%s' % (k, d.get(k)) for k in ('seam_err_rms_m','seam_err_max_m','seam_err_converge_s','correction_max_m','sensor_profiles','sensor_features','sensor_rejected','sensor_dropped')])"; }

# The fit-up error the torch sees when it follows the program: the distance
# from the nominal seam to the actual one (rigid rotation about the start,
# offset, a vertical circular bow of sagitta A), sampled densely — an
# independent model of sim/wt_workpiece.h's part.
read -r WANT_RMS WANT_MAX < <(python3 - <<'EOF'
import math
L, A, th, off = 0.2, 0.002, math.radians(1.0), 0.002
rho = (L * L / 4 + A * A) / (2 * A)
def actual(u):  # the actual seam at nominal arc length u (straight past the ends)
    uc = min(max(u, 0.0), L)
    b = math.sqrt(rho * rho - (uc - L / 2) ** 2) - (rho - A)
    x, y, z = u, 0.0, b
    return (math.cos(th) * x - math.sin(th) * y, math.sin(th) * x + math.cos(th) * y + off, z)
pts = [actual(-0.02 + i * 1e-5) for i in range(24001)]
errs = []
for k in range(2001):
    s = k * L / 2000
    errs.append(min(math.dist((s, 0.0, 0.0), p) for p in pts[max(0, int((s + 0.02) / 1e-5) - 800):int((s + 0.02) / 1e-5) + 800]))
print(math.sqrt(sum(e * e for e in errs) / len(errs)), max(errs))
EOF
)
echo "  the fit-up error along the nominal seam (independent model): RMS $WANT_RMS m, max $WANT_MAX m"

# ---- the ur5 line fillet: without and with the sensor
run_json blind 1 --robot ur5 --seam "$LINE" --torch "work=45" --speed 0.01 --workpiece "$PART"
say blind
json_check blind "d['status'] == 'off-seam' and 'actual seam' in d['reason']" "off-seam, exit 1: the weld followed the program, the part was elsewhere (issue 11's honest summary)"
json_check blind "abs(d['seam_err_rms_m'] - $WANT_RMS) < 0.03 * $WANT_RMS" "without a sensor the error is the fit-up error (RMS)"
json_check blind "abs(d['seam_err_max_m'] - $WANT_MAX) < 0.02 * $WANT_MAX" "... and its max"
json_check blind "d['pos_err_rms_m'] < 2e-5" "the nominal path itself is followed"
json_check blind "all(d[k] is None for k in ('correction_max_m','sensor_profiles','sensor_features','sensor_rejected','sensor_dropped','seam_err_converge_s'))" "no sensor: its numbers are null"

run_json fillet 0 --robot ur5 --seam "$LINE" --torch "work=45" --speed 0.01 --workpiece "$PART" --sensor "laser lookahead=0.03 rate=200 latency=0.01 noise=3e-5"
say fillet
json_check fillet "d['status'] == 'completed'" "tracked weld completed"
json_check fillet "d['seam_err_rms_m'] <= 1e-4 and d['seam_err_max_m'] <= 3e-4" "with the sensor: RMS <= 0.1 mm, max <= 0.3 mm"
json_check fillet "d['seam_err_converge_s'] is not None and d['seam_err_converge_s'] < 2.0" "within 0.2 mm soon after the start"
json_check fillet "abs(d['correction_max_m'] - $WANT_MAX) < 2e-4" "the correction is the fit-up error"
json_check fillet "d['sensor_features'] > 0.9 * 200 * d['weld_time_s'] and d['sensor_profiles'] >= d['sensor_features'] + d['sensor_rejected'] + d['sensor_dropped'] and d['sensor_dropped'] == 0" "the sensor's counts (a feature for nearly every profile of the weld)"
json_check fillet "d['pos_err_rms_m'] < 3e-5" "pos_err_* are against the corrected reference"

# ---- the same over LCM: the scanner with the simulator process (`weldtrack sim --io lcm --track-…`),
#      its features on WELDTRACK_SEAM_FEATURE, the controller process (`weldtrack ctrl --hal lcm`) corrects
run_json lcm 0 --robot ur5 --seam "$LINE" --torch "work=45" --speed 0.02 --workpiece "$PART" --sensor "laser" --transport lcm
say lcm
json_check lcm "d['status'] == 'completed' and d['transport'] == 'lcm' and d['seam_err_rms_m'] <= 1e-4 and d['seam_err_max_m'] <= 3e-4" "over LCM: RMS <= 0.1 mm, max <= 0.3 mm"
json_check lcm "d['sensor_features'] > 0.9 * 200 * d['weld_time_s'] and d['sensor_profiles'] >= d['sensor_features'] + d['sensor_rejected'] + d['sensor_dropped'] and abs(d['correction_max_m'] - $WANT_MAX) < 2e-4" "over LCM: the controller's counts and correction (its ctrl_status)"

# ---- a V-groove joint (vertical torch over the groove)
run_json vgroove 0 --robot ur5 --seam "$LINE joint=vgroove" --speed 0.01 --workpiece "$PART" --sensor "laser"
say vgroove
json_check vgroove "d['status'] == 'completed' and d['seam_err_rms_m'] <= 1e-4 and d['seam_err_max_m'] <= 3e-4" "V-groove: RMS <= 0.1 mm, max <= 0.3 mm"

# ---- latency 30 ms and 5 % outliers: the bounds still hold
run_json latency 0 --robot ur5 --seam "$LINE" --torch "work=45" --speed 0.01 --workpiece "$PART" --sensor "laser latency=0.03 outliers=0.05"
say latency
json_check latency "d['status'] == 'completed' and d['seam_err_rms_m'] <= 1e-4 and d['seam_err_max_m'] <= 3e-4" "30 ms, 5 % outliers: RMS <= 0.1 mm, max <= 0.3 mm"

# ---- no seam search (seek=0): the start pose is taken from what the sensor sees a look-ahead on (constant
#      extrapolation), 0.5 mm off for a 1 deg turn over 30 mm: seam_err_converge_s measures the catching up
run_json noseek 0 --robot ur5 --seam "$LINE" --torch "work=45" --speed 0.02 --workpiece "$PART" --sensor "laser seek=0"
say noseek
json_check noseek "d['status'] == 'completed' and d['seam_err_converge_s'] is not None and 0.3 < d['seam_err_converge_s'] < 5" "without the seam search the start is off and the error converges (0.2 mm) within 5 s"

# ---- a correction beyond its limit: the seam is lost, the weld stops with its reason
run_json lost 1 --robot ur5 --seam "$LINE" --torch "work=45" --speed 0.02 --workpiece "$PART" --sensor "laser max_corr=0.003" --out "$tmp/lost_out"
say lost
json_check lost "d['status'] == 'aborted' and 'seam lost' in d['reason']" "aborted: seam lost"
json_check lost "d['correction_max_m'] <= 0.003 + 1e-6 and d['seam_err_max_m'] < 1.5e-3" "never corrected beyond the limit; tracked until then"
# --out: run.csv carries the actual seam (xa, ya, za) beside the reference and the true TCP
checks=$((checks+1))
if ! python3 - "$tmp/lost_out/run.csv" <<'EOF'
import csv, math, sys
rows = [r for r in csv.DictReader(open(sys.argv[1])) if r["phase"] == "weld" and r["xa"] != "nan"]
assert len(rows) > 1000, len(rows)
d = max(math.dist([float(r[k]) for k in "xyz"], [float(r[k]) for k in ("xa", "ya", "za")]) for r in rows)
off = max(abs(float(r["ya"]) - 0.102) for r in rows[-10:])  # the part is 2 mm + 1 deg off the program at y = 0.1
assert d < 3e-4 and off > 1e-4, (d, off)
EOF
then echo "FAIL: lost: run.csv lacks the actual seam, or the torch was not on it"; fails=$((fails+1)); fi

# ---- no joint in view at the start (the part 4 mm off, a 4 mm wide laser line): the weld is refused
run_json notfound 1 --robot ur5 --seam "$LINE" --torch "work=45" --speed 0.02 --workpiece "offset=0,0.004,0" --sensor "laser fov=0.004"
json_check notfound "d['status'] == 'aborted' and 'seam not found' in d['reason'] and d['weld_time_s'] == 0" "seam not found: no weld"

# ---- the sensor falls silent: its watchdog
run_json silent 1 --robot ur5 --seam "$LINE" --torch "work=45" --speed 0.02 --workpiece "$PART" --sensor "laser" --inject sensor_dropout@14 --duration 20
say silent
json_check silent "d['status'] == 'fault' and 'seam sensor watchdog' in d['reason'] and d['weld_time_s'] > 1" "fault during the weld: the seam sensor's watchdog"

# ---- the ur5 saddle at 45 degrees, displaced and distorted
SADDLE="saddle R=0.1 r=0.05 angle=45 origin=0.45,0.1,0.1 rot=0,0,90 bisect=1"
run_json saddle 0 --robot ur5 --seam "$SADDLE" --speed 0.02 --workpiece "offset=0.001,0.001,0 rot=0.5,0,0 bow=0.001" --sensor "laser lookahead=0.02"
say saddle
json_check saddle "d['status'] == 'completed' and d['seam_err_rms_m'] <= 1.5e-4 and d['seam_err_max_m'] <= 4e-4" "saddle 45: RMS <= 0.15 mm, max <= 0.4 mm"

run_json saddle_blind 0 --robot ur5 --seam "$SADDLE" --speed 0.02 --workpiece "offset=0.001,0.001,0 rot=0.5,0,0 bow=0.001"
say saddle_blind
json_check saddle_blind "d['status'] == 'completed' and d['seam_err_rms_m'] > 0.5e-3" "the same saddle blind: the fit-up error (the number beside the tracked one)"

# ---- a helix around a pipe, distorted (the ur5: a torch-fixed sensor needs the torch to turn with the
#      joint around the pipe, which the 3-axis rtt cannot: its tool turns about the world z only)
run_json helix 0 --robot ur5 --seam "helix R=0.05 b=0.01 turns=1" --torch "work=45" --speed 0.02 --workpiece "offset=0.001,0.001,0 bow=0.001 wave=0.0005,0.1" --sensor "laser"
say helix
json_check helix "d['status'] == 'completed' and d['seam_err_rms_m'] <= 1.5e-4 and d['seam_err_max_m'] <= 4e-4" "helix: RMS <= 0.15 mm, max <= 0.4 mm"

# ---- usage
run_json badsensor 2 --robot ur5 --seam "$LINE" --sensor "laser rat=200"
json_check badsensor "d['status'] == 'refused' and \"unknown key 'rat'\" in d['reason']" "a bad --sensor key is named"
run_json badpart 2 --robot ur5 --seam "$LINE" --workpiece "bo=0.002"
json_check badpart "d['status'] == 'refused' and 'bo' in d['reason']" "a bad --workpiece key is named"
run_json can 2 --robot ur5 --seam "$LINE" --sensor "laser" --transport can
json_check can "d['status'] == 'refused' and 'not over --transport can' in d['reason']" "no seam sensor over CAN yet: refused, not ignored"
run_json nosensor 2 --robot ur5 --seam "$LINE" --inject sensor_dropout@1
json_check nosensor "'needs --sensor' in d['reason']" "sensor_dropout needs a sensor"
run_json spin 2 --robot ur5 --seam "$LINE" --torch "work=45 spin=free" --sensor "laser"
json_check spin "d['status'] == 'refused' and 'spin=fixed' in d['reason']" "a sensor fixed to the torch and a free spin: refused, naming the way out"
run_json force 2 --robot pp_gantry --seam "curve" --force 10 --sensor "laser"
json_check force "d['status'] == 'refused'" "no seam sensor in force mode"

finish
