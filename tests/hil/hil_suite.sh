#!/usr/bin/env bash
# hil_suite.sh BUILD — the HIL runs on a live vcan bus; runs under
# scripts/vcan-run.sh (in the VM or natively, WT_CAN_IF = vcan0). Every run is
# `weldtrack run --transport can` (controller and simulator as two processes,
# this shell's run the supervisor) writing its JSON summary and its files
# (--can-dir) to $WT_VCAN_OUT; tests/hil/hil_check.py judges them on the host
# afterwards (Python is slow in an emulated guest). This script only fails
# when a run could not be made at all.
#
#   saddle     (last) the demo's ur5 saddle (R 0.1, r 0.05, 90 deg, torch at 45 deg)
#              with a 1 mm 1 Hz sine weave over CAN FD, the job sent over the bus:
#              natively the whole seam, in the VM its first ${WT_HIL_SADDLE_S:-9} s
#   lockstep   the demo helix (rtt, R 0.05 m, pitch 0.01 m, 2 turns, 10 mm/s):
#              natively the whole seam; in the VM its first
#              ${WT_HIL_LOCKSTEP_S:-10} s (the TCG guest runs the simulator at
#              0.13-0.21x real time: the whole 64 s seam would take 5-8 minutes);
#              WT_HIL_FULL=1 runs the whole seam there too
#   rt         real time at 1 kHz for 10 s, if the platform can carry it —
#              the rule, measured here, is in docs/can.md and printed below;
#              where it cannot, a 2 s informational run shows what happens
#   faults     bit flip, repeated frame, counter jump, 2 and 3 corrupted
#              frames in a row (one run), 4 in a row (the watchdog), a silent
#              simulator, bus-off, error-passive
set -u
B=${1:?usage: hil_suite.sh BUILD}
cd "$(dirname "$0")/../.."
: "${WT_CAN_IF:?run under scripts/vcan-run.sh}" "${WT_VCAN_OUT:?run under scripts/vcan-run.sh with WT_VCAN_OUT}"
O=$WT_VCAN_OUT
W=$B/bin/weldtrack
H="helix R=0.05 b=0.01 turns=2"
bad=0
echo "$WT_VCAN_PATH" > "$O/path.txt"
echo "== HIL over CAN: path $WT_VCAN_PATH, kernel $(uname -r), $(nproc) CPUs, bus $WT_CAN_IF"

run() { # NAME ARGS... : weldtrack run --transport can, the rtt helix, summary to $O/NAME.json
  local n=$1; shift
  run_job "$n" --robot rtt --seam "$H" --speed 0.01 --can-if "$WT_CAN_IF" "$@"
}

run_job() { # NAME ARGS... : weldtrack run --transport can ARGS, summary to $O/NAME.json
  local n=$1; shift
  local t0 t1
  t0=$(date +%s%N)
  "$W" run --transport can --quiet --json --can-dir "$O/$n" "$@" > "$O/$n.json" 2> "$O/$n.err"
  local rc=$?
  t1=$(date +%s%N)
  echo "$rc" > "$O/$n.rc"
  echo "   $n: exit $rc, $(( (t1 - t0) / 1000000 )) ms wall: $(head -c 300 "$O/$n.json")"
  if [ ! -s "$O/$n.json" ]; then
    echo "   $n: no summary; stderr:"; sed 's/^/     /' "$O/$n.err" | head -40
    bad=1
  fi
}

echo "== lockstep: the demo helix over CAN"
if [ "$WT_VCAN_PATH" = vm ] && [ "${WT_HIL_FULL:-0}" != 1 ]; then
  LS=${WT_HIL_LOCKSTEP_S:-10}
  echo "   (VM path: the first $LS s of the seam; WT_HIL_FULL=1 for all of it)"
  echo "$LS" > "$O/lockstep_duration.txt"
  run lockstep --duration "$LS"
