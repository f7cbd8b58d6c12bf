#!/bin/bash
# The command-line conventions (host/cliopts.h, host/commands.def) and the
# input hardening every command shares (host/units.h, host/textfile.h,
# host/json.h):
#   --version / version; help CMD == CMD --help; the commands table against
#   every command's --help (every option the help names is in the table) and
#   against its parser (every table option is known to the command); the bash
#   completion generated from the table lists every command and option and
#   completes; --opt=value; repeated options refused (repeatable ones not);
#   unit suffixes on options (10mm/s, 60cm/min, 2mm, 45deg, 2min, 20mm/s^2,
#   2kHz) give the
#   same result as the SI value; --torch '' refused; a FIFO or a directory as
#   a robot/seam file refused at once; non-UTF-8 bytes in JSON output still
#   valid JSON; numbers: k*pi overflow, denormals, float overflow named.
set -u
. "$(dirname "$0")/lib.sh"
W=$WELDTRACK
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
COMMANDS="robot ik path dyn sim seam run ctrl"

# ---- version, help
want_version=$(tr -d '[:space:]' < "$ROOT/VERSION")
expect_out "weldtrack $want_version" "$W" --version
expect_out "weldtrack $want_version" "$W" version
expect_exit 0 "$W" --version
expect_exit 2 "$W" version extra
for c in $COMMANDS; do
  "$W" help "$c" > "$tmp/h1" 2>&1; r1=$?
  "$W" "$c" --help > "$tmp/h2" 2>&1; r2=$?
  check "help $c == $c --help" cmp -s "$tmp/h1" "$tmp/h2"
  check "help $c exits 0" test "$r1" -eq 0 -a "$r2" -eq 0
done
expect_exit 2 "$W" help nosuch
expect_err "unknown command 'nosuch'" "$W" help nosuch

# ---- the table against each command's help and parser; the completion
"$W" --bash-completion > "$tmp/compl.bash"
check "the completion script is valid bash" bash -n "$tmp/compl.bash"
check "make wrote the completion" cmp -s "$tmp/compl.bash" "$BUILD/share/bash-completion/weldtrack"
opts_of() { # the options the completion offers for command $1
  sed -n "s/^ *$1) opts=\"\\(.*\\)\" ;;\$/\\1/p" "$tmp/compl.bash"
}
for c in $COMMANDS; do
  check "completion lists command $c" grep -q "compgen -W \"[^\"]*\\b$c\\b" "$tmp/compl.bash"
  table=" $(opts_of "$c") "
  # every option the help names is in the table (help texts name other commands' options only
  # after "weldtrack OTHER")
  others=$(echo $COMMANDS | tr ' ' '\n' | grep -vx "$c" | paste -sd'|')
  for o in $("$W" "$c" --help | grep -Ev "weldtrack ($others) --" | grep -o -- '--[a-z][a-z0-9-]*' | sort -u); do
    case "$table" in *" $o "*) ;; *) checks=$((checks+1)); fails=$((fails+1)); echo "FAIL: $c --help names $o, the commands table lacks it";; esac
  done
  # every table option is one the command knows (not "unknown"); options of a
  # command's converter mode are known after the mode's option
  case "$c" in robot) mode="--from-urdf __probe__" ;; seam) mode="--from-dxf __probe__" ;; *) mode="" ;; esac
  for o in $table; do
    [ "$o" = --help ] && continue
    err=$(timeout 20 "$W" "$c" "$o" __probe__ 2>&1 >/dev/null </dev/null)
    case "$err" in *"unknown argument '$o'"*|*"unknown option '$o'"*)
      [ -n "$mode" ] && err=$(timeout 20 "$W" "$c" $mode "$o" __probe__ 2>&1 >/dev/null </dev/null);; esac
    checks=$((checks+1))
    case "$err" in *"unknown argument '$o'"*|*"unknown option '$o'"*) fails=$((fails+1)); echo "FAIL: $c does not know its table option $o: $err";; esac
  done
