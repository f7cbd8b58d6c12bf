#!/usr/bin/env bash
# hil_can.sh BUILD — `make hil-can`: tests/hil/hil_suite.sh on a vcan bus
# (scripts/vcan-run.sh: natively where the kernel can make vcan0, else in a
# virtme-ng VM; it fails when neither is possible), then the checks on the
# host (tests/hil/hil_check.py). The last line printed is the lockstep helix
# run's summary, the JSON object `weldtrack run --json` prints.
set -u
B=${1:?usage: hil_can.sh BUILD}
cd "$(dirname "$0")/../.."
out=$B/hil-out
rm -rf "$out" && mkdir -p "$out"
# the suite's runs take 5-15 minutes in a TCG guest on a loaded 2-core host
# (the lockstep helix alone 100-310 s, the ur5 saddle 200-450 s): a longer
# guard than vcan-run's 600 s default
WT_VCAN_OUT=$out WT_VCAN_TIMEOUT=${WT_VCAN_TIMEOUT:-1500} scripts/vcan-run.sh tests/hil/hil_suite.sh "$B"
rc=$?
if [ $rc -ne 0 ]; then
  echo "hil-can: the suite on the bus failed (exit $rc)"
fi
python3 tests/hil/hil_check.py "$out"
crc=$?
[ $rc -eq 0 ] && [ $crc -eq 0 ] && exit 0
exit 1
