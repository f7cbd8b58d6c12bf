#!/bin/bash
# weldtrack sim: open-loop runs print the trajectory (table or CSV), are
# repeatable, respond to the voltages; bad input exits 2 naming the argument.
set -u
. "$(dirname "$0")/lib.sh"
W=$WELDTRACK
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

expect_exit 0 "$W" sim --help
expect_out "--volts J=V" "$W" sim --help
expect_exit 0 "$W" sim --robot rr_planar --duration 0.05
expect_out "t_s" "$W" sim --robot rr_planar --duration 0.05
expect_out "counts" "$W" sim --robot rr_planar --duration 0.05
expect_exit 0 "$W" sim --robot-file robots/rtt.robot --duration 0.02 --volts 1=5 L2=10 --csv
for r in rtt rr_planar pp_gantry rp_helix ur5; do
  expect_exit 0 "$W" sim --robot $r --duration 0.02 --volts 1=1
done

# CSV: a header row with units, then one row per --every periods incl. t = 0
"$W" sim --robot rr_planar --duration 0.1 --every 10 --csv > "$tmp/a.csv"
check "csv header" grep -qx 't_s,q1_q_rad,q1_qd_rad_s,q1_i_A,q1_counts,q2_q_rad,q2_qd_rad_s,q2_i_A,q2_counts' <(head -1 "$tmp/a.csv")
check "csv has 11 data rows" test "$(tail -n +2 "$tmp/a.csv" | wc -l)" -eq 11
check "csv rows have 9 fields" test "$(awk -F, '{print NF}' "$tmp/a.csv" | sort -u)" = 9
check "last row at t = 0.1" grep -q '^0.100000,' <(tail -1 "$tmp/a.csv")
check "prismatic units" grep -q 'L2_q_m,L2_qd_m_s' <("$W" sim --robot rtt --duration 0.01 --csv)

# lockstep runs are repeatable byte for byte
"$W" sim --robot ur5 --duration 0.1 --volts 1=3 4=-2 --csv > "$tmp/b1.csv"
"$W" sim --robot ur5 --duration 0.1 --volts 1=3 4=-2 --csv > "$tmp/b2.csv"
check "repeatable" cmp -s "$tmp/b1.csv" "$tmp/b2.csv"