done
# the completion completes (bash's programmable completion, as a shell would call it)
compl() { # WORDS... -> the completions of the last word
  bash -c '. "$1"; shift; COMP_WORDS=("$@"); COMP_CWORD=$(( ${#COMP_WORDS[@]} - 1 )); _weldtrack; printf "%s\n" "${COMPREPLY[@]}"' _ "$tmp/compl.bash" "$@"
}
check "completion: weldtrack se -> seam" test "$(compl weldtrack se)" = seam
check "completion: weldtrack seam --sp -> --speed" test "$(compl weldtrack seam --sp)" = --speed
check "completion: weldtrack run --can- lists its options" test "$(compl weldtrack run --can- | sort | tr '\n' ' ')" = "--can-dir --can-if --can-inject "
check "completion: weldtrack help ct -> ctrl" test "$(compl weldtrack help ct)" = ctrl
check "completion: weldtrack run --robot u -> ur5" test "$(compl weldtrack run --robot u)" = ur5
touch "$tmp/zz_robot.robot"
check "completion: a file after --robot-file" test "$(compl weldtrack robot --robot-file "$tmp/zz_r")" = "$tmp/zz_robot.robot"

# ---- --opt=value, repeats
"$W" robot --robot rtt > "$tmp/a" 2>&1
"$W" robot --robot=rtt > "$tmp/b" 2>&1
check "--robot=rtt is --robot rtt" cmp -s "$tmp/a" "$tmp/b"
expect_exit 2 "$W" robot --robot rtt --robot ur5
expect_err "--robot given twice" "$W" robot --robot rtt --robot=ur5
expect_err "--json given twice" "$W" robot --robot rtt --json --json
expect_err "--json takes no value" "$W" robot --robot rtt --json=1
expect_err "--speed given twice" "$W" run --robot rtt --seam 'helix R=0.05 b=0.01 turns=1' --speed 0.01 --speed 0.02
# repeatable ones are not refused as repeats
err=$("$W" run --inject stop@1 --inject quickstop@2 --can-inject flip --can-inject flip 2>&1); checks=$((checks+1))
case "$err" in *"given twice"*) fails=$((fails+1)); echo "FAIL: a repeatable option refused: $err";; esac
err=$("$W" sim --volts 1=1 --volts 2=1 2>&1); checks=$((checks+1))
case "$err" in *"given twice"*) fails=$((fails+1)); echo "FAIL: --volts refused as a repeat: $err";; esac

# ---- units on the command line: the same output as the SI value
seam() { "$W" seam --seam 'helix R=0.05 b=0.01 turns=1' --dt 0.5 --csv "$@"; }
seam --speed 0.01 > "$tmp/si.csv"
for v in 10mm/s 60cm/min 0.01m/s 1cm/s 600mm/min; do
  seam --speed "$v" > "$tmp/u.csv" 2>&1
  check "seam --speed $v == 0.01" cmp -s "$tmp/si.csv" "$tmp/u.csv"
done
seam --speed=10mm/s --duration 2000ms > "$tmp/u2.csv"; seam --speed 0.01 --duration 2 > "$tmp/si2.csv"
check "--duration 2000ms == 2" cmp -s "$tmp/si2.csv" "$tmp/u2.csv"
seam --speed 0.01 --accel 0.02 --jerk 0.5 > "$tmp/si3.csv"; seam --speed 0.01 --accel 0.03 --jerk 0.5 > "$tmp/si4.csv"
check "--accel changes the time law (so the next checks can fail)" test "$(cat "$tmp/si3.csv")" != "$(cat "$tmp/si4.csv")"
for v in "--accel 20mm/s^2 --jerk 500mm/s^3" "--accel 2cm/s² --jerk 0.5m/s³" "--accel=0.02m/s^2 --jerk=50cm/s^3"; do
  seam --speed 0.01 $v > "$tmp/u3.csv" 2>&1
  check "seam $v == --accel 0.02 --jerk 0.5" cmp -s "$tmp/si3.csv" "$tmp/u3.csv"
