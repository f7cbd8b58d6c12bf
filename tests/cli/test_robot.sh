#!/bin/bash
# weldtrack robot: presets load, bad files exit 2 naming FILE:LINE, --emit-c compiles.
set -u
. "$(dirname "$0")/lib.sh"

expect_exit 0 "$WELDTRACK" robot --list
expect_out "rtt" "$WELDTRACK" robot --list
expect_exit 0 "$WELDTRACK" robot --robot ur5 --json
expect_exit 0 "$WELDTRACK" robot --help
expect_exit 2 "$WELDTRACK" robot
expect_exit 2 "$WELDTRACK" robot --robot nope
expect_err "unknown robot 'nope'" "$WELDTRACK" robot --robot nope
expect_exit 2 "$WELDTRACK" robot --robot rtt --q 1,2
expect_err "expected 3" "$WELDTRACK" robot --robot rtt --q 1,2
expect_err "'nan' is not a finite number" "$WELDTRACK" robot --robot rtt --q 1,nan,2
expect_exit 2 "$WELDTRACK" robot --robot rtt --bogus
expect_exit 2 "$WELDTRACK" nosuchcommand

tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
printf 'robot bad\njoint revolute\n dh 0 0 0 0\n limits 1 -1\n' > "$tmp/bad.robot"
expect_exit 2 "$WELDTRACK" robot --robot-file "$tmp/bad.robot"
expect_err "$tmp/bad.robot:4: limits min 1 is not below max -1" "$WELDTRACK" robot --robot-file "$tmp/bad.robot"
head -c 3000 /dev/urandom > "$tmp/junk.robot"
expect_exit 2 "$WELDTRACK" robot --robot-file "$tmp/junk.robot"
expect_exit 2 "$WELDTRACK" robot --robot-file "$tmp/none.robot"

# the emitted initialiser is valid C that reproduces the model
"$WELDTRACK" robot --robot ur5 --emit-c my_ur5 > "$tmp/ur5.c"
check "emit-c compiles with the firmware warnings" \
  gcc -std=c11 -Wall -Wextra -Werror -Wconversion -Wdouble-promotion -Ifirmware -c "$tmp/ur5.c" -o "$tmp/ur5.o"
finish
