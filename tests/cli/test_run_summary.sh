#!/bin/bash
# weldtrack run's summary contract (issues 11 §3, 15.2, 15.6, 17):
#  - `--json` prints exactly one JSON object on every outcome, refusals and
#    usage errors included, with `status` and `reason`; every statistic that
#    was not measured is null, never 0 (and "—" in the table);
#  - a failed setup (a robot file the controller refuses: `encoder 0`) is a
#    refusal, exit 2, never "completed";
#  - --out / --log are checked before anything moves (exit 2, no cycle run);
#  - progress on stderr: whole lines every few seconds when stderr is not a
#    terminal (a CI log), never the \r line there; nothing with --quiet.
set -u
. "$(dirname "$0")/lib.sh"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
W=$WELDTRACK
H="helix R=0.05 b=0.01 turns=2"

# one_json NAME WANT_EXIT ARGS...: exactly one JSON object on stdout, the exit code
one_json() {
  local name=$1 want=$2; shift 2
  "$W" run "$@" --json > "$tmp/$name.json" 2> "$tmp/$name.err"
  local rc=$?; checks=$((checks+1))
  if [ $rc -ne "$want" ]; then echo "FAIL: $name: exit $rc, want $want: $(cat "$tmp/$name.err")"; fails=$((fails+1)); fi
  checks=$((checks+1))
  if ! python3 - "$tmp/$name.json" <<'EOF'
import json, sys
txt = open(sys.argv[1]).read()
d, end = json.JSONDecoder().raw_decode(txt)
sys.exit(0 if isinstance(d, dict) and txt[end:].strip() == "" and "status" in d and "reason" in d else 1)
EOF
  then echo "FAIL: $name: stdout is not exactly one JSON object with status and reason: $(cat "$tmp/$name.json")"; fails=$((fails+1)); fi
}
json_check() { # FILE 'python expression over d' DESCRIPTION
  checks=$((checks+1))
  if ! python3 -c "import json,sys; d=json.load(open('$1')); sys.exit(0 if ($2) else 1)"; then
    echo "FAIL: $3: $2 -- $(cat "$1")"; fails=$((fails+1))
  fi
}
STATS="['pos_err_rms_m','pos_err_max_m','speed_err_rel','sat_time_s','ik_iter_mean','ik_iter_max','cycle_us_p50','cycle_us_p99','cycle_us_max','deadline_misses','weld_time_s','sim_time_s']"

# ---- refusals and usage errors: one object, status refused, the reason, nulls
one_json badkey 2 --robot rtt --seam "helix R=-1"
json_check "$tmp/badkey.json" "d['status']=='refused' and 'R=-1' in d['reason'] and all(d[k] is None for k in $STATS) and d['cycles']==0" "bad seam key: refused, named, every statistic null"
one_json badspeed 2 --robot rtt --seam helix --speed nan
json_check "$tmp/badspeed.json" "d['status']=='refused' and '--speed' in d['reason'] and d['robot'] is None" "bad --speed before the robot is known: refused, robot null"
one_json unknownopt 2 --robot rtt --seam helix --bogus
json_check "$tmp/unknownopt.json" "d['status']=='refused' and \"'--bogus'\" in d['reason']" "unknown option: refused, named"
one_json badtransport 2 --robot rtt --seam helix --transport pigeon
json_check "$tmp/badtransport.json" "d['status']=='refused' and 'inproc, lcm, can' in d['reason']" "unknown transport: the known ones listed"
printf '[robot]\nname = "ur5"\n' > "$tmp/badkey.toml"
one_json badjobfile 2 --job "$tmp/badkey.toml"
json_check "$tmp/badjobfile.json" "d['status']=='refused' and 'badkey.toml:2' in d['reason'] and 'name' in d['reason']" "a bad job file: refused, FILE:LINE and the key named"
one_json nojobfile 2 --job "$tmp/none.toml"
json_check "$tmp/nojobfile.json" "d['status']=='refused' and 'none.toml' in d['reason']" "a missing job file: refused, named"
one_json unreachable 1 --robot rtt --seam "$H origin=3,0,0" --quiet
json_check "$tmp/unreachable.json" "d['status']=='refused' and 'unreachable: seam point s = 0.0000 m' in d['reason'] and abs(d['length_m']-0.6286)<1e-3 and d['pos_err_rms_m'] is None" "unreachable: refused, the point named, the length known, errors null"
one_json noforce 2 --robot rtt --seam "curve" --force 40
json_check "$tmp/noforce.json" "d['status']=='refused' and 'two-axis Cartesian' in d['reason']" "force mode on rtt: refused"

