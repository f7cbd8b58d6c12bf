#!/usr/bin/env bash
# run.sh FUZZ_DIR SECONDS TARGET... — replay each target's seed corpus
# (tests/fuzz/corpus/TARGET), then fuzz it for SECONDS, keeping what it finds
# in FUZZ_DIR/work/TARGET (not in the tree). Prints executions, corpus size
# and time per target. Exit 1 on any crash, leak, sanitizer report, property
# failure or timeout: the input is FUZZ_DIR/crash-TARGET-*; after the fix it
# goes into tests/fuzz/corpus/TARGET/.
set -u
D=${1:?usage: run.sh FUZZ_DIR SECONDS TARGET...}; S=${2:?seconds}; shift 2
cd "$(dirname "$0")/../.."
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
fail=0
total=0
for t in "$@"; do
  bin=$D/fuzz_$t corpus=tests/fuzz/corpus/$t work=$D/work/$t
  mkdir -p "$work"
  log=$D/$t.log
  if [ ! -d "$corpus" ] || [ -z "$(ls -A "$corpus")" ]; then echo "FAIL: fuzz $t: no seed corpus in $corpus"; fail=1; continue; fi
  # 1. every corpus entry (the crashes found so far among them) once
  if ! "$bin" -runs=0 "$corpus" > "$log" 2>&1; then
    echo "FAIL: fuzz $t: a corpus entry fails: $(grep -m3 -E 'ERROR|property failed|SUMMARY' "$log")"; fail=1; continue
  fi
  nseed=$(ls "$corpus" | wc -l)
  # 2. fuzz for S seconds from the corpus and what earlier runs found
  if "$bin" -max_total_time="$S" -timeout=20 -rss_limit_mb=2048 -max_len=4096 -print_final_stats=1 \
       -artifact_prefix="$D/crash-$t-" "$work" "$corpus" >> "$log" 2>&1; then
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
    cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1)
    echo "fuzz $t: $nseed seed inputs replayed; ${execs:-?} executions in ${S} s, $(ls "$work" | wc -l) inputs in the work corpus, ${cov:-cov ?}, no crash"
    total=$((total + ${execs:-0}))
  else
    echo "FAIL: fuzz $t: $(grep -m3 -E 'ERROR|property failed|SUMMARY|Test unit written' "$log")"
    echo "      the input: $(ls -t "$D"/crash-"$t"-* 2>/dev/null | head -1); full log $log"
    fail=1
  fi
done
[ $fail -eq 0 ] && echo "fuzz: all ${#} targets clean, $total executions"
exit $fail
