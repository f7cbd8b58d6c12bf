#!/bin/bash
# weldtrack run --job F.toml|F.ini: a whole weld from a file, the command line
# overriding it, paths relative to the file, the refusals naming file:line and
# the key with a suggestion (exit 2).
set -u
. "$(dirname "$0")/lib.sh"
W=$WELDTRACK
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
PY=${WELDTRACK_PYTHON:-$ROOT/.venv/bin/python}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/cell"
cp "$ROOT/robots/ur5.robot" "$tmp/cell/arm.robot"
cat > "$tmp/cell/weld.toml" <<'T'
# a short fillet on the ur5, placed explicitly
[robot]
file = "arm.robot"          # relative to this file
[seam]
spec = "line A=0,0,0 B=0.03,0,0"
[placement]
origin = [0.45, 0.1, 0.1]
[torch]
work = 20
travel = -5
[travel]
speed = 0.01
accel = 0.2
jerk = 2
[run]
quiet = true
json = true
T
"$W" run --job "$tmp/cell/weld.toml" > "$tmp/a.json"
check "the job runs and completes" "$PY" -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["status"]=="completed" and abs(d["length_m"]-0.03)<1e-6, d' "$tmp/a.json"
(cd / && "$W" run --job "$tmp/cell/weld.toml" --speed 0.02 > "$tmp/b.json")
check "--speed on the command line overrides the file (half the weld time), from another folder" "$PY" - "$tmp/a.json" "$tmp/b.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
assert b["status"] == "completed" and b["weld_time_s"] < 0.7 * a["weld_time_s"], (a["weld_time_s"], b["weld_time_s"])
PY
expect_exit 0 "$W" run --job="$tmp/cell/weld.toml" --robot ur5 --seam "line A=0,0,0 B=0.02,0,0"
# the placement is used: far away, the same seam is out of reach
sed 's/origin = \[0.45, 0.1, 0.1\]/origin = [3, 0, 0]/' "$tmp/cell/weld.toml" > "$tmp/cell/far.toml"
expect_exit 1 "$W" run --job "$tmp/cell/far.toml"
expect_err "unreachable" "$W" run --job "$tmp/cell/far.toml"
# INI
cat > "$tmp/cell/weld.ini" <<'T'
; the same weld in INI
[robot]
preset = ur5
[seam]
spec = "line A=0,0,0 B=0.03,0,0"
[travel]
speed = 0.01
[run]
quiet = true
T
expect_exit 0 "$W" run --job "$tmp/cell/weld.ini"
# refusals: file:line, key, suggestion, exit 2
printf '[travel]\nsped = 0.01\n' > "$tmp/bad1.toml"
expect_exit 2 "$W" run --job "$tmp/bad1.toml"
expect_err "bad1.toml:2: [travel] sped: unknown key (did you mean 'speed'?)" "$W" run --job "$tmp/bad1.toml"
printf '[robot]\npreset = "ur5"\n[seam]\nspec = "line"\n[travel]\nspeed = 9\n' > "$tmp/bad2.toml"
expect_err "bad2.toml:6: [travel] speed: 9: must be in (0, 2] m/s" "$W" run --job "$tmp/bad2.toml"
printf '[seam\nspec = "line"\n' > "$tmp/bad3.toml"
expect_err "bad3.toml:1:" "$W" run --job "$tmp/bad3.toml"
expect_err "cannot open" "$W" run --job "$tmp/none.toml"
expect_err "--job needs a file" "$W" run --job
finish
