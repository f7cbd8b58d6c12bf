#!/bin/bash
# tests/lcm/run.sh — LCM integration tests: logs, lcm-spy decodability, live
# multicast, lcm-logger / lcm-logplayer, the two-process lockstep handshake.
# Run inside a private network namespace (make lcm-tests does:
# scripts/netns-run.sh bash tests/lcm/run.sh); it refuses to run outside one,
# because it sends UDP multicast.
#
# Environment (set by tests/lcm/tests.mk): BUILD, VENV, LCM_JAR (the wheel's
# lcm.jar), LCM_JAVA (its share/java), LCM_BIN (its bin/).
set -u
cd "$(dirname "$0")/../.."
BUILD=${BUILD:-build}; VENV=${VENV:-.venv}
: "${LCM_JAR:?}" "${LCM_JAVA:?}" "${LCM_BIN:?}"
if [ "${WT_IN_NETNS:-}" != 1 ]; then
  echo "tests/lcm/run.sh: not inside scripts/netns-run.sh: refusing to send multicast on the host network" >&2
  exit 1
fi

TOOL=$BUILD/lcm/wt_lcm_tool
PY=$VENV/bin/python
export WT_LCM_PY=$BUILD/gen/python
TYPES_JAR=$(realpath "$BUILD/lcmtypes/weldtrack_types.jar")
SPY_CP="$LCM_JAR:$BUILD/lcm/spycheck"
JAVA="java -Djava.net.preferIPv4Stack=true -Xmx128m"
URL='udpm://239.255.76.67:7667?ttl=0'
N=20                      # messages of each kind
NMSG=$((N * $(ls lcmtypes/*.lcm | wc -l)))   # one kind per type

T=$(mktemp -d "${TMPDIR:-/tmp}/wt-lcm-test.XXXXXX")
pids=""
cleanup() { for p in $pids; do kill "$p" 2>/dev/null; done; wait 2>/dev/null; rm -rf "$T"; }
trap cleanup EXIT

fails=0; checks=0
ok()   { checks=$((checks+1)); echo "ok: $*"; }
bad()  { checks=$((checks+1)); fails=$((fails+1)); echo "FAIL: $*"; }
run()  { # run DESCRIPTION CMD... (output shown)
  local what=$1; shift
  if "$@"; then ok "$what"; else bad "$what (exit $?)"; fi
}
# wait_for FILE TEXT SECONDS: until FILE contains TEXT
wait_for() {
  local i=0
  while [ $i -lt $(($3 * 20)) ]; do grep -q "$2" "$1" 2>/dev/null && return 0; sleep 0.05; i=$((i+1)); done
  return 1
}

echo "== network namespace: $(ip -o link | awk -F': ' '{print $2}' | tr '\n' ' ')"

echo "== a log of every message type, written in C"
run "write-log: $NMSG events" "$TOOL" write-log "$T/a.lcmlog" "$T/a.jsonl" $N
ntypes=$(ls lcmtypes/*.lcm | wc -l)
nlogged=$(grep -o '"type":"[^"]*"' "$T/a.jsonl" | sort -u | wc -l)
if [ "$ntypes" -eq "$nlogged" ]; then ok "the log covers all $ntypes types of lcmtypes/"
else bad "lcmtypes/ has $ntypes types, the C side knows $nlogged"; fi
run "C reader (wt_lcm_logr) decodes every event, data round-trips" "$TOOL" read-log "$T/a.lcmlog" "$T/a.jsonl"
run "Python lcm.EventLog + lcm-gen -p types decode every event, data round-trips" \
    "$PY" tests/lcm/lcm_check.py log "$T/a.lcmlog" "$T/a.jsonl"

echo "== decodable the way lcm-spy decodes (lcm.spy.LCMTypeDatabase over CLASSPATH)"
if CLASSPATH=$TYPES_JAR $JAVA -cp "$SPY_CP" SpyCheck --log "$T/a.lcmlog" "$T/spy_log.jsonl" >"$T/spy_log.out" 2>&1; then
  run "SpyCheck: every event of the log decodes with weldtrack_types.jar, values match" \
      "$PY" tests/lcm/lcm_check.py json "$T/spy_log.jsonl" "$T/a.jsonl"
else
  bad "SpyCheck on the log: $(tail -3 "$T/spy_log.out")"
fi
# negative controls: the check must notice a missing type and a changed fingerprint
mkdir -p "$T/jar_missing" && (cd "$T/jar_missing" && jar xf "$TYPES_JAR" && rm weldtrack/heartbeat_t.class && jar cf ../missing.jar weldtrack)
if CLASSPATH=$T/missing.jar $JAVA -cp "$SPY_CP" SpyCheck --log "$T/a.lcmlog" "$T/spy_missing.jsonl" >"$T/spy_missing.out" 2>&1; then
  bad "SpyCheck passed with heartbeat_t missing from the jar"
elif grep -q "WELDTRACK_HEARTBEAT: Undecodable" "$T/spy_missing.out"; then
  ok "SpyCheck fails when a type is missing from the jar (WELDTRACK_HEARTBEAT undecodable)"
else
  bad "SpyCheck with a type missing: unexpected output: $(tail -3 "$T/spy_missing.out")"
fi
mkdir -p "$T/changed/src" "$T/changed/classes"
sed 's/int32_t period_us;/int32_t period_ms;/' lcmtypes/heartbeat_t.lcm > "$T/changed/heartbeat_t.lcm"
"$VENV/bin/lcm-gen" -j --jpath "$T/changed/src" "$T/changed/heartbeat_t.lcm" \
  && javac -nowarn -cp "$LCM_JAR" -d "$T/changed/classes" "$T/changed/src/weldtrack/heartbeat_t.java" \
  && (cd "$T/jar_missing" && cp -r "$T/changed/classes/weldtrack/." weldtrack/ && jar cf ../changed.jar weldtrack)
if CLASSPATH=$T/changed.jar $JAVA -cp "$SPY_CP" SpyCheck --log "$T/a.lcmlog" "$T/spy_changed.jsonl" >"$T/spy_changed.out" 2>&1; then
  bad "SpyCheck passed with a heartbeat_t of another fingerprint"
elif grep -q "WELDTRACK_HEARTBEAT: Undecodable" "$T/spy_changed.out"; then
  ok "SpyCheck fails when a type's fingerprint differs (a field renamed)"
else
  bad "SpyCheck with a changed type: unexpected output: $(tail -3 "$T/spy_changed.out")"
fi

echo "== live over UDP multicast ($URL): C publishes, lcm-spy's decoder receives"
CLASSPATH=$TYPES_JAR $JAVA -cp "$SPY_CP" SpyCheck --url "$URL" $NMSG 30 "$T/spy_live.jsonl" >"$T/spy_live.out" 2>&1 &
spy=$!; pids="$pids $spy"
if wait_for "$T/spy_live.out" "SpyCheck: listening" 30; then
  run "C publishes $NMSG messages through wt_lcm_link" "$TOOL" publish "$URL" "$T/b.jsonl" $N
  if wait "$spy"; then
    run "SpyCheck (live): all decode, values match" "$PY" tests/lcm/lcm_check.py json "$T/spy_live.jsonl" "$T/b.jsonl"
  else
    bad "SpyCheck (live): $(tail -3 "$T/spy_live.out")"
  fi
else
  bad "SpyCheck did not start listening: $(tail -3 "$T/spy_live.out")"
fi

echo "== lcm-logplayer replays the C log; a Python subscriber decodes it"
"$PY" tests/lcm/lcm_check.py sub "$URL" "$T/a.jsonl" 30 >"$T/sub.out" 2>&1 &
sub=$!; pids="$pids $sub"
if wait_for "$T/sub.out" "sub: listening" 20; then
  run "lcm-logplayer plays the log" "$LCM_BIN/lcm-logplayer" --lcm-url="$URL" "$T/a.lcmlog"
  if wait "$sub"; then ok "replayed events decode and match: $(tail -1 "$T/sub.out")"
  else bad "subscriber to lcm-logplayer: $(tail -5 "$T/sub.out")"; fi
else
  bad "Python subscriber did not start: $(tail -3 "$T/sub.out")"
fi

echo "== lcm-logger records live C traffic; the log decodes"
"$LCM_BIN/lcm-logger" --lcm-url="$URL" -f -q "$T/c.lcmlog" >"$T/logger.out" 2>&1 &
logger=$!; pids="$pids $logger"
# lcm-logger has no ready signal: probe until it records (the probe channel is
# skipped by the checkers)
for i in $(seq 1 100); do
  "$PY" -c 'import lcm, sys; lcm.LCM(sys.argv[1]).publish("WT_TEST_PROBE", b"probe")' "$URL"
  sleep 0.2
  [ -s "$T/c.lcmlog" ] && break
done
[ -s "$T/c.lcmlog" ] || bad "lcm-logger records nothing after 20 s"
run "C publishes $NMSG messages" "$TOOL" publish "$URL" "$T/c.jsonl" $N
sleep 0.5
kill -INT "$logger"; wait "$logger" 2>/dev/null
run "lcm-logger's log decodes with the Python types and matches what C sent" \
    "$PY" tests/lcm/lcm_check.py log "$T/c.lcmlog" "$T/c.jsonl"
run "... and with the C reader" "$TOOL" read-log "$T/c.lcmlog" "$T/c.jsonl"

echo "== two processes in lockstep over UDP multicast"
STEPS=2000
"$TOOL" sim "$URL" 2000 >"$T/sim.out" 2>&1 &
sim=$!; pids="$pids $sim"
if "$TOOL" ctrl "$URL" $STEPS 1000 10000 >"$T/ctrl.out" 2>&1; then ok "$(cat "$T/ctrl.out")"
else bad "lockstep controller: $(tail -3 "$T/ctrl.out")"; fi
if wait "$sim"; then ok "$(cat "$T/sim.out")"; else bad "lockstep simulator: $(tail -3 "$T/sim.out")"; fi

echo "== no simulator: the controller's wait is bounded"
t0=$(date +%s%N)
"$TOOL" ctrl "$URL" 1 100 300 >"$T/ctrl2.out" 2>"$T/ctrl2.err"; rc=$?
ms=$(( ($(date +%s%N) - t0) / 1000000 ))
# 300 ms start-up window; 2000 ms allows a loaded 2-core machine
if [ $rc -eq 1 ] && grep -q "no simulator answered within 300 ms" "$T/ctrl2.err" && [ $ms -lt 2000 ]; then
  ok "controller alone: exit 1 after $ms ms: $(cat "$T/ctrl2.err")"
else
  bad "controller alone: exit $rc after $ms ms: $(cat "$T/ctrl2.err")"
fi

echo "$((checks - fails)) passed, $fails failed"
[ $fails -eq 0 ]
