#!/bin/sh
# spy.sh VENV JAR URL — `make spy`: lcm-spy with every weldtrack type, or a
# clear message where there is no display (instead of Java's stack trace).
venv=$1 jar=$2 url=$3
if [ -z "${DISPLAY:-}" ] && [ -z "${WAYLAND_DISPLAY:-}" ]; then
  cat >&2 <<MSG
make spy: no display (DISPLAY and WAYLAND_DISPLAY are unset): lcm-spy is a window.
  On a desktop: run make spy there (the bus must reach it: weldtrack run --transport lcm --lcm-url URL).
  Over ssh: ssh -X, or xvfb-run make spy to check it starts.
  Without a window: record the bus with lcm-logger (in $venv/bin), or weldtrack run --log FILE,
  and replay it with lcm-logplayer; docs/lcm.md, "By hand".
MSG
  exit 1
fi
[ -x "$venv/bin/lcm-spy" ] || { echo "make spy: $venv/bin/lcm-spy not found (run make deps)" >&2; exit 1; }
err=$(mktemp)
trap 'rm -f "$err"' EXIT
echo "lcm-spy on $url (types: $jar)"
CLASSPATH="$jar${CLASSPATH:+:$CLASSPATH}" "$venv/bin/lcm-spy" --lcm-url="$url" 2>"$err"
rc=$?
if grep -q "HeadlessException\|Can't connect to X11\|cannot open display\|No X11 DISPLAY" "$err"; then
  echo "make spy: the display ${DISPLAY:-$WAYLAND_DISPLAY} cannot be opened (lcm-spy is a window): check DISPLAY, or use xvfb-run / lcm-logger (docs/lcm.md)" >&2
  exit 1
fi
cat "$err" >&2
exit $rc
