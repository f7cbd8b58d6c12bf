#!/usr/bin/env bash
# scripts/vcan-run.sh without booting anything: usage, and that it fails
# loudly (exit 125, saying why) when it cannot get vcan — never a silent skip.
# Its working paths are exercised by can-vcan-test (the VM here) and, inside
# that, tests/can/vcan_suite.sh (the native path, in the guest's kernel).
cd "$(dirname "$0")/../.."
. tests/cli/lib.sh
R=scripts/vcan-run.sh

expect_exit 2 $R
expect_exit 0 $R --help
expect_err "Exit status" $R --help
expect_exit 125 env WT_VCAN=bogus $R true
expect_err "WT_VCAN must be auto, native or vm" env WT_VCAN=bogus $R true
expect_exit 125 env WT_VCAN_TIMEOUT=abc $R true
# the VM way, impossible for each reason it checks
expect_exit 125 env WT_VCAN=vm WT_VCAN_KERNEL=/nonexistent/vmlinuz $R true
expect_err "kernel image /nonexistent/vmlinuz is missing" env WT_VCAN=vm WT_VCAN_KERNEL=/nonexistent/vmlinuz $R true
expect_exit 125 env WT_VCAN=vm VENV=/nonexistent-venv $R true
expect_err "virtme-ng is missing" env WT_VCAN=vm VENV=/nonexistent-venv $R true
# the native way: where this kernel has no vcan (the build machine) it must
# refuse, and auto with the VM made impossible too must fail naming both
if [ "$(id -u)" -eq 0 ] && unshare -n sh -c 'ip link add dev wtprobe0 type vcan' 2>/dev/null; then
  expect_exit 7 env WT_VCAN=native $R sh -c 'ip -d link show vcan1 | grep -q "mtu 72" && exit 7'
  expect_out "vcan0" env WT_VCAN=native $R ip -br link
else
  expect_exit 125 env WT_VCAN=native $R true
  expect_err "WT_VCAN=native: impossible" env WT_VCAN=native $R true
  expect_exit 125 env VENV=/nonexistent-venv $R true
  expect_err "no way to get vcan: native:" env VENV=/nonexistent-venv $R true
fi
finish