done
expect_err "--accel: '2mm/s': 'mm/s' is not a unit of acceleration" "$W" seam --seam 'line A=0,0,0 B=0.1,0,0' --speed 0.01 --dt 1 --accel 2mm/s
expect_err "--rate 50: must be in [100, 10000] Hz" "$W" ctrl --hal lcm --robot rtt --rate 50Hz
expect_err "--rate 20000: must be in [100, 10000] Hz" "$W" run --robot rtt --seam 'helix R=0.05 b=0.01 turns=1' --rate 20kHz
"$W" seam --seam 'line A=0,0,0 B=0.1,0,0' --speed 0.01 --dt 1 --overlap 2mm > /dev/null 2>&1; checks=$((checks+1))
expect_err "--speed: '10deg': 'deg' is not a unit of speed" "$W" seam --seam 'line A=0,0,0 B=0.1,0,0' --speed 10deg --dt 1
"$W" ik --robot rtt --target 0.1,0.1,0.1 --json > "$tmp/ik1" 2>&1
"$W" ik --robot rtt --target 100mm,10cm,0.1m --json > "$tmp/ik2" 2>&1
check "ik --target 100mm,10cm,0.1m == 0.1,0.1,0.1" cmp -s "$tmp/ik1" "$tmp/ik2"
"$W" ik --robot ur5 --pose 0.3,0.1,0.4,0,3.141592653589793,0 --json > "$tmp/p1" 2>&1
"$W" ik --robot ur5 --pose 300mm,0.1,0.4,0,180deg,0 --json > "$tmp/p2" 2>&1
check "ik --pose with mm and deg == SI" cmp -s "$tmp/p1" "$tmp/p2"
expect_err "--target: '1deg': 'deg' is not a unit of length" "$W" ik --robot rtt --target 1deg,0,0

# ---- job files take the same units as their options (the key's option's kind in the commands table)
jobrun() { # $1: the [travel] line, $2: the [torch] line; prints the run's deterministic numbers
  printf '[robot]\npreset = "rtt"\n[seam]\nspec = "helix R=0.05 b=0.01 turns=1"\n[torch]\n%s\n[travel]\n%s\n[run]\nduration = 3\nquiet = true\n' \
    "$2" "$1" > "$tmp/u.toml"
  "$W" run --job "$tmp/u.toml" --json 2>/dev/null | python3 -c "import json,sys; d=json.load(sys.stdin); print(d['status'], d.get('reason'), d['weld_time_s'], d['pos_err_rms_m'], d['pos_err_max_m'], d['speed_err_rel'], d['cycles'])"
}
jobrun 'speed = 0.01' 'work = 30' > "$tmp/j_si"
jobrun 'speed = 0.012' 'work = 30' > "$tmp/j_other"
check "a job's speed changes the run (so the next checks can fail)" test "$(cat "$tmp/j_si")" != "$(cat "$tmp/j_other")"
for v in '"10mm/s"' '"60cm/min"' '"0.6m/min"'; do
  jobrun "speed = $v" 'work = "30deg"' > "$tmp/j_u"
  check "job file speed = $v, work = \"30deg\" == 0.01, 30" cmp -s "$tmp/j_si" "$tmp/j_u"
done
jobrun 'speed = "10deg"' 'work = 30' > "$tmp/j_e"
check "job file speed = \"10deg\" names the key and the unit" grep -q "u.toml:8: \[travel\] speed: '10deg': 'deg' is not a unit of speed" "$tmp/j_e"
jobrun 'speed = 0.01' 'work = "2rad"' > "$tmp/j_e"
check "job file work = \"2rad\" is 114.6 degrees: out of range" grep -q "u.toml:6: \[torch\] work: 114.59.*: must be in (-85, 85)" "$tmp/j_e"
printf '[robot]\npreset = rtt\n[seam]\nspec = helix R=0.05 b=0.01 turns=1\n[torch]\nwork = 30\n[travel]\nspeed = 10mm/s\n[run]\nduration = 3\nquiet = true\n' > "$tmp/u.ini"
"$W" run --job "$tmp/u.ini" --json 2>/dev/null | python3 -c "import json,sys; d=json.load(sys.stdin); print(d['status'], d.get('reason'), d['weld_time_s'], d['pos_err_rms_m'], d['pos_err_max_m'], d['speed_err_rel'], d['cycles'])" > "$tmp/j_ini"
check "INI job file speed = 10mm/s == 0.01" cmp -s "$tmp/j_si" "$tmp/j_ini"
printf '[robot]\npreset = rtt\n[seam]\nspec = helix R=0.05 b=0.01 turns=1\n[travel]\nspeed = 0x1p-7\n' > "$tmp/hex.ini"
# a job file's weave keys against the firmware's range table (firmware/wt_weave.h), named with FILE:LINE
wv() { printf '[robot]\npreset = "rtt"\n[seam]\nspec = "helix R=0.05 b=0.01 turns=1"\n[weave]\nshape = "sine"\n%s\n' "$1" > "$tmp/w.toml"; }
wv 'amp = 0.08'; expect_err "w.toml:7: [weave] amp: 0.08: must be within [0.0001, 0.05] m" "$W" run --job "$tmp/w.toml"
wv 'ramp = 1e-30'; expect_err "w.toml:7: [weave] ramp: 1e-30: must be 0 or within [0.001, 10] m" "$W" run --job "$tmp/w.toml"
wv 'width = "20cm"'; expect_err "w.toml:7: [weave] width: 0.2: must be within [0.0002, 0.1] m" "$W" run --job "$tmp/w.toml"
expect_err "hex.ini:6: [travel] speed: '0x1p-7'" "$W" run --job "$tmp/hex.ini"

