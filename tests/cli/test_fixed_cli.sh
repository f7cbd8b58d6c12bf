#!/bin/bash
# weldtrack ik --fixed and weldtrack dyn --fixed: the Q31 path through the
# command line agrees with the float path (FK error of the q31 answer
# < 10 µm; voltages within 1 mV of the float law), and refuses what it
# cannot do.
set -u
. "$(dirname "$0")/lib.sh"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
json_check() {
  checks=$((checks+1))
  if ! python3 -c "import json,sys; d=json.load(open('$1')); sys.exit(0 if ($2) else 1)"; then
    echo "FAIL: $3: $2 -- $(cat "$1")"; fails=$((fails+1)); fi
}
for spec in "rtt 0.1,0.6,0.3" "rr_planar 0.45,0.2" "pp_gantry 0.1,0.3"; do
  set -- $spec
  "$WELDTRACK" ik --robot $1 --target $2 --fixed --json > $tmp/$1.json
  json_check $tmp/$1.json "d['status']=='ok' and d['error'] < 1e-5 and d['method']=='paper-q31'" "ik --fixed $1"
done
expect_exit 2 "$WELDTRACK" ik --robot ur5 --target 0.4,0.1,0.3 --fixed
expect_err "is not an rtt, rr or pp chain" "$WELDTRACK" ik --robot ur5 --target 0.4,0.1,0.3 --fixed
expect_exit 2 "$WELDTRACK" ik --robot rtt --pose 0.1,0.6,0.3,0,0,0 --fixed
expect_exit 1 "$WELDTRACK" ik --robot rtt --target 30,100,120 --fixed
for r in rtt rr_planar pp_gantry ur5; do
  "$WELDTRACK" dyn --robot $r --json > $tmp/f.json
  "$WELDTRACK" dyn --robot $r --fixed --json > $tmp/q.json
  checks=$((checks+1))
  python3 - $tmp/f.json $tmp/q.json <<'PY' || { echo "FAIL: dyn --fixed $r differs from the float law by >= 1 mV"; fails=$((fails+1)); }
import json, sys
f, q = (json.load(open(p)) for p in sys.argv[1:3])
assert q["fixed"] and not f["fixed"]
assert all(abs(a - b) < 1e-3 for a, b in zip(f["u"], q["u"])), (f["u"], q["u"])
assert f["saturated"] == q["saturated"]
PY
done
finish
