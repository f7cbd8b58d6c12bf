#!/usr/bin/env bash
# vcan-run.sh [--] CMD [ARG...] — run CMD where virtual CAN interfaces exist:
#
#     vcan0   classic CAN (MTU 16: CAN FD frames are refused, as on a classic bus)
#     vcan1   CAN FD      (MTU 72)
#
# CMD gets WT_CAN_IF=vcan0, WT_CANFD_IF=vcan1 and WT_VCAN_PATH=native|vm.
#
# Two ways, tried in this order (WT_VCAN=auto, the default):
#   native  as root, when this kernel can create vcan devices: CMD runs in a
#           fresh network namespace (unshare -n) holding its own vcan0/vcan1,
#           so it never touches the host's interfaces or a parallel run.
#   vm      otherwise (no CAN in this kernel, or not root): Debian's kernel,
#           which has vcan, is booted with virtme-ng under QEMU, sharing the
#           host's root filesystem read-only (the checkout, build/, .venv and
#           /usr are the host's; /tmp, /etc, /var are copy-on-write overlays;
#           /dev/shm is empty). CMD runs as root in the guest.
# WT_VCAN=native or WT_VCAN=vm forces a way and fails if it is impossible.
# It prints which way it took. It never skips: when neither way works it says
# what is missing and exits 125.
#
# Exit status: CMD's own (read back from a status file the guest writes into a
# shared directory, not from QEMU's exit code); 124 if CMD timed out; 125 if
# vcan-run itself failed (no way to get vcan, the VM did not boot or report).
#
# Environment:
#   WT_VCAN_TIMEOUT  seconds CMD may run (default 600); the VM gets
#                    WT_VCAN_BOOT_TIMEOUT (default 300) more to boot and stop
#   WT_VCAN_OUT      a host directory CMD may write its results to (shared
#                    read-write into the VM; everything else is read-only there)
#   WT_VCAN_KERNEL   kernel image for the VM (default: newest /boot/vmlinuz-*
#                    whose modules include vcan)
#   WT_VCAN_MEM      guest memory (default 1G); WT_VCAN_CPUS guest CPUs (default 2)
#   WT_VCAN_LOCK     the file that lets only one VM run at a time on this
#                    machine (default /tmp/weldtrack-vcan-vm.lock; a second
#                    run waits, saying so)
#   WT_VCAN_KVM=1    use KVM (default off: KVM hangs on the build machine; TCG
#                    emulation is slower, see docs/can.md for the numbers)
#   VENV             the venv holding virtme-ng (default: <checkout>/.venv)
# Every WT_* variable, PATH, LANG, BUILD, PYTHON and VENV are passed on to CMD.
set -u
ROOT=$(cd "$(dirname "$0")/.." && pwd)
say() { echo "vcan-run: $*" >&2; }
die() { say "$*"; exit 125; }

[ "${1:-}" = "--" ] && shift
case "${1:-}" in
"" | -h | --help)
  sed -n '2,/^set -u/p' "$0" | sed '$d; s/^# \{0,1\}//' >&2
  [ -n "${1:-}" ] && exit 0 || exit 2 ;;
esac

MODE=${WT_VCAN:-auto}
TIMEOUT=${WT_VCAN_TIMEOUT:-600}
BOOT_TIMEOUT=${WT_VCAN_BOOT_TIMEOUT:-300}
case "$MODE" in auto | native | vm) ;; *) die "WT_VCAN must be auto, native or vm (got '$MODE')" ;; esac
case "$TIMEOUT$BOOT_TIMEOUT" in *[!0-9]*) die "WT_VCAN_TIMEOUT and WT_VCAN_BOOT_TIMEOUT must be whole seconds" ;; esac
if [ -n "${WT_VCAN_OUT:-}" ]; then
  mkdir -p "$WT_VCAN_OUT" || die "cannot create WT_VCAN_OUT=$WT_VCAN_OUT"
  WT_VCAN_OUT=$(cd "$WT_VCAN_OUT" && pwd)
  export WT_VCAN_OUT
fi

# The interfaces, made inside whatever network namespace runs this.
make_ifaces() {
  ip link add dev vcan0 type vcan && ip link set vcan0 mtu 16 up &&
    ip link add dev vcan1 type vcan && ip link set vcan1 mtu 72 up
}

