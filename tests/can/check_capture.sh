#!/usr/bin/env bash
# check_capture.sh DIR — DIR/capture.txt (candump of a live vcan run) decodes
# with `python -m cantools decode` (the README's recipe): every frame, every
# frame type that test_socketcan --emit listed in DIR/emitted.txt, and the
# known physical values it put in. Exit 0 or 1.
set -u
d=${1:?usage: check_capture.sh DIR}
cd "$(dirname "$0")/../.."
PY=${VENV:-.venv}/bin/python
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
n=$(wc -l < "$d/capture.txt")
"$PY" -m cantools decode --single-line can/weldtrack.dbc < "$d/capture.txt" > "$d/decoded.txt" || fail "cantools decode exited $?"
ok=$(grep -c '::' "$d/decoded.txt")
echo "   candump captured $n frames, cantools decoded $ok"
[ "$n" -eq 21 ] || fail "want 21 frames (9 on the classic bus + 12 on the FD bus), captured $n"
[ "$ok" -eq "$n" ] || fail "not every captured frame decoded"
for m in $(sed -n 's/^emitted //p' "$d/emitted.txt"); do
  grep -q ":: $m(" "$d/decoded.txt" || fail "$m not decoded"
done
[ "$(grep -c '^emitted ' "$d/emitted.txt")" -eq 14 ] || fail "test_socketcan --emit did not list all 14 frame types"
for want in "U0: 12.345 V" "U5: -47.5 V" "Position: 123456 counts" "State: RUNNING" "0C1  \[16\]"; do
  grep -q -- "$want" "$d/decoded.txt" || fail "live decode lacks '$want'"
done
grep -E ':: (VoltageCmd6|JointState0)\(' "$d/decoded.txt" | head -3 | sed 's/^/   /'
[ $fails -eq 0 ]
