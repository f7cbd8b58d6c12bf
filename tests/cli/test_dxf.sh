#!/bin/bash
# DXF import: `weldtrack seam --from-dxf` and `points file=F.dxf` on DXF files
# generated here with ezdxf (a bulged LWPOLYLINE slot, LINE/ARC/LINE out of
# order and reversed in metres, a 3-D POLYLINE and a 3-D SPLINE on the demo
# helix, inches, two disjoint paths) and on the hand-written R12 file in the
# tree (tests/data/bracket.dxf): lengths against closed forms, the helix
# against the helix kind, selection by layer and handle, the refusals.
set -u
. "$(dirname "$0")/lib.sh"
W=$WELDTRACK
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
PY=${WELDTRACK_PYTHON:-$ROOT/.venv/bin/python}
D=$ROOT/tests/data
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

"$PY" - "$tmp" <<'PY'
import math, sys
import ezdxf
d = sys.argv[1]
# a slot in mm: line 40, half circle R 10 (bulge 1), line 40 back
doc = ezdxf.new("R2010"); doc.header["$INSUNITS"] = 4
doc.modelspace().add_lwpolyline([(0, 0, 0, 0, 0), (40, 0, 0, 0, 1), (40, 20, 0, 0, 0), (0, 20)], format="xyseb",
                                dxfattribs={"layer": "SLOT"})
doc.saveas(f"{d}/slot.dxf")
# metres, out of order and reversed: line (0,0)->(0.05,0), arc R 0.02 90°, line up
doc = ezdxf.new("R2010"); doc.header["$INSUNITS"] = 6
m = doc.modelspace()
m.add_line((0.07, 0.07, 0), (0.07, 0.02, 0))                  # reversed, last
m.add_line((0, 0, 0), (0.05, 0, 0))                           # first
m.add_arc((0.05, 0.02, 0), 0.02, 270, 0)                      # middle
doc.saveas(f"{d}/chain.dxf")
# the demo helix (R 0.05, pitch 0.01, 2 turns, metres) as a 3-D polyline and as a spline
R, c = 0.05, 0.01 / (2 * math.pi)
pts = [(R * math.cos(p), c * p, R * math.sin(p)) for p in (4 * math.pi * i / 800 for i in range(801))]
doc = ezdxf.new("R2010"); doc.header["$INSUNITS"] = 6
doc.modelspace().add_polyline3d(pts)
doc.saveas(f"{d}/helix_poly.dxf")
doc = ezdxf.new("R2010"); doc.header["$INSUNITS"] = 6
doc.modelspace().add_spline(fit_points=pts[::5])
doc.saveas(f"{d}/helix_spline.dxf")
# inches: a 2 in line
doc = ezdxf.new("R2010"); doc.header["$INSUNITS"] = 1
doc.modelspace().add_line((0, 0), (2, 0))
doc.saveas(f"{d}/inch.dxf")
# two disjoint lines
doc = ezdxf.new("R2010"); doc.header["$INSUNITS"] = 4
m = doc.modelspace()
a = m.add_line((0, 0), (50, 0), dxfattribs={"layer": "A"})
m.add_line((0, 30), (50, 30), dxfattribs={"layer": "B"})
open(f"{d}/two.handle", "w").write(a.dxf.handle)
doc.saveas(f"{d}/two.dxf")
PY

length() { "$W" seam --seam "points file=$1 ${2:-}" --speed 0.01 --dt 0.1 --json | "$PY" -c 'import json,sys; print(json.load(sys.stdin)["seam"]["length_m"])'; }
near() { "$PY" -c "import sys; a,b,t=map(float,sys.argv[1:]); sys.exit(0 if abs(a-b)<=t else 1)" "$1" "$2" "$3"; }

expect_exit 0 "$W" seam --from-dxf --help
"$W" seam --from-dxf "$tmp/slot.dxf" > "$tmp/slot.csv"
check "slot CSV: header and rows every mm" bash -c "grep -q '^x,y,z$' '$tmp/slot.csv' && [ \$(grep -c '^[0-9-]' '$tmp/slot.csv') -gt 110 ]"
check "slot length 80 mm + π·10 mm" near "$(length "$tmp/slot.dxf")" 0.111415927 2e-5
check "chain (reordered, reversed, m) length 0.05 + π/100 + 0.05" near "$(length "$tmp/chain.dxf")" 0.131415927 2e-5
check "inches: 2 in = 0.0508 m" near "$(length "$tmp/inch.dxf")" 0.0508 1e-9
# the helix, drawn two ways, against the helix kind
"$W" seam --seam "helix R=0.05 b=0.01 turns=2" --speed 0.01 --dt 0.05 --csv > "$tmp/k.csv"
for f in helix_poly helix_spline; do
  "$W" seam --seam "points file=$tmp/$f.dxf normal=outward" --speed 0.01 --dt 0.05 --csv > "$tmp/$f.csv"
