#!/bin/bash
# bash completion generated from the commands table (build/share/bash-completion/weldtrack),
# `make help` lists every target of the Makefile and its fragments, `make spy`
# without a display says so (exit 1) instead of a Java stack trace.
set -u
. "$(dirname "$0")/lib.sh"
W=$WELDTRACK
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
B=${BUILD:-build}
C=$ROOT/$B/share/bash-completion/weldtrack
check "the completion file exists" test -s "$C"
comp() { # comp WORDS… → the completions of the last word
  bash -c '. "$1"; shift; COMP_WORDS=("$@"); COMP_CWORD=$(($# - 1)); _weldtrack; printf "%s\n" "${COMPREPLY[@]}"' _ "$C" "$@"
}
check "every command of commands.def completes" bash -c "for c in \$(sed -n 's/^WT_CMD(\\([a-z_]*\\),.*/\\1/p' '$ROOT/host/commands.def'); do
  [ \"\$(bash -c '. \"\$1\"; COMP_WORDS=(weldtrack \"\$2\"); COMP_CWORD=1; _weldtrack; printf \"%s \" \"\${COMPREPLY[@]}\"' _ '$C' \"\$c\")\" = \"\$c \" ] || exit 1; done"
check "weldtrack ru<TAB> → run" test "$(comp weldtrack ru)" = "run"
check "weldtrack run --se<TAB> → --seam --seam-file" test "$(comp weldtrack run --se | tr '\n' ' ')" = "--seam --seam-file "
check "weldtrack run --jo<TAB> → --job" test "$(comp weldtrack run --jo)" = "--job"
check "weldtrack robot --from<TAB> → --from-urdf" test "$(comp weldtrack robot --from)" = "--from-urdf"
check "weldtrack run --robot u<TAB> → ur5" test "$(PATH=$(dirname "$W"):$PATH comp weldtrack run --robot u)" = "ur5"
# make help: every phony target (but the internal ones) is listed
help=$(make -s -C "$ROOT" BUILD="$B" help 2>/dev/null)
internal="all help deps-check lcmtypes fw-m3-intonly m4f-flags-check"  # m4f-flags-check: a stamp's forced prerequisite
missing=""
for t in $(cat "$ROOT/Makefile" "$ROOT"/*/*.mk "$ROOT"/*/*/*.mk 2>/dev/null | sed -n 's/^\.PHONY:\(.*\)/\1/p' | tr ' ' '\n' | sort -u); do
  case " $internal " in *" $t "*) continue ;; esac
  printf '%s\n' "$help" | grep -Eq "(^|[ ,/])$t([ ,]|$)" || missing="$missing $t"
done
check "make help lists every target (missing:$missing)" test -z "$missing"
spy=$(env -u DISPLAY -u WAYLAND_DISPLAY make -s -C "$ROOT" BUILD="$B" spy 2>&1)
check "make spy without a display: a clear message, no stack trace" bash -c '[[ "$1" == *"no display (DISPLAY and WAYLAND_DISPLAY are unset)"* && "$1" != *"Exception"* ]]' _ "$spy"
finish
