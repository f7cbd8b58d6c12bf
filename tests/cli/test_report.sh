#!/bin/bash
# weldtrack run --out: run.json (joints by their robot-file names, the seam
# and its workpiece, the summary), the plots (weld window, mm along the seam,
# the speed panel scaled to the weld, equal 3-D axes with the workpiece and
# torch axes, 2-D for a planar robot), and report.html — one file, rendered by
# headless Chromium, showing the summary's numbers.
set -u
. "$(dirname "$0")/lib.sh"
W=$WELDTRACK
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
PY=${WELDTRACK_PYTHON:-$ROOT/.venv/bin/python}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

"$W" run --robot ur5 --seam "line A=0,0,0 B=0.03,0,0" --speed 0.01 --out "$tmp/ur5" --quiet --json > "$tmp/ur5.json"
for f in run.csv run.json path3d.png error.png joints.png voltages.png report.html plots.json; do
  check "ur5 --out wrote $f" test -s "$tmp/ur5/$f"
done
check "run.json: joint names from the robot file, the seam, the summary as --json" "$PY" - "$tmp/ur5" "$tmp/ur5.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1] + "/run.json")); s = json.load(open(sys.argv[2]))
names = [j["name"] for j in d["info"]["robot"]["joints"]]
assert names == ["shoulder_pan", "shoulder_lift", "elbow", "wrist_1", "wrist_2", "wrist_3"], names
assert d["info"]["seam"]["kind"] == "line" and d["info"]["seam"]["surfaces"][0]["kind"] == "plane"
assert len(d["info"]["seam"]["torch_axes"]) >= 7
for k in ("status", "pos_err_rms_m", "pos_err_max_m", "speed_err_rel", "cycles"):
    assert d["summary"][k] == s[k], k
PY
check "plots: weld window in mm along the seam, speed scaled to the weld, equal 3-D axes" "$PY" - "$tmp/ur5/plots.json" <<'PY'
import json, sys
p = json.load(open(sys.argv[1]))
e = p["error.png"]
assert e["x"] == "s" and "arc length along the seam [mm]" in e["axes"][-1]["xlabel"]
lo, hi = e["axes"][0]["xlim"]
assert -2 < lo < 3 and 28 < hi < 33, (lo, hi)            # the 30 mm weld, not the approach
slo, shi = e["axes"][-1]["ylim"]
assert -3 < slo and 10 < shi < 15, (slo, shi)             # 10 mm/s, not the approach's hundreds
r = p["path3d.png"]
assert r["projection"] == "3d" and max(r["ranges"]) - min(r["ranges"]) < 1e-9 * max(r["ranges"])
assert r["surfaces"] >= 1 and r["torch_axes"] >= 7
j = p["joints.png"]["legend"]
assert "shoulder_pan" in j and "wrist_3" in j, j
PY
# time on the x axis when asked
"$PY" "$ROOT/scripts/plot_run.py" "$tmp/ur5/run.csv" "$tmp/ur5" --x time
check "--x time" "$PY" -c 'import json,sys; p=json.load(open(sys.argv[1])); assert p["error.png"]["x"]=="time" and p["error.png"]["axes"][-1]["xlabel"]=="t [s]"' "$tmp/ur5/plots.json"
# a planar robot: the 2-D plot
"$W" run --robot rr_planar --seam "line A=0,0,0 B=0.02,0,0" --speed 0.01 --out "$tmp/rr" --quiet > /dev/null
check "rr_planar: 2-D path plot" "$PY" -c 'import json,sys; p=json.load(open(sys.argv[1])); assert p["path3d.png"]["projection"]=="2d"' "$tmp/rr/plots.json"
# report.html: one file (no external resources), rendered by Chromium, showing the numbers
check "report.html has no external resources" bash -c "! grep -Eq '(src|href)=\"(https?:|/|file:)' '$tmp/ur5/report.html'"
CHROME=$(command -v chromium || command -v chromium-browser || true)
check "chromium is installed (make deps)" test -n "$CHROME"
if [ -n "$CHROME" ]; then
  prof=$(mktemp -d)
  flags=(--headless --no-sandbox --disable-gpu --disable-background-networking --no-first-run --user-data-dir="$prof")
  timeout 120 "$CHROME" "${flags[@]}" --dump-dom "file://$tmp/ur5/report.html" > "$tmp/dom.html" 2>/dev/null
  timeout 120 "$CHROME" "${flags[@]}" --window-size=1100,2400 --screenshot="$tmp/shot.png" "file://$tmp/ur5/report.html" >/dev/null 2>&1
  rm -rf "$prof"
  check "the rendered report shows the status and the summary's numbers" "$PY" - "$tmp/dom.html" "$tmp/ur5.json" <<'PY'
import json, re, sys
dom = open(sys.argv[1]).read(); s = json.load(open(sys.argv[2]))
text = re.sub(r"<[^>]+>", " ", dom)
assert "completed" in text
for key, scale, unit in (("pos_err_rms_m", 1e3, "mm"), ("pos_err_max_m", 1e3, "mm"), ("ori_err_max_rad", 1e3, "mrad"),
                         ("speed_err_rel", 100, "%"), ("length_m", 1e3, "mm")):
    digits = 5 if key == "length_m" else 3
    want = f"{s[key] * scale:.{digits}g} {unit}"
    assert want in text, (key, want)
assert text.count("shoulder_pan") >= 1 and dom.count("data:image/png;base64,") >= 4
PY
  check "the screenshot is not blank (text and plots drawn)" "$PY" - "$tmp/shot.png" <<'PY'
import sys
import matplotlib.image as mi
im = mi.imread(sys.argv[1])
dark = (im[..., :3].mean(axis=2) < 0.6).mean()
assert im.shape[0] >= 2000 and dark > 0.01, (im.shape, dark)
PY
fi
finish