# ------------------------------------------------------------------ native
why_not_native=""
native_possible() {
  if [ "$(id -u)" -ne 0 ]; then why_not_native="not root (creating vcan needs CAP_NET_ADMIN)"; return 1; fi
  for t in ip unshare timeout; do
    command -v "$t" >/dev/null 2>&1 || { why_not_native="'$t' is missing"; return 1; }
  done
  modprobe vcan >/dev/null 2>&1 || true
  if ! err=$(unshare -n sh -c 'ip link add dev wtprobe0 type vcan' 2>&1); then
    why_not_native="this kernel ($(uname -r)) cannot create vcan devices: ${err:-failed}"
    return 1
  fi
}

run_native() {
  say "path: native (kernel $(uname -r), fresh network namespace, vcan0 classic + vcan1 FD)"
  export WT_CAN_IF=vcan0 WT_CANFD_IF=vcan1 WT_VCAN_PATH=native
  unshare -n -- bash -c "$(declare -f make_ifaces)"'
    ip link set lo up
    make_ifaces || { echo "vcan-run: could not create vcan0/vcan1 in the namespace" >&2; exit 125; }
    exec timeout -k 10 "$0" "$@"' "$TIMEOUT" "$@"
  local rc=$?
  [ $rc -eq 124 ] && say "CMD timed out after ${TIMEOUT} s"
  exit $rc
}

# ------------------------------------------------------------------ VM
why_not_vm=""
VENV=${VENV:-$ROOT/.venv}
case "$VENV" in /*) ;; *) VENV=$ROOT/$VENV ;; esac
pick_kernel() {
  if [ -n "${WT_VCAN_KERNEL:-}" ]; then echo "$WT_VCAN_KERNEL"; return; fi
  local k v
  for k in $(ls -1 /boot/vmlinuz-* 2>/dev/null | sort -rV); do
    v=${k#/boot/vmlinuz-}
    if ls /lib/modules/"$v"/kernel/drivers/net/can/vcan.ko* >/dev/null 2>&1; then echo "$k"; return; fi
  done
}
vm_possible() {
  KERNEL=$(pick_kernel)
  if [ -z "$KERNEL" ]; then why_not_vm="no /boot/vmlinuz-* with a vcan module (Debian: apt-get install linux-image-amd64)"; return 1; fi
  [ -r "$KERNEL" ] || { why_not_vm="kernel image $KERNEL is missing or unreadable"; return 1; }
  local v=${KERNEL##*/vmlinuz-}
  ls /lib/modules/"$v"/kernel/drivers/net/can/vcan.ko* >/dev/null 2>&1 ||
    { why_not_vm="kernel $KERNEL has no vcan module under /lib/modules/$v"; return 1; }
  [ -x "$VENV/bin/vng" ] || { why_not_vm="virtme-ng is missing ($VENV/bin/vng; run: make deps)"; return 1; }
  command -v qemu-system-x86_64 >/dev/null 2>&1 || { why_not_vm="qemu-system-x86_64 is missing (apt-get install qemu-system-x86)"; return 1; }
  command -v timeout >/dev/null 2>&1 || { why_not_vm="'timeout' (coreutils) is missing"; return 1; }
}

