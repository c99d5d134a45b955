#!/usr/bin/env bash
# Baseline timing of Pinocchio (PyPI wheel `pin`, C++ API called directly).
# Not part of CI: the first run downloads ~100 MB of wheels and compiles for
# a minute or more. See README.md.
#
# Usage: tests/bench/pinocchio/run.sh [URDF] [bench args...]
#   URDF defaults to core/robots/panda.urdf (relative to the repo root).
#   Extra args go to the bench binary: --states N --repeats R --calls C --seed S
#   --lock JOINT --no-default-lock
# Environment:
#   RMC_PIN_VENV       venv folder (default ${TMPDIR:-/tmp}/rmc-pin-venv)
#   RMC_PIN_VERSION    pin version to install (default 4.1.0)
#   RMC_PIN_HEADER_ONLY=1  compile the algorithms into the binary from the
#                      headers (-O3, no -march) instead of calling the wheel's
#                      precompiled instantiations in libpinocchio_default.so
#   RMC_PIN_TASKSET    CPU list to pin the benchmark to (e.g. 1), via taskset
#   RMC_PIN_NICE       niceness for the benchmark run (e.g. -10 as root, to be
#                      preempted less by concurrent builds on a shared machine)
# Prints one JSON line on stdout; progress and notes go to stderr.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../../.." && pwd)"
venv="${RMC_PIN_VENV:-${TMPDIR:-/tmp}/rmc-pin-venv}"
pin_version="${RMC_PIN_VERSION:-4.1.0}"
# Build-time headers the runtime wheels do not ship (Eigen; urdfdom-headers 3,
# the version libpinocchio was built against, see PINOCCHIO_URDFDOM_HEADERS_*).
extra_pkgs=("cmeel-eigen==3.4.1" "cmeel-urdfdom-headers==3.0.0")
header_only="${RMC_PIN_HEADER_ONLY:-0}"

urdf=core/robots/panda.urdf
if [ $# -gt 0 ] && [ "${1#--}" = "$1" ]; then urdf="$1"; shift; fi
case "$urdf" in
  /*) ;;
  *) if [ -f "$root/$urdf" ]; then urdf="$root/$urdf"; else urdf="$(pwd)/$urdf"; fi ;;
esac
[ -f "$urdf" ] || { echo "run.sh: no such URDF: $urdf" >&2; exit 1; }

log() { echo "[pin-bench] $*" >&2; }

# 1. venv with the pinned wheels (reused when already there).
py="${PYTHON:-python3}"
if [ ! -x "$venv/bin/python" ]; then
  log "creating venv $venv"
  "$py" -m venv "$venv"
fi
want="pin==$pin_version ${extra_pkgs[*]}"
marker="$venv/.rmc-pin-installed"
if [ "$(cat "$marker" 2>/dev/null || true)" != "$want" ]; then
  log "installing $want (~100 MB)"
  "$venv/bin/python" -m pip install -q --disable-pip-version-check \
    "pin==$pin_version" "${extra_pkgs[@]}" >&2
  echo "$want" >"$marker"
fi
prefix="$(find "$venv/lib" -maxdepth 4 -type d -name cmeel.prefix | head -n1)"
[ -n "$prefix" ] && [ -d "$prefix/include/pinocchio" ] || { log "no cmeel.prefix with pinocchio headers under $venv"; exit 1; }
got_version="$(sed -n 's/^# *define PINOCCHIO_VERSION "\(.*\)"/\1/p' "$prefix/include/pinocchio/config.hpp")"
log "pinocchio headers/libs: $prefix (version $got_version)"

# 2. Compile once, cached by source + flags + version.
cxx="${CXX:-g++}"
defs=(-DNDEBUG
  -DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30
  -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_FUSION_INVOKE_MAX_ARITY=12
  -DPINOCCHIO_WITH_URDFDOM
  -DPINOCCHIO_URDFDOM_HEADERS_MAJOR_VERSION=3 -DPINOCCHIO_URDFDOM_HEADERS_MINOR_VERSION=0
  -DPINOCCHIO_URDFDOM_HEADERS_PATCH_VERSION=0)
if [ "$header_only" = 1 ]; then
  mode=header
else
  mode=lib
  defs+=(-DPINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION)
fi
opt=(-std=c++17 -O3)
flags_str="${opt[*]} (no -march), pinocchio code: $mode"
key="$( { cat "$here/bench.cpp"; echo "$cxx ${opt[*]} ${defs[*]} $got_version"; "$cxx" --version | head -n1; } | sha256sum | cut -c1-16)"
bin="$venv/rmc-pin-bench-$mode-$key"
if [ ! -x "$bin" ]; then
  log "compiling bench.cpp ($mode mode, $cxx ${opt[*]} -DNDEBUG, no -march=native); this takes a minute or more"
  t0=$(date +%s)
  "$cxx" "${opt[@]}" "${defs[@]}" -DRMC_PIN_BUILD_FLAGS="\"$flags_str\"" \
    -isystem "$prefix/include" -isystem "$prefix/include/eigen3" -isystem "$prefix/include/urdfdom_headers" \
    "$here/bench.cpp" -o "$bin.tmp.$$" \
    -L"$prefix/lib" -Wl,-rpath,"$prefix/lib" \
    -lpinocchio_parsers -lpinocchio_default -lurdfdom_model -lboost_filesystem -lboost_serialization
  mv "$bin.tmp.$$" "$bin"
  log "compiled in $(( $(date +%s) - t0 )) s -> $bin"
else
  log "reusing cached binary $bin"
fi
log "note: built with -O3 -DNDEBUG and no -march=native (as in the reference claim);"
if [ "$mode" = lib ]; then
  log "      lib mode: rnea/nle/gravity/coriolis/regressor run the wheel's precompiled"
  log "      libpinocchio_default.so; crba/aba are compiled from the headers (no extern instance)"
else
  log "      header mode: every algorithm is compiled from the headers into the binary"
fi

# 3. Run. The machine context (CPU, cores, load before/after) is appended to
# the JSON so a number is never quoted without it.
load_before="$(cut -d' ' -f1-3 /proc/loadavg)"
log "load: $(uptime)"
export LD_LIBRARY_PATH="$prefix/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
cmd=("$bin" "$urdf" "$@")
if [ -n "${RMC_PIN_TASKSET:-}" ]; then cmd=(taskset -c "$RMC_PIN_TASKSET" "${cmd[@]}"); fi
if [ -n "${RMC_PIN_NICE:-}" ]; then cmd=(nice -n "$RMC_PIN_NICE" "${cmd[@]}"); fi
status=0
out="$("${cmd[@]}")" || status=$?
load_after="$(cut -d' ' -f1-3 /proc/loadavg)"
log "load after: $(uptime)"
cpu="$(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -n1)"
case "$out" in
  *\}) printf '%s, "cpu": "%s", "nproc": %s, "loadavg_before": "%s", "loadavg_after": "%s", "date": "%s"}\n' \
          "${out%\}}" "$cpu" "$(nproc)" "$load_before" "$load_after" "$(date -u +%Y-%m-%dT%H:%M:%SZ)" ;;
  *) printf '%s\n' "$out" ;;
esac
exit "$status"
