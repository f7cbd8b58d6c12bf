#!/bin/bash
# tests/lcm/test_multihost.sh — a controller across machines: the controller
# (`weldtrack ctrl --hal lcm`), the simulator (`weldtrack sim --io lcm`) and
# the supervisor (`weldtrack run --transport lcm --remote`) each in a network
# namespace of its own — three machines on one switch: veth pairs into one
# Linux bridge, 10.77.0.0/24, multicast routed to each machine's eth0, TTL 1 —
# and a fourth namespace running lcm-logger, recording every channel.
#
#  - the demo helix (rtt, R 0.05 m, pitch 0.01 m, 2 turns, 10 mm/s) with the
#    bounds of the in-process run (tests/cli/test_run.sh): completed, no
#    faults, position error RMS <= 0.1 mm and max <= 0.3 mm against the
#    simulator's true TCP, travel speed within 1 %, the whole seam welded
#  - the traffic crossed the bridge: each machine's eth0 sent and received
#  - lcm-logger's file (the fourth machine) holds every weldtrack channel and
#    decodes with the Python types; it saw (nearly) every cycle
#  - a TTL of 0 does not leave a machine: the controller alone on ttl=0 is
#    never heard by the supervisor
# Run inside scripts/netns-run.sh (make lcm-multihost-test does): the bridge
# and the four namespaces live in that private network namespace, so nothing
# here touches the host's network. Needs root (ip netns).
set -u
cd "$(dirname "$0")/../.."
BUILD=${BUILD:-build}; VENV=${VENV:-.venv}
if [ "${WT_IN_NETNS:-}" != 1 ]; then
  echo "tests/lcm/test_multihost.sh: not inside scripts/netns-run.sh: refusing to touch the host network" >&2
  exit 1
fi
W=$(realpath "$BUILD/bin/weldtrack")
PY=$VENV/bin/python
export WT_LCM_PY=$BUILD/gen/python
: "${LCM_BIN:?}"
T=$(mktemp -d "${TMPDIR:-/tmp}/wt-multihost.XXXXXX")
S=wt$$                      # namespace names: unique per run
URL='udpm://239.255.76.67:7667?ttl=1'
fails=0; checks=0
ok()  { checks=$((checks+1)); echo "ok: $*"; }
bad() { checks=$((checks+1)); fails=$((fails+1)); echo "FAIL: $*"; }
pids=""
cleanup() {
  for p in $pids; do kill -TERM "$p" 2>/dev/null; done
  sleep 0.3
  for p in $pids; do kill -KILL "$p" 2>/dev/null; done
  for m in ctl sim sup log; do ip netns del "$S-$m" 2>/dev/null; done
  ip link del "$S-br" 2>/dev/null
  rm -rf "$T"
}
trap cleanup EXIT

echo "== four machines on one switch: a bridge, veth pairs, 10.77.0.0/24, multicast on eth0, TTL 1"
ip link add "$S-br" type bridge || { echo "FAIL: cannot make a bridge (root? ip?)"; exit 1; }
ip link set "$S-br" type bridge mcast_snooping 0   # no IGMP querier on this switch: flood multicast
ip link set "$S-br" up
n=0
for m in ctl sim sup log; do
  n=$((n+1))
  ip netns add "$S-$m"
  ip link add "$S-$m" type veth peer name eth0 netns "$S-$m"
  ip link set "$S-$m" master "$S-br" up
  ip -n "$S-$m" link set lo up
  ip -n "$S-$m" addr add "10.77.0.$n/24" dev eth0
  ip -n "$S-$m" link set eth0 up multicast on
  ip -n "$S-$m" route add 224.0.0.0/4 dev eth0
done
on() { local m=$1; shift; ip netns exec "$S-$m" "$@"; }  # (in the background: ip netns exec itself, so $! is the process)
for m in ctl sim sup log; do
  echo "   $m: $(on $m ip -br addr show eth0 | awk '{print $1, $3}'), routes: $(on $m ip route | tr '\n' ';')"
