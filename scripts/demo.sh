#!/bin/sh
# demo.sh WELDTRACK [OUTDIR] — the main job (make demo): the controller welds
# two seams on the simulated arm, in one process (the embedded default),
# and prints both summaries; plots, per-cycle CSVs and LCM logs go to OUTDIR
# (default build/demo/).
#   1. rtt (the paper's Figure 1 robot) welds a helix around a pipe:
#      R = 0.05 m, pitch 0.01 m, 2 turns, at 10 mm/s;
#   2. ur5 welds a pipe saddle (main pipe R = 0.1 m, branch r = 0.05 m, 90°)
#      with the torch at a 45° work angle.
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
echo "plots, per-cycle CSVs and LCM logs (lcm-logplayer replays them; make spy decodes them):"
for d in "$OUT/rtt-helix" "$OUT/ur5-saddle"; do
  echo "  $d/: $(cd "$d" && ls | tr '\n' ' ')"
done
echo "the paper's worked examples (§3.2, Table 1): make paper"