done
check "3-D polyline helix vs helix kind: κ 3e-3 /m, τ 1e-3 /m, position 1e-6 m" "$PY" - "$tmp/helix_poly.csv" "$tmp/k.csv" 3e-3 1e-3 1e-6 <<'PY'
import csv, sys
a = list(csv.DictReader(open(sys.argv[1]))); b = list(csv.DictReader(open(sys.argv[2])))
tk, tt, tp = map(float, sys.argv[3:])
n = min(len(a), len(b)); assert abs(len(a) - len(b)) <= 1 and n > 1000
m = lambda ks: max(abs(float(r[k]) - float(q[k])) for r, q in zip(a[:n], b[:n]) for k in ks)
assert m(["kappa"]) < tk and m(["tau"]) < tt and m(["x", "y", "z"]) < tp, (m(["kappa"]), m(["tau"]), m(["x", "y", "z"]))
PY
check "3-D spline (161 fit points) helix vs helix kind: κ 0.06 /m (0.3 %), τ 0.012 /m, position 2e-6 m" "$PY" - "$tmp/helix_spline.csv" "$tmp/k.csv" 0.06 0.012 2e-6 <<'PY'
import csv, sys
a = list(csv.DictReader(open(sys.argv[1]))); b = list(csv.DictReader(open(sys.argv[2])))
tk, tt, tp = map(float, sys.argv[3:])
n = min(len(a), len(b)); assert abs(len(a) - len(b)) <= 2 and n > 1000
# away from the ends (a fitted spline's end conditions differ from the helix)
m = lambda ks: max(abs(float(r[k]) - float(q[k])) for r, q in list(zip(a[:n], b[:n]))[40:-40] for k in ks)
assert m(["kappa"]) < tk and m(["tau"]) < tt and m(["x", "y", "z"]) < tp, (m(["kappa"]), m(["tau"]), m(["x", "y", "z"]))
PY
# selection
expect_exit 2 "$W" seam --from-dxf "$tmp/two.dxf"
expect_err "do not join end to start into one path" "$W" seam --from-dxf "$tmp/two.dxf"
expect_exit 0 "$W" seam --from-dxf "$tmp/two.dxf" --entity B
expect_exit 0 "$W" seam --from-dxf "$tmp/two.dxf" --entity "$(cat "$tmp/two.handle")"
expect_err "no supported entity with handle or layer 'C'" "$W" seam --from-dxf "$tmp/two.dxf" --entity C
# the hand-written file in the tree: layer SEAM is line, arc R 20, line (mm); BORDER is not part of it
expect_err "do not join" "$W" seam --seam "points file=$D/bracket.dxf" --speed 0.01 --dt 0.1
check "bracket.dxf, layer SEAM: 60 + 10π + 50 mm" near "$(length "$D/bracket.dxf" entity=SEAM)" 0.141415927 2e-5
expect_out "deviation max" "$W" seam --seam "points file=$D/bracket.dxf entity=SEAM" --speed 0.01 --dt 0.1
"$W" run --robot ur5 --seam "points file=$D/bracket.dxf entity=SEAM" --speed 0.02 --quiet --json > "$tmp/run.json"
check "ur5 welds the bracket seam from the DXF" "$PY" -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["status"]=="completed" and d["pos_err_max_m"]<2e-4, d' "$tmp/run.json"
# bad files
printf 'not a dxf\n' > "$tmp/bad.dxf"
expect_exit 2 "$W" seam --from-dxf "$tmp/bad.dxf"
expect_err "bad.dxf" "$W" seam --from-dxf "$tmp/bad.dxf"
expect_err "none.dxf: cannot open: No such file or directory" "$W" seam --from-dxf "$tmp/none.dxf"
expect_exit 2 "$W" seam --from-dxf "$tmp/slot.dxf" --step -1
finish