# ---- refusals name their argument
expect_err "--tool: only with --from-urdf F" "$W" robot --robot ur5 --tool 0,0,0.1,0,0,0
expect_err "--step: only with --from-dxf F" "$W" seam --seam 'line A=0,0,0 B=0.1,0,0' --speed 0.01 --dt 1 --step 1mm
"$W" run --robot rtt --seam 'helix R=0.05 b=0.01 turns=1' --speed 1 --speed=2 --json 2>/dev/null > "$tmp/rep.json"; r=$?
check "run --json: a repeated option (found by the conventions' pre-pass) is one refusal object, exit 2" python3 -c "
import json,sys; d=json.load(open('$tmp/rep.json')); sys.exit(not ($r==2 and d['status']=='refused' and d['reason'].startswith('--speed given twice')))"
"$W" run --robot rtt --seam 'helix R=0.05 b=0.01 turns=1' --speed 10deg --json 2>/dev/null > "$tmp/unit.json"
check "run --json: a wrong unit is one refusal object naming it" python3 -c "
import json,sys; d=json.load(open('$tmp/unit.json')); sys.exit(not (d['status']=='refused' and \"'deg' is not a unit of speed\" in d['reason']))"
printf 'robot big\njoint revolute\n dh 0 0 0 0\n limits -1 1\n mass 1e39\n' > "$tmp/bigmass.robot"
"$W" run --robot-file "$tmp/bigmass.robot" --seam 'helix R=0.05 b=0.01 turns=1' --json 2>/dev/null > "$tmp/rf.json"
check "run --json: a bad robot file's refusal names the file, line and key" python3 -c "
import json,sys; d=json.load(open('$tmp/rf.json')); sys.exit(not (d['status']=='refused' and 'bigmass.robot:5' in d['reason'] and \"'mass'\" in d['reason']))"
expect_exit 2 "$W" run --robot rtt --seam 'helix R=0.05 b=0.01 turns=1' --torch ''
expect_err "--torch '': give work=DEG, travel=DEG and/or spin=free|fixed|DEG" "$W" run --robot rtt --seam 'helix R=0.05 b=0.01 turns=1' --torch ''
expect_err "--torch: work= given twice" "$W" run --robot rtt --seam 'helix R=0.05 b=0.01 turns=1' --torch 'work=10 work=20'
expect_exit 2 "$W" path --robot ur5 --seam 'saddle R=0.1 r=0.05 angle=90' --steps 2 --torch ' '
expect_exit 2 "$W" robot --robot rtt --q '1e308*pi,0,0'
expect_err "--q: '1e308*pi' is not a finite number" "$W" robot --robot rtt --q '1e308*pi,0,0'
expect_exit 0 "$W" robot --robot rtt --q '1e-310,0.4,0.6'   # a subnormal is a number
expect_err "--target: '1e39' is out of range" "$W" ik --robot rtt --target 1e39,0,0
expect_err "--q0: '1e39' is out of range" "$W" ik --robot rtt --target 0.1,0.1,0.1 --q0 1e39,0,0
expect_err "--tol: '1e-300'" "$W" ik --robot rtt --target 0.1,0.1,0.1 --tol 1e-300
expect_exit 2 "$W" seam --seam 'line A=0,0,0 B=0.1,0,0' --speed 0.01 --dt 1 --weave 'sine ramp=1e-300'
expect_err "ramp=1e-300: must be 0 or within [0.001, 10] m" "$W" seam --seam 'line A=0,0,0 B=0.1,0,0' --speed 0.01 --dt 1 --weave 'sine ramp=1e-300'
expect_err "amp=2: must be within [0.0001, 0.05] m" "$W" seam --seam 'line A=0,0,0 B=0.1,0,0' --speed 0.01 --dt 1 --weave 'sine amp=2'
expect_exit 2 "$W" run --robot rtt --seam 'helix R=0.05 b=0.01 turns=1' --weave 'sine ramp=1e-30'
expect_err "ramp=1e-30" "$W" run --robot rtt --seam 'helix R=0.05 b=0.01 turns=1' --weave 'sine ramp=1e-30'

# ---- files that are not files
mkfifo "$tmp/fifo"
start=$(date +%s)
expect_err "is not a regular file (a FIFO)" timeout 10 "$W" robot --robot-file "$tmp/fifo"
expect_err "is not a regular file (a FIFO)" timeout 10 "$W" seam --seam-file "$tmp/fifo" --speed 0.01 --dt 1
expect_err "is not a regular file (a FIFO)" timeout 10 "$W" run --robot rtt --seam-file "$tmp/fifo"
# the readers a library or a converter does (job files, URDF, DXF, points files)
mkfifo "$tmp/fifo.toml" "$tmp/fifo.ini" "$tmp/fifo.dxf"
printf '[robot]\npreset = "rtt"\n[seam]\nfile = "fifo"\n' > "$tmp/seamfifo.toml"
expect_err "is not a regular file (a FIFO)" timeout 10 "$W" run --job "$tmp/fifo.toml"
expect_err "is not a regular file (a FIFO)" timeout 10 "$W" run --job "$tmp/fifo.ini"
expect_err "$tmp/fifo: is not a regular file (a FIFO)" timeout 10 "$W" run --job "$tmp/seamfifo.toml"
printf '[placement]\norigin = [0.3, 0, 0.2]\n' >> "$tmp/seamfifo.toml"   # placed: the job file reads the seam file itself
expect_err "seamfifo.toml:4: [seam] file: $tmp/fifo: is not a regular file (a FIFO)" timeout 10 "$W" run --job "$tmp/seamfifo.toml"
expect_err "is not a regular file (a FIFO)" timeout 10 "$W" robot --from-urdf "$tmp/fifo" --base a --tip b
expect_err "is not a regular file (a FIFO)" timeout 10 "$W" seam --from-dxf "$tmp/fifo.dxf"
expect_err "is not a regular file (a FIFO)" timeout 10 "$W" seam --seam "points file=$tmp/fifo" --speed 0.01 --dt 1
expect_err "is not a regular file (a FIFO)" timeout 10 "$W" seam --seam "points file=$tmp/fifo.dxf" --speed 0.01 --dt 1
check "the FIFOs were refused at once (no hang)" test $(( $(date +%s) - start )) -lt 10
expect_err "is a directory, not a file" "$W" robot --robot-file "$tmp"
expect_err "is a directory, not a file" "$W" seam --seam-file "$tmp" --speed 0.01 --dt 1
mkdir "$tmp/d.toml"
expect_err "is a directory, not a file" "$W" run --job "$tmp/d.toml"
expect_err "is a directory, not a file" "$W" robot --from-urdf "$tmp" --base a --tip b
expect_err "is a directory, not a file" "$W" seam --from-dxf "$tmp"

# ---- robot files: units, float overflow on the right key
sed 's/^\( *\)limits -pi pi$/\1limits -170deg 170deg/' "$ROOT/robots/rtt.robot" > "$tmp/deg.robot"
expect_out "-2.9671" "$W" robot --robot-file "$tmp/deg.robot"
printf 'robot big\njoint revolute\n dh 0 0 0 0\n limits -1 1\n mass 1e39\n' > "$tmp/big.robot"
expect_err "big.robot:5: 'mass' value 1 is out of range" "$W" robot --robot-file "$tmp/big.robot"

# ---- JSON stays valid with bytes that are not UTF-8
printf 'robot caf\xe9\njoint revolute\n dh 0 0 0 0\n limits -1 1\n' > "$tmp/latin1.robot"
"$W" robot --robot-file "$tmp/latin1.robot" --json > "$tmp/l.json" 2>&1
check "a Latin-1 robot name: valid JSON, read back as 'café'" python3 -c "
import json,sys; d=json.loads(open('$tmp/l.json','rb').read().decode('utf-8')); sys.exit(0 if d['name']=='caf\u00e9' else 1)"
finish
