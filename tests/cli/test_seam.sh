#!/bin/bash
# weldtrack seam: the demo specs run, CSV columns exactly as documented, row
# counts, JSON parses, cruise speed, bad specs exit 2 naming the key.
set -u
. "$(dirname "$0")/lib.sh"
W=$WELDTRACK
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

expect_exit 0 "$W" seam --help
expect_out "--seam SPEC" "$W" seam --help
expect_exit 0 "$W" seam --seam "helix R=0.05 b=0.01 turns=2" --speed 0.01 --dt 0.001
expect_out "length 0.62863676" "$W" seam --seam "helix R=0.05 b=0.01 turns=2" --speed 0.01 --dt 0.001
expect_exit 0 "$W" seam --seam "saddle R=0.1 r=0.05 angle=90" --speed 0.01 --dt 0.001
expect_out "closed" "$W" seam --seam "saddle R=0.1 r=0.05 angle=90" --speed 0.01 --dt 0.001
expect_out "work 45 deg" "$W" seam --seam "saddle R=0.1 r=0.05 angle=90" --speed 0.01 --dt 0.001
for k in line arc helix curve intersect saddle passes; do
  expect_exit 0 "$W" seam --seam "$k" --speed 0.01 --dt 0.01 --csv
done

# CSV: the header exactly, floor(T/dt)+1 rows
cols='t,s,x,y,z,tx,ty,tz,nx,ny,nz,bx,by,bz,kappa,tau,vx,vy,vz,ax,ay,az,wx,wy,wz'
"$W" seam --seam "line A=0.3,0,0.2 B=0.4,0.1,0.2" --speed 0.01 --dt 0.01 --duration 2 --csv > "$tmp/line.csv"
check "CSV header is exactly the documented columns" test "$(head -1 "$tmp/line.csv")" = "$cols"
check "CSV has 201 rows for 2 s at 10 ms" test "$(($(wc -l < "$tmp/line.csv") - 1))" -eq 201
check "every row has 25 fields" awk -F, 'NR>1 && NF!=25 {exit 1}' "$tmp/line.csv"

# the helix demo at 10 mm/s: |v| = 0.01 during cruise, on the helix, |t| = 1
"$W" seam --seam "helix R=0.05 b=0.01 turns=2" --speed 0.01 --dt 0.05 --csv > "$tmp/helix.csv"
check "helix cruise speed 10 mm/s, radius 0.05, unit tangent" python3 - "$tmp/helix.csv" <<'PY'
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
T = float(rows[-1]['t'])
for r in rows:
    f = {k: float(v) for k, v in r.items()}
    # printed with 12 significant digits
    assert abs(math.hypot(f['x'], f['z']) - 0.05) < 1e-12 * 10
    assert abs(math.sqrt(f['tx']**2 + f['ty']**2 + f['tz']**2) - 1) < 1e-11
    if 0.5 < f['t'] < T - 0.5:
        assert abs(math.sqrt(f['vx']**2 + f['vy']**2 + f['vz']**2) - 0.01) < 1e-8, f
        assert abs(f['kappa'] - 0.05 / (0.05**2 + (0.01 / (2 * math.pi))**2)) < 1e-9
end = rows[-1]
assert abs(float(end['s']) - 0.62863676) < 1e-8 and float(end['vx']) == 0
PY

# the saddle closes on itself
"$W" seam --seam "saddle" --speed 0.02 --dt 0.05 --csv > "$tmp/saddle.csv"
check "saddle returns to its start" python3 - "$tmp/saddle.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
a, b = rows[0], rows[-1]
assert all(abs(float(a[k]) - float(b[k])) < 1e-11 for k in 'xyz'), (a, b)
PY

# JSON parses and has the columns and rows
"$W" seam --seam "passes" --speed 0.01 --dt 0.1 --json > "$tmp/p.json"
check "JSON parses, 9 segments, rows of 25" python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
assert len(d["seam"]["segments"]) == 9 and d["seam"]["segments"][1]["link"]
assert len(d["columns"]) == 25 and all(len(r) == 25 for r in d["rows"])
' "$tmp/p.json"

