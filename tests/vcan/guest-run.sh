#!/usr/bin/env bash
# tests/vcan/guest-run.sh OUTDIR LISTFILE [test-binary args...]
#
# Inner half of tests/vcan/run-suite.sh: runs where vcan0..3 are up (inside the QEMU guest, or on
# the host when it has vcan). Keep it cheap: in the guest every process start costs 0.3-2 s, so
# it uses bash builtins and starts only candump plus the test binaries.
#
# LISTFILE lines: name<TAB>package-dir<TAB>executable. Each executable runs with cwd = its package
# dir and CARGO_MANIFEST_DIR set (as `cargo test` would), with `--ignored` and the extra args.
# Writes OUTDIR/results.tsv (name<TAB>exit code) and OUTDIR/candump.log.
set -u
out=$1 list=$2
shift 2
results=$out/results.tsv
: > "$results"

export RMC_VCAN_IFACE=${RMC_VCAN_IFACE:-vcan0}
export RMC_VCAN_IFACE2=${RMC_VCAN_IFACE2:-vcan1}
export RMC_VCAN_IFACES=${RMC_VCAN_IFACES:-${VCAN_VM_IFACES:-vcan0 vcan1 vcan2 vcan3}}

# A sleep without starting a process: read with a timeout on a pipe nobody writes to.
if exec {nap_fd}<> <(:) 2>/dev/null; then nap() { read -r -t "$1" -u "$nap_fd" _ || true; }
else nap() { sleep "$1"; }; fi

# Number of raw receivers bound to "any" device in the kernel's catch-all list.
any_receivers() {
  local n=0 line
  [ -r /proc/net/can/rcvlist_all ] || { echo 0; return; }
  while IFS= read -r line; do [[ $line =~ ^[[:space:]]+any[[:space:]].*raw ]] && n=$((n + 1)); done \
    < /proc/net/can/rcvlist_all
  echo "$n"
}

# ---- candump (kernel timestamps, log format) in the background -------------------------------
candump_pid=
if command -v candump >/dev/null 2>&1; then
  before=$(any_receivers)
  candump -ta -L any > "$out/candump.log" 2> "$out/candump.err" &
  candump_pid=$!
  # Wait (bounded) until candump's socket is bound, so the first test frames are captured.
  for ((i = 0; i < 600; i++)); do
    [ "$(any_receivers)" -gt "$before" ] && break
    kill -0 "$candump_pid" 2>/dev/null || break
    nap 0.05
  done
  if ! kill -0 "$candump_pid" 2>/dev/null; then
    echo "vcan suite: warning: candump exited early: $(< "$out/candump.err")"; candump_pid=
  elif [ "$(any_receivers)" -le "$before" ]; then
    echo "vcan suite: warning: candump not bound after 30 s; the bus log may miss early frames"
  fi
else
  echo "vcan suite: candump not found (package can-utils); no bus log" > "$out/candump.log"
  echo "vcan suite: note: candump not found (package can-utils); no bus log"
fi

# ---- test binaries -------------------------------------------------------------------------
while IFS=$'\t' read -r name dir exe; do
  [ -n "$name" ] || continue
  echo "     Running $name ($exe)"
  ( cd "$dir" && CARGO_MANIFEST_DIR=$dir exec "$exe" --ignored "$@" )
  printf '%s\t%s\n' "$name" "$?" >> "$results"
done < "$list"

# ---- stop candump --------------------------------------------------------------------------
if [ -n "$candump_pid" ]; then
  kill -INT "$candump_pid" 2>/dev/null
  wait "$candump_pid" 2>/dev/null
  frames=0
  while IFS= read -r _; do frames=$((frames + 1)); done < "$out/candump.log"
  echo "vcan suite: candump captured $frames frames"
fi
exit 0
