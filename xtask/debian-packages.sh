#!/usr/bin/env bash
# The Debian packages that `cargo xtask demo` and `cargo xtask test` need, declared once.
#
#   bash xtask/debian-packages.sh check demo|test    print the missing ones (one line, space-separated)
#   bash xtask/debian-packages.sh install demo|test  install the missing ones (root on Debian), then check again
#
# Both `.ci/run` and `cargo xtask` call this script; a package is missing when its probe below fails.
set -euo pipefail

mode=${1:-check}
job=${2:-test}

missing=()
need() { # need PACKAGE PROBE...: the package is missing when the probe command fails
  local pkg=$1
  shift
  "$@" >/dev/null 2>&1 || missing+=("$pkg")
}
has_dpkg() { dpkg -s "$1" >/dev/null 2>&1; }

probe() {
  missing=()
  # rmc sim's PNG plots (plotters' ttf text): fontconfig/freetype headers and a font
  need libfontconfig1-dev has_dpkg libfontconfig1-dev
  need libfreetype-dev has_dpkg libfreetype-dev
  need fonts-dejavu-core sh -c 'fc-list | grep -q .'
  # the Python suites' venv (fmpy, cantools, dask, matplotlib, example-robot-data)
  need python3-venv python3 -c 'import ensurepip, venv'
  if [ "$job" = test ]; then
    # tests/fmi-import: the fmi crate's bindgen build needs libclang
    need libclang-dev has_dpkg libclang-dev
    # tests/python/test_fmu_ecos.py: the Ecos co-simulation engine (ecospy) links oneTBB
    need libtbb12 has_dpkg libtbb12
    # the vcan suite: a QEMU guest when the host kernel has no SocketCAN (tests/vcan/README.md)
    need qemu-system-x86 command -v qemu-system-x86_64
    need kmod command -v modprobe
    need iproute2 command -v ip
    need can-utils command -v candump
  fi
}

case "$job" in demo | test) ;; *) echo "usage: $0 check|install demo|test" >&2; exit 2 ;; esac
probe
case "$mode" in
  check)
    echo "${missing[*]}"
    ;;
  install)
    if [ ${#missing[@]} -gt 0 ]; then
      if [ "$(id -u)" != 0 ] || ! command -v apt-get >/dev/null; then
        echo "missing Debian packages: ${missing[*]} (install them as root: apt-get update && apt-get install -y --no-install-recommends ${missing[*]})" >&2
        exit 1
      fi
      echo "installing Debian packages: ${missing[*]}"
      export DEBIAN_FRONTEND=noninteractive
      apt-get update -q
      apt-get install -y -q --no-install-recommends "${missing[@]}"
      probe
      if [ ${#missing[@]} -gt 0 ]; then
        echo "still missing after apt-get install: ${missing[*]}" >&2
        exit 1
      fi
    fi
    ;;
  *) echo "usage: $0 check|install demo|test" >&2; exit 2 ;;
esac
