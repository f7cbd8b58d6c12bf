# lib.sh — tiny assertions for command-line tests (sourced, not run).
fails=0
checks=0
_show() { printf '%q ' "$@"; }
check() { # check DESCRIPTION CMD...
  local what=$1; shift; checks=$((checks+1))
  if "$@" >/dev/null 2>&1; then :; else echo "FAIL: $what: $(_show "$@")"; fails=$((fails+1)); fi
}
expect_exit() { # expect_exit CODE CMD...
  local want=$1; shift; checks=$((checks+1))
  "$@" >/dev/null 2>&1; local got=$?
  [ "$got" -eq "$want" ] || { echo "FAIL: exit $got, want $want: $(_show "$@")"; fails=$((fails+1)); }
}
expect_out() { # expect_out SUBSTRING CMD...   (stdout)
  local want=$1; shift; checks=$((checks+1))
  local out; out=$("$@" 2>/dev/null)
  case "$out" in *"$want"*) ;; *) echo "FAIL: stdout lacks '$want': $(_show "$@")"; fails=$((fails+1));; esac
}
expect_err() { # expect_err SUBSTRING CMD...   (stderr)
  local want=$1; shift; checks=$((checks+1))
  local err; err=$("$@" 2>&1 >/dev/null)
  case "$err" in *"$want"*) ;; *) echo "FAIL: stderr lacks '$want' (got: $err): $(_show "$@")"; fails=$((fails+1));; esac
}
finish() {
  if [ "$fails" -ne 0 ]; then echo "$fails of $checks checks failed"; exit 1; fi
  echo "$checks checks passed"
}
