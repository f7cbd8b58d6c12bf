#!/bin/sh
# arm-map-sizes.sh MAP — flash bytes (.text, .rodata, .data input sections)
# a linked image takes, grouped by origin: the fixed-point kernels, the rest of
# the firmware (init-time code), libgcc (soft-float helpers), libm, libc, and
# the image's own harness (startup, semihosting, test code, robot constants).
set -eu
[ $# -eq 1 ] || { echo "usage: $0 MAP" >&2; exit 2; }
awk '
function hex(s,   i, c, v) {
  v = 0; s = tolower(substr(s, 3))
  for (i = 1; i <= length(s); i++) { c = index("0123456789abcdef", substr(s, i, 1)) - 1; v = v * 16 + c }
  return v
}
function group(o) {
  if (o ~ /\((wt_q|wt_ikx_q31|wt_drive_q31)\.o\)$/) return "fixed-point kernels (wt_q, wt_ikx_q31, wt_drive_q31)";
  if (o ~ /libwtfw\.a\(/) return "firmware init-time code (cfg builders, FK fit, validation)";
  if (o ~ /libgcc\.a/) return "libgcc (soft-float / 64-bit helpers)";
  if (o ~ /libm\.a/) return "libm";
  if (o ~ /libc\.a/) return "libc";
  return "image harness (startup, semihosting, test code, robot constants)";
}
/^Linker script and memory map/ { on = 1; next }
!on { next }
/^ \.(text|rodata|data)/ {
  if (NF >= 4) { sz = $3; ob = $4 } else { getline; sz = $2; ob = $3 }
  if (sz ~ /^0x/) { tot[group(ob)] += hex(sz); all += hex(sz) }
}
END {
  for (g in tot) printf "  %7d  %s\n", tot[g], g
  printf "  %7d  total flash\n", all
}' "$1" | sort -k1,1n
