#!/bin/sh
# demo.sh WELDTRACK — the main job (make demo).
set -eu
W=${1:-build/bin/weldtrack}
echo "weldtrack demo: the robot presets"
for r in $($W robot --list); do $W robot --robot "$r"; echo; done