# model structure: --per-link (hinge + slider, a body per link) moves rtt like
# the default cylindrical base (docs/sim.md: the same dynamics): measured
# 1e-11 over 0.3 s, tolerance 1e-7; a robot without a coaxial base is the same
# model either way (byte-identical). --torch-body: the separate body's O(h)
# deviation (docs/sim.md "Torch and payload"), measured 7e-7, tolerance 1e-5
"$W" sim --robot rtt --duration 0.3 --volts 1=4 L2=6 S3=-5 --csv > "$tmp/p0.csv"
"$W" sim --robot rtt --duration 0.3 --volts 1=4 L2=6 S3=-5 --csv --per-link > "$tmp/p1.csv"
"$W" sim --robot rtt --duration 0.3 --volts 1=4 L2=6 S3=-5 --csv --torch-body > "$tmp/p2.csv"
close_q() { paste -d, "$1" "$2" | awk -F, -v tol="$3" -v n=$(( $(head -1 "$1" | awk -F, '{print NF}') )) '
  function a(x){return x<0?-x:x}
  NR>1 { for (j=2; j<=n; j+=4) { d=a($j-$(j+n)); if (d>m) m=d } }
  END { exit !(NR > 10 && m < tol) }'; }
check "--per-link moves rtt like the cylindrical base" close_q "$tmp/p0.csv" "$tmp/p1.csv" 1e-7
check "--torch-body moves rtt like the merged torch" close_q "$tmp/p0.csv" "$tmp/p2.csv" 1e-5
check "the two are different models" bash -c "! cmp -s '$tmp/p0.csv' '$tmp/p1.csv'"
check "--per-link really moved it" awk -F, 'NR==2{a=$2} END{exit !($2 - a > 0.01)}' "$tmp/p1.csv"
"$W" sim --robot ur5 --duration 0.1 --volts 1=3 --csv --per-link > "$tmp/p3.csv"
"$W" sim --robot ur5 --duration 0.1 --volts 1=3 --csv > "$tmp/p4.csv"
check "ur5: no cylindrical base, same bytes" cmp -s "$tmp/p3.csv" "$tmp/p4.csv"

# physics: a positive voltage on rtt's vertical axis lifts it; without gravity
# and voltage rr_planar stays at home; a negative voltage turns the other way
"$W" sim --robot rtt --duration 0.2 --volts L2=10 --csv > "$tmp/c.csv"
check "L2 rises" awk -F, 'NR==2{a=$6} END{exit !($6 > a + 0.01)}' "$tmp/c.csv"
"$W" sim --robot rr_planar --duration 0.2 --no-gravity --csv > "$tmp/d.csv"
# (q̇ is not exactly 0: ODE's joint error correction acts on roundoff-level
#  placement errors, ~1e-13 rad/s at the start, decaying)
check "rest without gravity" awk -F, 'function a(x){return x<0?-x:x} END{exit !(a($2-0.3) < 1e-6 && a($3) < 1e-9 && a($7) < 1e-9)}' "$tmp/d.csv"
"$W" sim --robot rr_planar --duration 0.2 --no-gravity --volts q1=-5 --csv > "$tmp/e.csv"
check "negative voltage, negative speed" awk -F, 'END{exit !($3 < -0.1 && $4 < 0)}' "$tmp/e.csv"
"$W" sim --robot rr_planar --duration 0.05 --q0 0.1,-0.2 --csv > "$tmp/f.csv"
check "--q0 sets the start" grep -q '^0.000000,0.1,0,0,' "$tmp/f.csv"

# brakes: released by default (open loop moves, as above); --brakes holds the
# named joints against gravity (rtt's vertical L2 stays at home with 0 V;
# released it sinks), 'all' holds a driven joint
"$W" sim --robot rtt --duration 0.2 --brakes L2 --csv > "$tmp/g.csv"
check "braked L2 holds" awk -F, 'END{exit !($6 > 0.4 - 1e-6 && $6 < 0.4 + 1e-6)}' "$tmp/g.csv"
"$W" sim --robot rtt --duration 0.2 --csv > "$tmp/h.csv"
check "released L2 sinks" awk -F, 'END{exit !($6 < 0.4 - 1e-4)}' "$tmp/h.csv"
"$W" sim --robot rr_planar --duration 0.1 --volts 1=10 --brakes all --csv > "$tmp/i.csv"
check "--brakes all holds a driven joint" awk -F, 'END{exit !($2 > 0.3 - 1e-6 && $2 < 0.3 + 1e-6)}' "$tmp/i.csv"
"$W" sim --robot rr_planar --duration 0.1 --volts 1=10 --brakes 2,1 --csv > "$tmp/j.csv"
check "--brakes 2,1 = all" cmp -s "$tmp/i.csv" "$tmp/j.csv"
expect_out "brakes: q1" "$W" sim --robot rr_planar --duration 0.01 --brakes q1
expect_out "brakes: none" "$W" sim --robot rr_planar --duration 0.01

# bad input: exit 2, the argument named
expect_exit 2 "$W" sim --robot rr_planar --brakes 3
expect_err "--brakes: '3' is not a joint of rr_planar" "$W" sim --robot rr_planar --brakes 3
expect_exit 2 "$W" sim --robot rr_planar --brakes 1,
expect_exit 2 "$W" sim --robot rr_planar --brakes
expect_exit 2 "$W" sim
expect_err "--robot NAME" "$W" sim
expect_exit 2 "$W" sim --robot nope
expect_exit 2 "$W" sim --robot rr_planar --bogus
expect_err "unknown argument '--bogus'" "$W" sim --robot rr_planar --bogus
expect_exit 2 "$W" sim --robot rr_planar --volts
expect_err "--volts needs" "$W" sim --robot rr_planar --volts
expect_exit 2 "$W" sim --robot rr_planar --volts 3=1
expect_err "'3' is not a joint of rr_planar" "$W" sim --robot rr_planar --volts 3=1
expect_err "'elbow' is not a joint" "$W" sim --robot rr_planar --volts elbow=1
expect_exit 2 "$W" sim --robot rr_planar --volts 1=nan
expect_err "--volts: 'nan' is not a finite number" "$W" sim --robot rr_planar --volts 1=nan
expect_exit 2 "$W" sim --robot rr_planar --volts 1=60
expect_err "exceeds its supply of 48 V" "$W" sim --robot rr_planar --volts 1=60
expect_err "'abc' is not J=V" "$W" sim --robot rr_planar --volts abc
expect_exit 2 "$W" sim --robot rr_planar --duration -1
expect_err "--duration" "$W" sim --robot rr_planar --duration -1
expect_exit 2 "$W" sim --robot rr_planar --duration inf
expect_exit 2 "$W" sim --robot rr_planar --duration
expect_exit 2 "$W" sim --robot rr_planar --every 0
expect_err "--every" "$W" sim --robot rr_planar --every 0
expect_exit 2 "$W" sim --robot rr_planar --period 0.00105
expect_err "--period" "$W" sim --robot rr_planar --period 0.00105
expect_exit 2 "$W" sim --robot rr_planar --dt 0.5
expect_err "--dt" "$W" sim --robot rr_planar --dt 0.5
expect_exit 2 "$W" sim --robot rr_planar --io pigeon
expect_err "--io: unknown mode 'pigeon'" "$W" sim --robot rr_planar --io pigeon
# (--io lcm exists: tests/lcm/test_transport.sh, in a network namespace)
expect_exit 2 "$W" sim --robot rr_planar --q0 5,0
expect_err "--q0: 5 for joint q1 is outside" "$W" sim --robot rr_planar --q0 5,0
expect_exit 2 "$W" sim --robot rr_planar --q0 0.1
expect_err "--q0" "$W" sim --robot rr_planar --q0 0.1
printf 'robot bad\njoint revolute\n dh 0 0 0 0\n limits 1 -1\n' > "$tmp/bad.robot"
expect_exit 2 "$W" sim --robot-file "$tmp/bad.robot"
expect_err "$tmp/bad.robot:4:" "$W" sim --robot-file "$tmp/bad.robot"
finish