# f32 path and weaving
expect_exit 0 "$W" seam --seam "saddle" --speed 0.01 --dt 0.01 --f32 --csv
expect_out '"precision":"f32"' "$W" seam --seam "curve" --speed 0.01 --dt 0.1 --f32 --json
"$W" seam --seam "line A=0,0,0 B=0.1,0,0" --speed 0.01 --dt 0.001 --weave "zigzag width=0.004 freq=2 ramp=0" --csv > "$tmp/w.csv"
check "zigzag weave: lateral amplitude 2 mm" python3 - "$tmp/w.csv" <<'PY'
import csv, sys
ys = [float(r['y']) for r in csv.DictReader(open(sys.argv[1]))]
assert abs(max(ys) - 0.002) < 1e-9 and abs(min(ys) + 0.002) < 1e-9, (max(ys), min(ys))
PY

# seam files
printf '# demo\nsaddle\n  R=0.1   # main pipe\n  r=0.05\n  angle=90\n' > "$tmp/s.seam"
expect_exit 0 "$W" seam --seam-file "$tmp/s.seam" --speed 0.01 --dt 0.01
printf 'helix\n R=0.05\n b=oops\n' > "$tmp/bad.seam"
expect_exit 2 "$W" seam --seam-file "$tmp/bad.seam" --speed 0.01 --dt 0.01
expect_err "$tmp/bad.seam:3: helix: b=oops: not a number" "$W" seam --seam-file "$tmp/bad.seam" --speed 0.01 --dt 0.01
expect_exit 2 "$W" seam --seam-file "$tmp/none.seam" --speed 0.01 --dt 0.01
head -c 2000 /dev/urandom > "$tmp/junk.seam"
expect_exit 2 "$W" seam --seam-file "$tmp/junk.seam" --speed 0.01 --dt 0.01

# bad specs exit 2 naming the key
expect_exit 2 "$W" seam --seam "helix R=-1" --speed 0.01 --dt 0.01
expect_err "R=-1: must be > 0" "$W" seam --seam "helix R=-1" --speed 0.01 --dt 0.01
expect_err "unknown key 'Q'" "$W" seam --seam "helix Q=1" --speed 0.01 --dt 0.01
expect_err "B: equals A" "$W" seam --seam "line A=0,0,0 B=0,0,0" --speed 0.01 --dt 0.01
expect_err "r=0.2: the branch radius" "$W" seam --seam "saddle R=0.1 r=0.2" --speed 0.01 --dt 0.01
expect_exit 2 "$W" seam --seam "intersect s1=sphere s1.R=0.1 s2=plane s2.p=0,0,1 start=0,0,1" --speed 0.01 --dt 0.01
expect_err "start=: the surfaces do not meet" "$W" seam --seam "intersect s1=sphere s1.R=0.1 s2=plane s2.p=0,0,1 start=0,0,1" --speed 0.01 --dt 0.01
expect_err "unknown seam kind 'spiral'" "$W" seam --seam "spiral" --speed 0.01 --dt 0.01
expect_exit 2 "$W" seam --seam "helix" --speed 0.01 --dt 0.01 --weave "zigzag amp=0"
expect_err "--weave: zigzag: amp=0: must be within [0.0001, 0.05] m" "$W" seam --seam "helix" --speed 0.01 --dt 0.01 --weave "zigzag amp=0"

# bad usage
expect_exit 2 "$W" seam --seam helix --dt 0.01
expect_err "--speed V is required" "$W" seam --seam helix --dt 0.01
expect_exit 2 "$W" seam --seam helix --speed 0.01
expect_exit 2 "$W" seam --seam helix --speed 0 --dt 0.01
expect_exit 2 "$W" seam --seam helix --speed 0.01 --dt -1
expect_err "--dt '-1': expected a positive number" "$W" seam --seam helix --speed 0.01 --dt -1
expect_exit 2 "$W" seam --seam helix --speed nan --dt 0.01
expect_exit 2 "$W" seam --speed 0.01 --dt 0.01
expect_exit 2 "$W" seam --seam helix --seam-file "$tmp/s.seam" --speed 0.01 --dt 0.01
expect_exit 2 "$W" seam --seam helix --speed 0.01 --dt 0.01 --csv --json
expect_exit 2 "$W" seam --seam helix --speed 0.01 --dt 0.01 --bogus
expect_exit 2 "$W" seam --seam helix --speed 0.01 --dt 1e-9
expect_err "more than 5e6" "$W" seam --seam helix --speed 0.01 --dt 1e-9
expect_exit 2 "$W" seam --seam helix --speed 0.01 --dt 0.01 --overlap 0.01
expect_err "only a closed seam" "$W" seam --seam helix --speed 0.01 --dt 0.01 --overlap 0.01
expect_exit 0 "$W" seam --seam saddle --speed 0.01 --dt 0.01 --overlap 0.01
finish