done

echo "== lcm-logger on the fourth machine"
ip netns exec "$S-log" "$LCM_BIN/lcm-logger" --lcm-url="$URL" -f -q "$T/bus.lcmlog" > "$T/logger.out" 2>&1 &
logger=$!; pids="$pids $logger"
for i in $(seq 1 100); do   # lcm-logger has no ready signal: probe from another machine until it records
  on sup "$PY" -c 'import lcm, sys; lcm.LCM(sys.argv[1]).publish("WT_TEST_PROBE", b"probe")' "$URL"
  sleep 0.2
  [ -s "$T/bus.lcmlog" ] && break
done
if [ -s "$T/bus.lcmlog" ]; then ok "lcm-logger (10.77.0.4) records what another machine (10.77.0.3) sends"
else bad "lcm-logger records nothing after 20 s: $(cat "$T/logger.out")"; fi

echo "== TTL 0 stays on its machine"
# listen(MACHINE, SECONDS): how many ctrl_status_t messages that machine hears on $URL
listen() {
  on "$1" timeout 30 "$PY" -c '
import lcm, select, sys, time
lc = lcm.LCM(sys.argv[1]); got = []
lc.subscribe("WELDTRACK_CTRL_STATUS", lambda c, d: got.append(d))
end = time.time() + float(sys.argv[2])
while time.time() < end:
    if select.select([lc.fileno()], [], [], 0.1)[0]: lc.handle()
print(len(got))' "$URL" "$2"
}
# the same 3 s heard on the controller's own machine (ttl=0 still loops back
# there: the controller did run) and on the supervisor's
heard() { # URL -> "LOCAL REMOTE"
  ip netns exec "$S-ctl" "$W" ctrl --hal lcm --robot rtt --lcm-url "$1" 2> "$T/ctl.err" &
  local c=$! l r; pids="$pids $c"
  listen ctl 3 > "$T/heard.local" &
  r=$(listen sup 3); wait $!; l=$(cat "$T/heard.local")
  kill -TERM $c; wait $c 2>/dev/null
  echo "${l:-0} ${r:-0}"
}
read -r local0 heard0 < <(heard 'udpm://239.255.76.67:7667?ttl=0')
read -r local1 heard1 < <(heard "$URL")
echo "   statuses heard in 3 s at ttl=0: $local0 on the controller's machine, $heard0 on the supervisor's; at ttl=1: $local1, $heard1"
[ "$local0" -gt 0 ] && [ "$heard0" = 0 ] && ok "a controller on ttl=0 is heard on its machine only" ||
  bad "ttl=0: heard $local0 on its machine, $heard0 across the bridge"
[ "$heard1" -gt 0 ] && ok "... at ttl=1 across the bridge too ($heard1 statuses)" || bad "ttl=1 not heard across the bridge ($heard1)"

echo "== the demo helix: controller 10.77.0.1, simulator 10.77.0.2, supervisor 10.77.0.3"
ip netns exec "$S-sim" "$W" sim --robot rtt --io lcm --lcm-url "$URL" --idle-timeout 600 2> "$T/sim.err" &
sim=$!; pids="$pids $sim"
ip netns exec "$S-ctl" "$W" ctrl --hal lcm --robot rtt --lcm-url "$URL" --heartbeat-timeout 2 2> "$T/ctl.err" &
ctl=$!; pids="$pids $ctl"
t0=$(date +%s.%N)
on sup "$W" run --robot rtt --seam "helix R=0.05 b=0.01 turns=2" --speed 0.01 --transport lcm --lcm-url "$URL" --remote \
  --json > "$T/helix.json" 2> "$T/helix.err"
