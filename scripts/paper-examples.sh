#!/bin/sh
# paper-examples.sh WELDTRACK — the paper's worked examples (make paper):
# §3.2 and Table 1, corrected per ERRATA, then
# the same solvers on the metric presets, then a short robot listing.
set -eu
W=${1:-build/bin/weldtrack}
PY=python3
[ -x .venv/bin/python ] && PY=.venv/bin/python

say() { printf '\n%s\n' "$*"; }
run() { printf '$ weldtrack %s\n' "$*"; "$W" "$@"; }

echo "weldtrack demo — the worked examples of Belaidi & Belaidi (2013), corrected per ERRATA"
echo "(unit-free numbers on the RTT kinematics x = -q3 sin q1, y = q3 cos q1, z = q2;"
echo " the paper's method ignores joint limits, so they run on the rtt preset as printed)"

say "== §3.2 successive approximation (Newton on t14 t24 t34), target M = (30, 100, 120)"
say "-- from q(0) = (0, 0, 0): q3 = 0, turning joint 1 does not move the point: singular, reported"
run ik --robot rtt --target 30,100,120 --q0 0,0,0 --method paper || echo "(exit $?: the solver reports the singular system)"
say "-- from q(0) = (0, 0, 50): paper q(1) = (-0.600, 120, 100.00), q(2) = (-0.283, 120, 99.47),"
echo "   q(3) = (-0.292, 120, 104.40), converged (-0.29146, 120, 104.4031)"
run ik --robot rtt --target 30,100,120 --q0 0,0,50 --method paper --trace

say "== §4.1 Table 1: line A(30, 100, 120) -> B(-50, -50, 60), n_i = 10, predictor eq. 19"
echo "   q0(t_l) = q(t_l-1) + (q(t_l-1) - q(t_l-2)) (t_l - t_l-1)/(t_l-1 - t_l-2)   (corrected denominator)"
tab=$(mktemp)
trap 'rm -f "$tab"' EXIT
"$W" path --robot rtt --line 30,100,120:-50,-50,60 --steps 10 --q0 0,0,50 --method paper --json > "$tab"
if "$PY" -c 'import json' 2>/dev/null; then
  "$PY" - "$tab" <<'EOF'
import json, sys
j = json.load(open(sys.argv[1]))
pts = j["points"]
def row(name, f):
    print("  %-7s" % name + "".join("%9s" % f(p) for p in pts))
row("l", lambda p: p["l"])
for k, n in enumerate("xyz"):
    row(n, lambda p, k=k: "%.0f" % p["target"][k])
for i, n in ((0, "q1"), (2, "q3")):
    fmt = "%.3f" if i == 0 else "%.2f"
    row(n + "(0)", lambda p: fmt % p["q_pred"][i])
    for k in range(3):
        row(n + "(%d)" % (k + 1), lambda p, k=k: fmt % p["trace"][k][i] if k < len(p["trace"]) else "")
    row(n, lambda p: fmt % p["q"][i])
row("q2 = z", lambda p: "%.2f" % p["q"][1])
row("iter.", lambda p: p["iterations"])
print("\n  The paper prints (Table 1, columns l = 0 1 2 3 4 6 8 10):")
print("    q1(0)  -0.292 -0.292 -0.215 -0.141 -0.020  0.711  2.458  2.429")
print("    q1(3)  -0.292 -0.253 -0.197 -0.109 -0.050  1.054  2.102  2.356")
print("    q3(0)  104.40 104.40  71.20  54.97  39.26  13.30  32.36  69.89")
print("    q3(3)  104.40  87.80  71.39  55.33  40.05  20.59  39.45  70.71")
print("  Reproduced to ±0.002 rad / ±0.01 except its misprints (docs/kinematics.md): l=4 q1 has")
print("  lost its sign (+0.050), l=6 q3(0) is 13.80 (13.30 printed) and q1(3) is 1.064 (1.054")
print("  printed, a copy of q1(2)); the 'x, y' of l=6 and the 'q1' row (a copy of z) are misprints.")
EOF
else
  "$W" path --robot rtt --line 30,100,120:-50,-50,60 --steps 10 --q0 0,0,50 --method paper --trace
fi

say "== the robust solver (damped least squares, limits respected) on the same unit-free target:"
echo "   the rtt reaches 1 m, so it reports the joint limit and the best point inside the limits"
run ik --robot rtt --target 30,100,120 --q0 0,0,50 || echo "(exit $?: joint-limit, as expected)"

say "== in metres: a 30 cm weld line on the ur5, torch pointing down, 6 intervals"
run path --robot ur5 --line 0.4,0.1,0.3:0.4,-0.2,0.3 --steps 6 --rot 3.14159265,0,0

say "== the robot presets"
for r in $("$W" robot --list); do "$W" robot --robot "$r" | head -1; done
