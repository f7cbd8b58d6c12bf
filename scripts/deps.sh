#!/bin/sh
# deps.sh check|install — what a fresh Debian 12 machine lacks for weldtrack.
#
#   check    exit 0 if everything is present, else list what is missing (exit 1)
#   install  install what is missing, saying what: Debian packages with apt-get
#            (as root, or through sudo for a normal user), PyPI packages into the
#            project-local .venv (never system-wide). Idempotent.
set -eu
cd "$(dirname "$0")/.."
VENV=${VENV:-.venv}

# Debian packages, and why.
APT_PKGS="
build-essential pkg-config git
libcmocka-dev
liborocos-kdl-dev libeigen3-dev
libode-dev
gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm
python3 python3-venv python3-pip
default-jdk
libglib2.0-0
can-utils iproute2 kmod
qemu-system-x86 linux-image-amd64 busybox-static
valgrind
clang-16 libclang-rt-16-dev cppcheck gcovr stress-ng
liburdfdom-dev libtomlplusplus-dev libinih-dev
libkdl-parser-dev
chromium
"

missing_apt() {
  for p in $APT_PKGS; do
    st=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
    case "$st" in *"install ok installed"*) ;; *) echo "$p" ;; esac
  done
}

venv_ok() {
  [ -x "$VENV/bin/python" ] || return 1
  [ -f "$VENV/.requirements" ] && cmp -s "$VENV/.requirements" scripts/requirements.txt || return 1
  "$VENV/bin/python" -c 'import lcm, cantools, matplotlib, numpy, ezdxf' 2>/dev/null || return 1
  [ -x "$VENV/bin/lcm-gen" ] && [ -x "$VENV/bin/vng" ] || return 1
}

case "${1:-check}" in
check)
  m=$(missing_apt | tr '\n' ' ')
  ok=1
  if [ -n "$m" ]; then echo "missing Debian packages: $m"; ok=0; fi
  if ! venv_ok; then echo "missing or stale $VENV (PyPI: $(grep -v '^#' scripts/requirements.txt | awk '{print $1}' | tr '\n' ' '))"; ok=0; fi
  [ $ok -eq 1 ] && echo "dependencies: all present"
  [ $ok -eq 1 ]
  ;;
install)
  m=$(missing_apt | tr '\n' ' ')
  if [ -n "$m" ]; then
    if [ "$(id -u)" -eq 0 ]; then SUDO=""
    elif command -v sudo >/dev/null 2>&1; then SUDO="sudo"
    else echo "deps: need root or sudo to install Debian packages: $m" >&2; exit 1; fi
    echo "deps: installing Debian packages: $m"
    $SUDO apt-get update -q
    $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends $m
  else
    echo "deps: Debian packages already installed"
  fi
  if ! venv_ok; then
    PY=${PYTHON:-python3}
    [ -x "$VENV/bin/python" ] || { echo "deps: creating $VENV with $($PY --version 2>&1)"; $PY -m venv "$VENV"; }
    echo "deps: installing into $VENV: $(grep -v '^#' scripts/requirements.txt | awk '{print $1}' | tr '\n' ' ')"
    "$VENV/bin/python" -m pip install -q --upgrade pip
    "$VENV/bin/python" -m pip install -q -r scripts/requirements.txt
    cp scripts/requirements.txt "$VENV/.requirements"
  else
    echo "deps: $VENV already up to date"
  fi
  "$0" check
  ;;
*) echo "usage: $0 check|install" >&2; exit 2 ;;
esac
