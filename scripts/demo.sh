#!/bin/sh
# demo.sh WELDTRACK [OUTDIR] — the main job (make demo): the controller welds
# two seams on the simulated arm, in one process (the embedded default),
# and prints both summaries; plots, per-cycle CSVs and LCM logs go to OUTDIR
# (default build/demo/).
#   1. rtt (the paper's Figure 1 robot) welds a helix around a pipe:
#      R = 0.05 m, pitch 0.01 m, 2 turns, at 10 mm/s;
#   2. ur5 welds a pipe saddle (main pipe R = 0.1 m, branch r = 0.05 m, 90°)
#      with the torch at a 45° work angle;
#   3. ur5 welds a saddle at 45° on a part that is displaced (1 mm), turned
#      (0.5°) and bowed (1 mm): first blind (it welds the program, off the
#      part), then tracking the joint with the laser line sensor (issue 12).
set -eu
W=${1:-build/bin/weldtrack}
OUT=${2:-build/demo}
mkdir -p "$OUT"
echo "weldtrack demo: the controller (firmware/wt_ctl) welding on the simulated arm (sim/, ODE)"
echo
echo "== 1. rtt welds a helix around a pipe: R 0.05 m, pitch 0.01 m, 2 turns, 10 mm/s"
echo "\$ weldtrack run --robot rtt --seam \"helix R=0.05 b=0.01 turns=2\" --speed 0.01 --out $OUT/rtt-helix"
"$W" run --robot rtt --seam "helix R=0.05 b=0.01 turns=2" --speed 0.01 --out "$OUT/rtt-helix"
echo
echo "== 2. ur5 welds a pipe saddle: R 0.1 m, r 0.05 m, 90°, torch at a 45° work angle, 10 mm/s"
echo "\$ weldtrack run --robot ur5 --seam \"saddle R=0.1 r=0.05 angle=90\" --torch \"work=45\" --speed 0.01 --out $OUT/ur5-saddle"
"$W" run --robot ur5 --seam "saddle R=0.1 r=0.05 angle=90" --torch "work=45" --speed 0.01 --out "$OUT/ur5-saddle"
echo
SADDLE45="saddle R=0.1 r=0.05 angle=45 origin=0.45,0.1,0.1 rot=0,0,90 bisect=1"
PART="offset=0.001,0.001,0 rot=0.5,0,0 bow=0.001"
echo "== 3. ur5 welds a 45° saddle on a displaced, turned and bowed part: blind, then with the laser sensor"
echo "\$ weldtrack run --robot ur5 --seam \"$SADDLE45\" --speed 0.01 --workpiece \"$PART\" --out $OUT/ur5-saddle45-blind"
"$W" run --robot ur5 --seam "$SADDLE45" --speed 0.01 --workpiece "$PART" --out "$OUT/ur5-saddle45-blind" || true
echo "\$ weldtrack run ... --sensor \"laser lookahead=0.02 rate=200 latency=0.01 noise=3e-5\" --out $OUT/ur5-saddle45-tracked"
"$W" run --robot ur5 --seam "$SADDLE45" --speed 0.01 --workpiece "$PART" \
  --sensor "laser lookahead=0.02 rate=200 latency=0.01 noise=3e-5" --out "$OUT/ur5-saddle45-tracked"
echo
echo "plots, per-cycle CSVs and LCM logs (lcm-logplayer replays them; make spy decodes them):"
for d in "$OUT/rtt-helix" "$OUT/ur5-saddle" "$OUT/ur5-saddle45-blind" "$OUT/ur5-saddle45-tracked"; do
  echo "  $d/: $(cd "$d" && ls | tr '\n' ' ')"
done
echo "the paper's worked examples (§3.2, Table 1): make paper"
