#!/bin/sh
# results.sh [WELDTRACK] — regenerate the torch-mass comparison of
# docs/results.md: the demo helix (rtt) and saddle (ur5), each welded with
# the torch mass in the controller's model and without it (the simulator
# always has it), with the paper's computed torque alone (--dob off); and
# the robust law (docs/dynamics.md §4.1) without the torch, for comparison.
# The abort threshold and start tolerance are raised to 0.1 m so that the
# run without the torch completes and its error can be measured (with the
# defaults the paper's law is aborted, which is the point).
set -eu
W=${1:-build/bin/weldtrack}
PY=python3
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
i=0
for job in "rtt|helix R=0.05 b=0.01 turns=2|work=0" "ur5|saddle R=0.1 r=0.05 angle=90|work=45"; do
  robot=${job%%|*}; rest=${job#*|}; seam=${rest%%|*}; torch=${rest#*|}
  for m in on off robust; do
    i=$((i+1))
    if [ $m = robust ]; then ee=off; dob=80; else ee=$m; dob=off; fi
    "$W" run --robot "$robot" --seam "$seam" --torch "$torch" --speed 0.01 --model-ee-mass $ee --dob $dob \
        --abort-error 0.1 --start-tol 0.1 --start-tol-rad 0.1 --quiet --json > "$tmp/$i.json" ||
        { echo "results.sh: the $robot run (torch in the model: $m) failed: $(cat "$tmp/$i.json")" >&2; exit 1; }
  done
done
"$PY" - "$tmp" <<'PYEOF'
import json, sys, glob, os
rows = [json.load(open(os.path.join(sys.argv[1], "%d.json" % k))) for k in range(1, 7)]
print("| robot, seam | torch mass in the model | law | position error RMS / max (mm) | orientation error RMS / max (mrad) | travel speed error (RMS) | max voltage saturation (s) |")
print("|---|---|---|---|---|---|---|")
for k, d in enumerate(rows):
    ori = "%.3f / %.3f" % (1e3 * d["ori_err_rms_rad"], 1e3 * d["ori_err_max_rad"]) if d.get("ori_err_rms_rad") is not None else "— (position only)"
    seam = "helix" if d["robot"] == "rtt" else "saddle"
    print("| %s %s | %s | %s | %.4f / %.4f | %s | %.2f %% | %.3f |" % (
        d["robot"], seam, "yes" if d["model_ee_mass"] else "**no**", "robust" if k % 3 == 2 else "paper",
        1e3 * d["pos_err_rms_m"], 1e3 * d["pos_err_max_m"], ori, 100 * d["speed_err_rel"], d["sat_time_s"]))
for a, b in ((rows[0], rows[1]), (rows[3], rows[4])):
    print("\n%s: leaving the torch mass out multiplies the RMS position error by %.0f" % (
        a["robot"], b["pos_err_rms_m"] / a["pos_err_rms_m"]))
PYEOF