else
  echo "full" > "$O/lockstep_duration.txt"
  run lockstep
fi

echo "== timer probe (1 ms clock_nanosleep wake-ups) on this platform"
"$B/tests/can/cpubench" > "$O/cpubench.txt" || { echo "   cpubench failed"; bad=1; }
cat "$O/cpubench.txt" | sed 's/^/   /'

echo "== real time: can this platform carry it? (rule: docs/can.md)"
S=$(awk '$1 == "sim_step_us_p99" { print $2 }' "$O/lockstep/bus.txt" 2>/dev/null)
C=$(grep -o '"cycle_us_p99":[0-9.e+-]*' "$O/lockstep.json" 2>/dev/null | cut -d: -f2)
Wl=$(awk '$2 == "period_late_us" { print $4 }' "$O/cpubench.txt" 2>/dev/null)
if [ -z "$S" ] || [ -z "$C" ] || [ -z "$Wl" ]; then
  echo "   cannot decide: a measurement is missing (sim step '$S', ctrl cycle '$C', wake-up '$Wl')"
  echo "undecided" > "$O/rt_decision.txt"
  bad=1
else
  verdict=$(awk -v s="$S" -v c="$C" -v w="$Wl" 'BEGIN { h = 500; print ((s + w <= h && c + w <= h) ? "possible" : "impossible") }')
  printf 'verdict %s\nsim_step_us_p99 %s\nctrl_cycle_us_p99 %s\nwake_late_us_p99 %s\nperiod_us 1000\n' \
    "$verdict" "$S" "$C" "$Wl" > "$O/rt_decision.txt"
  echo "   sim step p99 $S us, controller cycle p99 $C us, wake-up lateness p99 $Wl us, period 1000 us:"
  echo "   possible iff sim + wake-up <= 500 us and controller + wake-up <= 500 us -> $verdict"
  if [ "$verdict" = possible ]; then
    run rt --realtime --duration 10
  else
    echo "   informational run (2 s, not judged but for E2E frame errors and a clean teardown):"
    run rt --realtime --duration 2
  fi
fi

echo "== bus faults (lockstep; injected by the simulator at t = 1.0 s, in the weld)"
run nonfatal --duration 1.4 --can-inject flip,joint=1,at=1.0 --can-inject repeat,joint=2,at=1.1 \
  --can-inject jump,joint=3,at=1.2 --can-inject flip,joint=1,at=1.25,count=3 --can-inject flip,joint=3,at=1.3,count=2
run krow --duration 3 --can-inject flip,joint=2,at=1.0,count=4
run silent --duration 3 --can-inject silent,at=1.0
run busoff --duration 3 --can-inject busoff,at=1.0
run passive --duration 3 --can-inject passive,at=1.0

echo "== lockstep: the demo's ur5 saddle, torch at 45 deg, with a weave, over CAN FD (the whole job sent over the bus)"
# last: the longest run (6 joints on FD; in a TCG guest about 0.02x real time)
SADDLE=(--robot ur5 --seam "saddle R=0.1 r=0.05 angle=90" --torch "work=45" --weave "sine amp=0.001 freq=1" --speed 0.01
   --can-if "$WT_CANFD_IF")
if [ "$WT_VCAN_PATH" = vm ] && [ "${WT_HIL_FULL:-0}" != 1 ]; then
  SS=${WT_HIL_SADDLE_S:-9}
  echo "   (VM path: the first $SS s, the approach and 3 s of weld, 3 weave periods; WT_HIL_FULL=1 for all of it)"
  echo "$SS" > "$O/saddle_duration.txt"
  run_job saddle "${SADDLE[@]}" --duration "$SS"
else
  echo "full" > "$O/saddle_duration.txt"
  run_job saddle "${SADDLE[@]}"
fi

[ $bad -eq 0 ] && echo "hil suite: all runs made ($WT_VCAN_PATH)" || echo "hil suite: some runs could not be made"
exit $bad
