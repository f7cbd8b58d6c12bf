#!/usr/bin/env bash
# vcan_suite.sh BUILD — the CAN tests that need a live (virtual) bus. Runs
# under scripts/vcan-run.sh (WT_CAN_IF classic, WT_CANFD_IF FD), in the VM or
# natively; writes its benchmark to $WT_VCAN_OUT when set.
set -u
B=${1:?usage: vcan_suite.sh BUILD}
cd "$(dirname "$0")/../.."
: "${WT_CAN_IF:?run under scripts/vcan-run.sh}" "${WT_CANFD_IF:?run under scripts/vcan-run.sh}"
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
t_last=$(date +%s%N)
lap() { local t; t=$(date +%s%N); echo "   ($(( (t - t_last) / 1000000 )) ms)"; t_last=$t; }
echo "== what the command sees ($WT_VCAN_PATH)"
echo "   $(id -un) in $PWD, $(nproc) CPUs, kernel $(uname -r); links: $(ip -br link | awk '{print $1 "(" $2 ")"}' | tr '\n' ' ')"
for m in / /tmp /dev/shm "$PWD/$B"; do
  echo "   $m: $(findmnt -n -o FSTYPE,OPTIONS --target "$m" | cut -c1-60)"
done
echo "   /dev/shm holds $(ls -A /dev/shm | wc -l) entries; network namespaces: $(unshare -n true 2>/dev/null && echo usable || echo NOT usable)"
ip -d link show "$WT_CAN_IF" | grep -q "mtu 16 " || fail "$WT_CAN_IF is not a classic (MTU 16) interface"
ip -d link show "$WT_CANFD_IF" | grep -q "mtu 72 " || fail "$WT_CANFD_IF is not an FD (MTU 72) interface"

echo "== socket layer: $B/tests/can/test_socketcan"
"$B/tests/can/test_socketcan" || fail "test_socketcan"
lap

echo "== candump of a live run (decoded by tests/can/check_capture.sh)"
cap=${WT_VCAN_OUT:-$tmp}
candump "$WT_CAN_IF" "$WT_CANFD_IF" > "$cap/capture.txt" 2>&1 &
dump=$!
sleep 1 # candump binds before the frames go out
"$B/tests/can/test_socketcan" --emit > "$cap/emitted.txt" || fail "test_socketcan --emit"
sleep 1
kill "$dump"
wait "$dump" 2>/dev/null
echo "   captured $(wc -l < "$cap/capture.txt") frames"
# decoding is Python (cantools + matplotlib imports): slow under TCG, so the
# host does it after the run when it gave us WT_VCAN_OUT
if [ -z "${WT_VCAN_OUT:-}" ]; then
  tests/can/check_capture.sh "$cap" || fail "live capture decode"
fi
lap

echo "== CPU and timer benchmark ($WT_VCAN_PATH)"
"$B/tests/can/cpubench" | tee "$tmp/bench.txt" || fail "cpubench"
[ -n "${WT_VCAN_OUT:-}" ] && cp "$tmp/bench.txt" "$WT_VCAN_OUT/cpubench.$WT_VCAN_PATH"
lap

echo "== the whole job over CAN FD: the ur5 saddle, torch at 45 deg, a weave (weldtrack run --transport can)"
# the job message travels in JobDataFD segments (segment 2 lost once: the
# transfer resumes), the controller's log says what arrived, the run starts
# and is stopped; then a job with one byte corrupted behind a valid E2E: the
# controller refuses it by its CRC-32 and never moves
J=(--robot ur5 --seam "saddle R=0.1 r=0.05 angle=90" --torch "work=45" --weave "sine amp=0.001 freq=0.5"
   --speed 0.01 --transport can --can-if "$WT_CANFD_IF" --quiet --json)
jd=${WT_VCAN_OUT:-$tmp}
"$B/bin/weldtrack" run "${J[@]}" --duration 3 --can-inject job-drop=2 --can-dir "$jd/job" --log "$jd/job.candump" \
  > "$jd/job.json" 2> "$jd/job.err"
rc=$?
[ $rc -eq 0 ] || fail "saddle over CAN: exit $rc: $(head -c 600 "$jd/job.err")"
grep -q '"status":"stopped"' "$jd/job.json" || fail "saddle over CAN: not stopped: $(head -c 400 "$jd/job.json")"
grep -q '"faults":\[\]' "$jd/job.json" || fail "saddle over CAN: faults: $(head -c 400 "$jd/job.json")"
grep -q 'job slot 0: .* bytes: saddle, 0.3197 m at 10.0 mm/s, torch work 45.0 deg travel 0.0 deg, weave sine 1.00 mm 0.50 Hz' \
  "$jd/job/ctrl.log" || fail "the controller's log does not show the job as sent: $(grep 'job' "$jd/job/ctrl.log" | head -3)"
grep -q '^job_status READY' "$jd/job/bus.txt" || fail "job transfer: $(grep '^job_' "$jd/job/bus.txt" | tr '\n' ' ')"
awk '$1 == "job_resent" { exit !($2 >= 1) }' "$jd/job/bus.txt" || fail "the lost segment was not resent: $(grep '^job_' "$jd/job/bus.txt" | tr '\n' ' ')"
grep -q '^job_gaps [1-9]' "$jd/job/ctrl.stats" || fail "the controller saw no gap: $(grep '^job' "$jd/job/ctrl.stats" | tr '\n' ' ')"
[ "$(grep -c '##1' "$jd/job.candump")" -gt 100 ] || fail "--log: no candump lines of FD frames"
grep -q ' 602##1' "$jd/job.candump" || fail "--log: no JobDataFD frame"
echo "   $(grep '^job_' "$jd/job/bus.txt" | tr '\n' ' ')"
"$B/bin/weldtrack" run "${J[@]}" --duration 3 --can-inject job-flip=30 --can-dir "$jd/jobbad" > "$jd/jobbad.json" 2> "$jd/jobbad.err"
rc=$?
[ $rc -eq 1 ] || fail "corrupted job: exit $rc, want 1"
grep -q '"status":"refused"' "$jd/jobbad.json" && grep -q 'CORRUPTED' "$jd/jobbad.json" ||
  fail "corrupted job: not refused as CORRUPTED: $(head -c 400 "$jd/jobbad.json")"
grep -q '"weld_time_s":0,' "$jd/jobbad.json" || fail "corrupted job: the controller moved: $(head -c 400 "$jd/jobbad.json")"
grep -q 'job 0: .*CORRUPTED' "$jd/jobbad/ctrl.log" || fail "corrupted job: the controller's log: $(grep 'job' "$jd/jobbad/ctrl.log" | head -3)"
lap

echo "== vcan-run.sh's native path, in this kernel"
WT_VCAN=native scripts/vcan-run.sh sh -c 'ip -d link show vcan1 | grep -q "mtu 72 " && exit 7'
rc=$?
[ $rc -eq 7 ] || fail "native path: want CMD's exit 7, got $rc"
WT_VCAN=native WT_VCAN_TIMEOUT=2 scripts/vcan-run.sh sleep 30
rc=$?
[ $rc -eq 124 ] || fail "native path timeout: want 124, got $rc"
lap

if [ $fails -ne 0 ]; then echo "vcan suite: $fails failures"; exit 1; fi
echo "vcan suite: all passed ($WT_VCAN_PATH)"
