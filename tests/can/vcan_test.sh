#!/usr/bin/env bash
# vcan_test.sh BUILD — `make can-vcan-test`: tests/can/vcan_suite.sh under
# scripts/vcan-run.sh (one VM boot, or native), the decode of its live capture,
# then the CPU benchmark on the host (after the VM, so the two do not compete)
# and the guest/host speed ratio. Exit: non-zero if anything failed.
set -u
B=${1:?usage: vcan_test.sh BUILD}
cd "$(dirname "$0")/../.."
out=$B/vcan-out
rm -rf "$out" && mkdir -p "$out"
WT_VCAN_OUT=$out scripts/vcan-run.sh tests/can/vcan_suite.sh "$B"
rc=$?
if [ -f "$out/capture.txt" ]; then
  echo "== candump | cantools decode of the live capture"
  tests/can/check_capture.sh "$out" || { echo "FAIL: live capture decode"; rc=1; }
else
  echo "FAIL: no live capture in $out"
  rc=1
fi
if [ -f "$out/job.candump" ]; then
  echo "== the whole-job run's --log (candump -L) decodes with cantools"
  PY=${VENV:-.venv}/bin/python
  n=$(wc -l < "$out/job.candump")
  "$PY" -m cantools decode --single-line can/weldtrack.dbc < "$out/job.candump" > "$out/job.decoded" 2>&1 || { echo "FAIL: cantools decode of --log"; rc=1; }
  ok=$(grep -c '::' "$out/job.decoded")
  echo "   $n frames logged, $ok decoded; $(grep -c ':: JobDataFD(' "$out/job.decoded") JobDataFD, $(grep -c ':: JobAck(' "$out/job.decoded") JobAck"
  [ "$n" -gt 100 ] && [ "$ok" -eq "$n" ] || { echo "FAIL: not every logged frame decoded"; rc=1; }
  grep -q ':: JobDataFD(' "$out/job.decoded" && grep -q 'Status: READY' "$out/job.decoded" || { echo "FAIL: the job transfer is not in the log"; rc=1; }
else
  echo "FAIL: no --log of the whole-job run in $out"
  rc=1
fi
"$B/tests/can/cpubench" > "$out/cpubench.host" || { echo "FAIL: cpubench on the host"; exit 1; }
for p in vm native; do
  g=$out/cpubench.$p
  [ -f "$g" ] || continue
  awk -v path="$p" '
    FNR == NR && $2 == "cycle_ns" { host = $3 } FNR == NR && $2 == "period_late_us" { hl = $3 " / " $4 " / " $5 }
    FNR != NR && $2 == "cycle_ns" { guest = $3 } FNR != NR && $2 == "period_late_us" { gl = $3 " / " $4 " / " $5 }
    END {
      printf "vcan test: control-cycle work %.0f ns on the host, %.0f ns %s: %.1fx slower\n", host, guest, (path == "vm" ? "in the VM" : "natively"), guest / host
      printf "vcan test: 1 ms wake-up lateness (median / p99 / max, us): host %s, %s %s\n", hl, path, gl
    }' "$out/cpubench.host" "$g"
done
exit $rc