run_vm() {
  local mem=${WT_VCAN_MEM:-1G} cpus=${WT_VCAN_CPUS:-2} kvm=--disable-kvm
  [ "${WT_VCAN_KVM:-0}" = 1 ] && kvm=""
  # One VM at a time on this machine: two TCG guests at once starve a 2-core
  # host and turn lockstep timing tests into load tests. Wait for the other.
  local lock=${WT_VCAN_LOCK:-/tmp/weldtrack-vcan-vm.lock}
  exec 8>"$lock" || die "cannot open the VM lock $lock"
  if ! flock -n 8; then
    say "another weldtrack VM is running on this machine: waiting for it ($lock)"
    flock 8 || die "cannot take the VM lock $lock"
  fi
  say "path: VM (virtme-ng, kernel ${KERNEL##*/}, ${kvm:+TCG }${kvm:-KVM}, $cpus CPUs, $mem; vcan0 classic + vcan1 FD)"
  # The shared read-write directory for the status file: under the checkout's
  # build/ (not /tmp, which the guest overlays).
  local base=${BUILD:-build}
  case "$base" in /*) ;; *) base=$ROOT/$base ;; esac
  mkdir -p "$base/vcan-run" || die "cannot create $base/vcan-run"
  RUNDIR=$(mktemp -d "$base/vcan-run/run.XXXXXX") || die "mktemp failed under $base/vcan-run"
  trap 'rm -rf "$RUNDIR"' EXIT
  {
    echo '#!/bin/bash'
    echo "# written by vcan-run.sh; runs as root inside the VM"
    local v
    for v in PATH LANG LC_ALL BUILD PYTHON VENV $(compgen -e | grep '^WT_'); do
      [ -n "${!v+x}" ] && printf 'export %s=%q\n' "$v" "${!v}"
    done
    echo 'export WT_CAN_IF=vcan0 WT_CANFD_IF=vcan1 WT_VCAN_PATH=vm'
    printf 'cd %q || exit 125\n' "$PWD"
    printf 'RUNDIR=%q\n' "$RUNDIR"
    declare -f make_ifaces
    cat <<'EOS'
report() { echo "$1" > "$RUNDIR/status"; exit "$1"; }
modprobe vcan || { echo "vcan-run (guest): modprobe vcan failed" >&2; report 125; }
make_ifaces || { echo "vcan-run (guest): could not create vcan0/vcan1" >&2; report 125; }
echo "vcan-run (guest): kernel $(uname -r), $(nproc) CPUs, $(ip -br link | grep -c vcan) vcan interfaces, cwd $PWD"
t0=$(date +%s%N)
EOS
    printf 'timeout -k 10 %q' "$TIMEOUT"
    printf ' %q' "$@"
    echo
    cat <<'EOS'
rc=$?
echo $(( ($(date +%s%N) - t0) / 1000000 )) > "$RUNDIR/cmd_ms"
report $rc
EOS
  } > "$RUNDIR/guest.sh"
  local rw=(--rwdir "$RUNDIR")
  [ -n "${WT_VCAN_OUT:-}" ] && rw+=(--rwdir "$WT_VCAN_OUT")
  local t0 t1 rc
  t0=$(date +%s%N)
  # vng runs virtme-run from the venv's bin/. `timeout` kills the whole
  # process group (vng, qemu) when the guest hangs.
  PATH="$VENV/bin:$PATH" timeout -k 15 $((TIMEOUT + BOOT_TIMEOUT)) \
    "$VENV/bin/vng" --run "$KERNEL" $kvm --memory "$mem" --cpus "$cpus" --user root \
    "${rw[@]}" --exec "bash $RUNDIR/guest.sh" </dev/null 2>&1 | tr -d '\r'
  rc=${PIPESTATUS[0]}
  t1=$(date +%s%N)
  if [ ! -s "$RUNDIR/status" ]; then
    [ "$rc" -eq 124 ] && die "the VM did not finish within $((TIMEOUT + BOOT_TIMEOUT)) s (killed)"
    die "the VM exited (vng status $rc) without reporting CMD's status: it did not boot, or panicked — see the output above"
  fi
  local st ms
  st=$(cat "$RUNDIR/status")
  ms=$(cat "$RUNDIR/cmd_ms" 2>/dev/null || echo 0)
  [ "$st" = "$rc" ] || say "note: vng exited $rc, CMD exited $st (the status file wins)"
  [ "$st" -eq 124 ] && say "CMD timed out after ${TIMEOUT} s"
  say "VM: $(( (t1 - t0) / 1000000 )) ms in all, CMD $ms ms, boot + shutdown $(( (t1 - t0) / 1000000 - ms )) ms; CMD exit $st"
  exit "$st"
}

# ------------------------------------------------------------------ choose
case "$MODE" in
native)
  native_possible || die "WT_VCAN=native: impossible: $why_not_native"
  run_native "$@" ;;
vm)
  vm_possible || die "WT_VCAN=vm: impossible: $why_not_vm"
  run_vm "$@" ;;
auto)
  if native_possible; then run_native "$@"; fi
  if vm_possible; then
    say "native vcan impossible ($why_not_native): booting a VM"
    run_vm "$@"
  fi
  die "no way to get vcan: native: $why_not_native; VM: $why_not_vm" ;;
esac