rc=$?
wall=$(python3 -c "print(f'{$(date +%s.%N) - $t0:.1f}')")
if [ $rc -eq 0 ]; then ok "run --remote across machines: exit 0 (${wall} s)"; else bad "run exit $rc: $(tail -5 "$T/helix.err")"; fi
jc() { # 'python expression over d' DESCRIPTION
  if python3 -c "import json,sys; d=json.load(open('$T/helix.json')); sys.exit(0 if ($1) else 1)" 2>/dev/null; then ok "$2"
  else bad "$2: $1 -- $(head -c 600 "$T/helix.json")"; fi
}
jc "d['transport']=='lcm' and d['status']=='completed' and d['faults']==[]" "the helix completes, no faults"
jc "d['pos_err_rms_m'] <= 1e-4 and d['pos_err_max_m'] <= 3e-4" "position error RMS <= 0.1 mm, max <= 0.3 mm (true TCP)"
jc "d['speed_err_rel'] <= 0.01" "travel speed within 1 %"
jc "d['weld_time_s'] > 60" "the whole 0.63 m welded"
python3 -c "import json; d=json.load(open('$T/helix.json')); print(f\"   RMS {1e3*d['pos_err_rms_m']:.4f} mm, max {1e3*d['pos_err_max_m']:.4f} mm, speed {100*d['speed_err_rel']:.2f} %, {d['cycles']} cycles, {d['sim_time_s']:.1f} s simulated in {d['wall_time_s']:.1f} s\")"
line=$(grep "weldtrack run: lcm" "$T/helix.err" | tail -1)
echo "   $line"
kill -TERM $ctl $sim; wait $ctl 2>/dev/null; wait $sim 2>/dev/null
sleep 0.5
kill -INT $logger; wait $logger 2>/dev/null

echo "== the traffic went through the switch"
for m in ctl sim sup log; do
  tx=$(on $m cat /sys/class/net/eth0/statistics/tx_packets); rx=$(on $m cat /sys/class/net/eth0/statistics/rx_packets)
  echo "   $m eth0: $tx packets sent, $rx received"
  case $m in log) [ "$rx" -gt 60000 ] && ok "$m received the run ($rx packets)" || bad "$m eth0 received $rx";;
             # the supervisor sends heartbeats (10 Hz) and commands: at least half the heartbeats of the run's wall time
             sup) min_tx=$(python3 -c "import json; print(int(5 * json.load(open('$T/helix.json'))['wall_time_s']))")
                  [ "$tx" -ge "$min_tx" ] && [ "$rx" -gt 500 ] && ok "$m sent (>= $min_tx: 5 a second) and received over its eth0" || bad "$m eth0: tx $tx (want >= $min_tx) rx $rx";;
             *) [ "$tx" -gt 500 ] && [ "$rx" -gt 500 ] && ok "$m sent and received over its eth0" || bad "$m eth0: tx $tx rx $rx";; esac
done

echo "== the fourth machine's log"
"$PY" tests/lcm/sup_check.py log "$T/bus.lcmlog" --state 2 --every-channel > "$T/log.out"; lrc=$?
sed 's/^/   /' "$T/log.out"
[ $lrc -eq 0 ] && ok "lcm-logger's log: every channel, decodes, TRACKING statuses" || bad "the logger's log"
timeout 600 "$PY" - "$T/bus.lcmlog" "$T/helix.json" "$WT_LCM_PY" <<'PYEOF' && ok "the logger saw at least 99 % of the cycles' setpoints" || bad "the logger missed cycles"
import json, sys
sys.path.insert(0, sys.argv[3])
import lcm
n = sum(1 for ev in lcm.EventLog(sys.argv[1], "r") if ev.channel == "WELDTRACK_SETPOINT")
cycles = json.load(open(sys.argv[2]))["cycles"]
print(f"   setpoints logged {n}, cycles recorded by the supervisor {cycles}")
sys.exit(0 if n >= 0.99 * cycles else 1)
PYEOF

echo "$((checks - fails)) passed, $fails failed"
[ $fails -eq 0 ]
