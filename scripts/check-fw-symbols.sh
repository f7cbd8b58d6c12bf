#!/bin/sh
# check-fw-symbols.sh OBJ... — fail if any firmware object references the heap,
# stdio or process exit. Reads the undefined symbols with nm (what the linker
# would pull in), not the sources.
#   --self-test   prove the check catches a planted malloc and printf.
set -eu
NM=${NM:-nm}
FORBIDDEN='^_*(malloc|calloc|realloc|free|aligned_alloc|posix_memalign|memalign|valloc|printf|fprintf|sprintf|snprintf|vprintf|vfprintf|vsprintf|vsnprintf|dprintf|puts|fputs|putc|fputc|putchar|getchar|fgets|gets|scanf|fscanf|sscanf|fopen|fclose|fread|fwrite|fflush|fseek|ftell|perror|stdout|stderr|stdin|exit|_exit|abort|atexit|system|sbrk|_sbrk|__printf_chk|__fprintf_chk|__sprintf_chk|__snprintf_chk|__vsnprintf_chk|__vfprintf_chk|__puts_chk|_IO_[a-z_]*)$'
if [ "${1:-}" = "--self-test" ]; then
  tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
  printf '#include <stdlib.h>\nvoid *f(unsigned n){return malloc(n);}\n' > "$tmp/a.c"
  printf '#include <stdio.h>\nvoid g(int x){printf("%%d", x);}\n' > "$tmp/b.c"
  ${CC:-cc} -c "$tmp/a.c" -o "$tmp/a.o"; ${CC:-cc} -O2 -c "$tmp/b.c" -o "$tmp/b.o"
  for o in a b; do
    if "$0" "$tmp/$o.o" >/dev/null 2>&1; then echo "check-fw-symbols self-test: planted $o.o was NOT caught" >&2; exit 1; fi
  done
  echo "check-fw-symbols self-test: planted malloc and printf are caught"
  exit 0
fi
[ $# -gt 0 ] || { echo "usage: $0 OBJ... | --self-test" >&2; exit 2; }
bad=0
for o in "$@"; do
  hits=$($NM -u "$o" | awk '{print $NF}' | grep -E "$FORBIDDEN" || true)
  if [ -n "$hits" ]; then
    echo "firmware object $o references forbidden symbols:" $hits >&2
    bad=1
  fi
done
[ $bad -eq 0 ] || exit 1
echo "firmware symbols clean: $# objects, no heap, stdio or exit"
