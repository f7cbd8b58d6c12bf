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