# ---- 15.2: a setup the controller refuses is never a success
sed '0,/encoder 4096/s//encoder 0/' robots/rtt.robot > "$tmp/enc0.robot"
one_json enc0 2 --robot-file "$tmp/enc0.robot" --seam "$H" --quiet
json_check "$tmp/enc0.json" "d['status']=='refused' and 'invalid configuration' in d['reason'] and d['cycles']==0" "encoder 0: refused before anything ran"
expect_err "every joint needs a motor and an encoder" "$W" run --robot-file "$tmp/enc0.robot" --seam "$H" --quiet

# ---- 15.6: --out / --log checked before anything moves
one_json badout 2 --robot rtt --seam "$H" --out /nonexistent/dir --quiet
json_check "$tmp/badout.json" "d['status']=='refused' and d['reason'].startswith('--out /nonexistent/dir') and d['cycles']==0" "--out in a missing directory: refused first"
touch "$tmp/plainfile"
one_json outfile 2 --robot rtt --seam "$H" --out "$tmp/plainfile" --quiet
json_check "$tmp/outfile.json" "'not a directory' in d['reason']" "--out naming a file: not a directory"
one_json badlog 2 --robot rtt --seam "$H" --log /nonexistent/run.lcmlog --quiet
json_check "$tmp/badlog.json" "d['status']=='refused' and d['reason'].startswith('--log /nonexistent/run.lcmlog') and d['wall_time_s']==0" "--log in a missing directory: refused before the run"
one_json logdir 2 --robot rtt --seam "$H" --log "$tmp" --quiet
json_check "$tmp/logdir.json" "'not a regular file' in d['reason']" "--log naming a directory: refused"

# ---- an aborted run: what was not measured is null, what was is a number
one_json notsettled 1 --robot ur5 --seam "saddle R=0.1 r=0.05 angle=90" --torch "work=45" --duration 10 --model-ee-mass off --abort-error 0.1 --start-tol 0.1 --dob off --quiet
json_check "$tmp/notsettled.json" "d['status']=='aborted' and d['weld_time_s']==0 and d['pos_err_rms_m'] is None and d['ori_err_max_rad'] is None and d['speed_err_rel'] is None and d['ik_iter_mean'] is None" "aborted before the weld: weld time 0 (observed), the weld's errors null"
json_check "$tmp/notsettled.json" "d['cycle_us_p99'] > 0 and d['sim_time_s'] > 0 and d['cycles'] > 0 and d['deadline_misses'] is not None" "aborted before the weld: cycle times, time and counts measured"
# the table shows the dash where JSON has null
"$W" run --robot ur5 --seam "saddle R=0.1 r=0.05 angle=90" --torch "work=45" --duration 10 --model-ee-mass off \
  --abort-error 0.1 --start-tol 0.1 --dob off --quiet > "$tmp/notsettled.txt" 2>/dev/null
check "table: the unmeasured position error is a dash" grep -q "position error RMS .*—" "$tmp/notsettled.txt"

# ---- a completed run: every statistic is a number
one_json done 0 --robot rr_planar --seam "curve shape=circle R=0.05" --quiet
json_check "$tmp/done.json" "d['status']=='completed' and all(isinstance(d[k], (int, float)) for k in $STATS)" "completed: every statistic measured"

# ---- progress lines: whole lines on a non-terminal stderr, none with --quiet
"$W" run --robot rtt --seam "$H" --json > /dev/null 2> "$tmp/progress.err"
checks=$((checks+1))
if ! python3 - "$tmp/progress.err" <<'EOF'
import sys
raw = open(sys.argv[1], "rb").read()
lines = [l for l in raw.decode().split("\n") if l.startswith("weldtrack run: ") and " seam " in l and "ETA" in l]
sys.exit(0 if b"\r" not in raw and len(lines) >= 2 and lines[0].split()[2] == "disabled" and lines[-1].split()[2] == "ready" else 1)
EOF
then echo "FAIL: progress on a non-terminal stderr: want whole lines, no \\r: $(head -c 400 "$tmp/progress.err")"; fails=$((fails+1)); fi
"$W" run --robot rtt --seam "$H" --duration 3 --quiet > /dev/null 2> "$tmp/quiet.err"
check "--quiet: no progress at all" test ! -s "$tmp/quiet.err"
finish
