#!/bin/bash
# The CAN transport's command line without a bus (this machine's kernel may
# have no CAN at all): bad arguments are usage errors naming the argument,
# a missing bus is a clear failure naming what to do, an unreachable --job
# refuses to start the controller. The runs on a live bus: tests/hil.
set -u
. "$(dirname "$0")/lib.sh"
H="helix R=0.05 b=0.01 turns=2"

# ctrl --hal can
expect_exit 2 "$WELDTRACK" ctrl --hal can --robot rtt --can-if vcan0 --deadline-n 0
expect_err "--deadline-n '0'" "$WELDTRACK" ctrl --hal can --robot rtt --can-if vcan0 --deadline-n 0
expect_exit 2 "$WELDTRACK" ctrl --hal can --robot rtt --can-if vcan0 --abort-error -1
expect_exit 1 "$WELDTRACK" ctrl --hal can --robot rtt --job "$H"
expect_err "needs --can-if IF" "$WELDTRACK" ctrl --hal can --robot rtt --job "$H"
# usage (15.7): one clock, a bad --job is bad usage (2), an unreachable one a refusal (1)
expect_exit 2 "$WELDTRACK" ctrl --hal can --robot rtt --can-if vcan0 --lockstep --realtime
expect_err "--lockstep and --realtime" "$WELDTRACK" ctrl --hal can --robot rtt --can-if vcan0 --lockstep --realtime
expect_exit 2 "$WELDTRACK" ctrl --hal can --robot rtt --can-if vcan0 --job "helix R=-1"
expect_exit 1 "$WELDTRACK" ctrl --hal can --robot rtt --can-if vcan0 --job "$H origin=3,0,0"
expect_err "refused before anything moved" "$WELDTRACK" ctrl --hal can --robot rtt --can-if vcan0 --job "$H origin=3,0,0"
expect_err "--job 0 'helix R=-1'" "$WELDTRACK" ctrl --hal can --robot rtt --can-if vcan0 --job "helix R=-1"
expect_out "can    SocketCAN" "$WELDTRACK" ctrl --help
# a bus that is not there: the interface named (no CAN in the kernel, or no such interface)
expect_exit 1 "$WELDTRACK" ctrl --hal can --robot rtt --can-if wtnonexist0 --job "$H"
expect_err "--can-if wtnonexist0" "$WELDTRACK" ctrl --hal can --robot rtt --can-if wtnonexist0 --job "$H"

# sim --io can
expect_exit 2 "$WELDTRACK" sim --robot rtt --io can --can-if vcan0 --inject pigeon
expect_err "kind must be flip, repeat" "$WELDTRACK" sim --robot rtt --io can --can-if vcan0 --inject pigeon
expect_exit 2 "$WELDTRACK" sim --robot rtt --io can --can-if vcan0 --inject flip,joint=4
expect_err "joint=4 is not a joint 1..3" "$WELDTRACK" sim --robot rtt --io can --can-if vcan0 --inject flip,joint=4
expect_exit 2 "$WELDTRACK" sim --robot rtt --io can --can-if vcan0 --inject flip,count=0
expect_exit 2 "$WELDTRACK" sim --robot rtt --io can --can-if vcan0 --inject "flip,at=nan"
expect_exit 2 "$WELDTRACK" sim --robot rtt --io can --inject flip
# an injection only the CAN mode can make, named (15.7)
expect_exit 2 "$WELDTRACK" sim --robot rtt --inject bogus
expect_err "--inject bogus: only with --io can" "$WELDTRACK" sim --robot rtt --inject bogus
expect_exit 2 "$WELDTRACK" sim --robot rtt --io lcm --inject flip
expect_err "needs --can-if" "$WELDTRACK" sim --robot rtt --io can
expect_exit 1 "$WELDTRACK" sim --robot rtt --io can --can-if wtnonexist0
expect_err "--can-if wtnonexist0" "$WELDTRACK" sim --robot rtt --io can --can-if wtnonexist0
expect_out 'can: the drives of `weldtrack ctrl --hal can` on a CAN bus' "$WELDTRACK" sim --help

# run --transport can
expect_exit 2 "$WELDTRACK" run --robot rtt --seam "$H" --realtime
expect_err "need --transport can" "$WELDTRACK" run --robot rtt --seam "$H" --can-if vcan0
# every option of the in-process run is taken over CAN (the job travels whole): past the
# checks these fail only because the bus is not there (rtt carries its torch as mounted:
# a torch angle within the planner's 5 degrees, host/plan.h)
tmpd=$(mktemp -d); trap 'rm -rf "$tmpd"' EXIT
printf '# a seam file\ncurve shape=circle\n  R=0.05\n' > "$tmpd/c.seam"
for a in "--weave sine amp=0.002 freq=2" "--torch travel=3" "--out $tmpd/out" "--log $tmpd/bus.log"; do
  # shellcheck disable=SC2086
  expect_exit 1 "$WELDTRACK" run --robot rtt --seam "$H" --transport can --can-if wtnonexist0 --quiet ${a%% *} "${a#* }"
done
expect_exit 1 "$WELDTRACK" run --robot rr_planar --seam-file "$tmpd/c.seam" --transport can --can-if wtnonexist0 --quiet
expect_exit 1 "$WELDTRACK" run --robot pp_gantry --seam "curve shape=ellipse a=0.1 b=0.07" --force 40 --transport can --can-if wtnonexist0 --quiet
expect_err "wtnonexist0: " "$WELDTRACK" run --robot rtt --seam "$H" --transport can --can-if wtnonexist0 --torch travel=3 --quiet
expect_exit 1 "$WELDTRACK" run --robot rtt --seam "$H" --transport can --can-if wtnonexist0 --quiet
expect_err "scripts/vcan-run.sh" "$WELDTRACK" run --robot rtt --seam "$H" --transport can --can-if wtnonexist0 --quiet
expect_exit 1 "$WELDTRACK" run --robot rtt --seam "$H origin=3,0,0" --transport can --quiet
finish
