#!/bin/bash
# weldtrack seam/path/run with `points` seams: the fit is reported and
# bounded, helix points against the helix kind, the committed hand-made
# taught file, corners (unmarked: exit 2 naming the row; split on a 6-axis
# robot: refused before motion; blend: welded), bad files exit 2 naming
# file:line, a relative file= in a seam file is relative to that file.
set -u
. "$(dirname "$0")/lib.sh"
W=$WELDTRACK
D=$(cd "$(dirname "$0")/../data" && pwd)
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

python3 - "$tmp" <<'PY'
import math, sys
d = sys.argv[1]
R, c = 0.05, 0.01 / (2 * math.pi)
with open(f"{d}/helix.csv", "w") as f:
    f.write("x,y,z\n")
    for i in range(401):
        ph = 4 * math.pi * i / 400
        f.write(f"{R*math.cos(ph):.12f},{c*ph:.12f},{R*math.sin(ph):.12f}\n")
with open(f"{d}/L.csv", "w") as f:
    for i in range(21): f.write(f"{0.002*i:.4f},0,0\n")
    for i in range(1, 21): f.write(f"0.04,{0.002*i:.4f},0\n")
PY

# the fit is reported (summary and JSON) and within fit_tol
expect_out "points: $tmp/helix.csv: 401 rows" "$W" seam --seam "points file=$tmp/helix.csv normal=outward" --speed 0.01 --dt 0.1
expect_out "deviation max" "$W" seam --seam "points file=$tmp/helix.csv normal=outward" --speed 0.01 --dt 0.1
"$W" seam --seam "points file=$tmp/helix.csv normal=outward fit_tol=0.00001" --speed 0.01 --dt 0.1 --json > "$tmp/h.json"
check "JSON fit: deviation within fit_tol, 401 rows, spans" python3 - "$tmp/h.json" <<'PY'
import json, sys
f = json.load(open(sys.argv[1]))["seam"]["fit"]
assert f["rows"] == 401 and f["spans"] >= 8 and 0 <= f["dev_max_m"] <= 1e-5, f
assert f["angle_dev_max_rad"] is None and f["planar"] is False
PY
# helix points against the helix kind: κ, τ, frames along the whole plan
"$W" seam --seam "points file=$tmp/helix.csv normal=outward" --speed 0.01 --dt 0.05 --csv > "$tmp/p.csv"
"$W" seam --seam "helix R=0.05 b=0.01 turns=2" --speed 0.01 --dt 0.05 --csv > "$tmp/k.csv"
check "points vs helix kind: κ 3e-3 /m, τ 1e-3 /m, frames 1e-5, position 1e-7 m" python3 - "$tmp/p.csv" "$tmp/k.csv" <<'PY'
import csv, sys
a = list(csv.DictReader(open(sys.argv[1]))); b = list(csv.DictReader(open(sys.argv[2])))
assert len(a) == len(b) > 1000
def m(keys): return max(abs(float(r[k]) - float(q[k])) for r, q in zip(a, b) for k in keys)
assert m(["x", "y", "z"]) < 1e-7, m(["x", "y", "z"])
assert m(["tx", "ty", "tz", "nx", "ny", "nz", "bx", "by", "bz"]) < 1e-5
assert m(["kappa"]) < 3e-3 and m(["tau"]) < 1e-3, (m(["kappa"]), m(["tau"]))
PY
# the hand-made file in the tree: taught angles, planar
expect_out "taught angles within" "$W" seam --seam "points file=$D/taught_fillet.csv" --speed 0.01 --dt 0.1
expect_out "planar" "$W" seam --seam "points file=$D/taught_fillet.csv" --speed 0.01 --dt 0.1
expect_exit 0 "$W" seam --seam "points file=$D/taught_fillet.csv" --speed 0.01 --dt 0.01 --f32 --csv
expect_exit 0 "$W" path --robot ur5 --seam "points file=$D/taught_fillet.csv" --steps 10
# a seam file: file= relative to the seam file's folder
mkdir -p "$tmp/job"; cp "$D/taught_fillet.csv" "$tmp/job/pts.csv"
printf 'points\n  file=pts.csv   # next to this file\n  fit_tol=0.0002\n' > "$tmp/job/seam.txt"
expect_exit 0 "$W" seam --seam-file "$tmp/job/seam.txt" --speed 0.01 --dt 0.1
# corners
expect_exit 2 "$W" seam --seam "points file=$tmp/L.csv" --speed 0.01 --dt 0.1
expect_err "row 21: a corner (the path turns by 90.0°" "$W" seam --seam "points file=$tmp/L.csv" --speed 0.01 --dt 0.1
expect_out "2 segments" "$W" seam --seam "points file=$tmp/L.csv corner=split" --speed 0.01 --dt 0.1
expect_out "corner cut up to 2.071 mm" "$W" seam --seam "points file=$tmp/L.csv corner=blend:0.005" --speed 0.01 --dt 0.1
expect_err "corner=blend:0.05 needs" "$W" seam --seam "points file=$tmp/L.csv corner=blend:0.05" --speed 0.01 --dt 0.1
expect_exit 1 "$W" run --robot ur5 --seam "points file=$tmp/L.csv corner=split" --speed 0.01 --quiet
expect_err "does not reorient in place" "$W" run --robot ur5 --seam "points file=$tmp/L.csv corner=split" --speed 0.01 --quiet
# a weld along the blended L, and along the taught file, on the ur5
"$W" run --robot ur5 --seam "points file=$tmp/L.csv corner=blend:0.005" --speed 0.01 --quiet --json > "$tmp/run.json"
check "ur5 welds the blended L: completed, error < 0.1 mm" python3 - "$tmp/run.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
assert d["status"] == "completed" and d["pos_err_max_m"] < 1e-4, d
PY
# over LCM the controller process reads the points file itself
"$W" run --robot ur5 --seam "points file=$D/taught_fillet.csv" --speed 0.02 --transport lcm --quiet --json > "$tmp/lcm.json" 2>/dev/null
check "a points seam over --transport lcm: completed" python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["status"]=="completed" and d["transport"]=="lcm", d' "$tmp/lcm.json"
# bad input: exit 2, file:line
printf 'x,y,z\n0,0,0\n0.1,0,abc\n' > "$tmp/bad.csv"
expect_exit 2 "$W" seam --seam "points file=$tmp/bad.csv" --speed 0.01 --dt 0.1
expect_err "bad.csv:3: z = 'abc' is not a number" "$W" seam --seam "points file=$tmp/bad.csv" --speed 0.01 --dt 0.1
expect_err "missing key file=" "$W" seam --seam "points" --speed 0.01 --dt 0.1
expect_err "cannot open" "$W" seam --seam "points file=$tmp/none.csv" --speed 0.01 --dt 0.1
finish
