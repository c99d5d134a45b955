#!/usr/bin/env bash
# tests/vcan/run-suite.sh [test-binary args...]
#
# The vcan test suite (entry point for `cargo xtask test`):
#  1. builds the `vcan_*` integration-test binaries on the host
#     (cargo test -p rmc-can -p rmc-cli --test 'vcan_*' --no-run; honours CARGO_TARGET_DIR; the
#     `rmc` binary that vcan_drive_sim starts is built with it),
#  2. boots ONE vcan environment via tests/vcan/run-in-vm.sh (QEMU guest, or the host if it has
#     vcan) and runs every binary there with `--ignored` (extra args are passed to each binary,
#     e.g. a test-name filter or --nocapture), with candump logging all buses,
#  3. prints a cargo-test style summary.
# Artifacts in tests/artifacts/vcan/: output.log, candump.log, console.log (guest serial),
# results.tsv, binaries.tsv, cargo-build.json.
#
# A check a test could not run (e.g. tracking on a guest that did not keep the rate) is appended by the test
# to $RMC_VCAN_SKIP_LOG (tests/artifacts/vcan/skipped.tsv: test<TAB>check<TAB>reason) and reported as
# SKIPPED in the summary, never counted as passed.
#
# Exit: 0 all passed; 101 a test failed or no test ran; 125 harness failure (VM/setup);
# cargo's exit code if the build failed.
#
# Environment: VCAN_SUITE_PACKAGES (default "rmc-can rmc-cli"), VCAN_SUITE_CARGO_ARGS (extra cargo args,
# e.g. "--release"), VCAN_VM_TIMEOUT (default here 900 s), and the VCAN_VM_* of run-in-vm.sh.
set -uo pipefail
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
ROOT=$(cd "$HERE/../.." && pwd)
cd "$ROOT" || exit 125
ART=$ROOT/tests/artifacts/vcan
mkdir -p "$ART" || exit 125
rm -rf "$ART/bin"; rm -f "$ART"/{output.log,candump.log,candump.err,console.log,results.tsv,binaries.tsv,cargo-build.json,skipped.tsv}
export RMC_VCAN_SKIP_LOG=$ART/skipped.tsv
now() { date +%s.%N; }
secs() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.1f", b - a }'; }
t0=$(now)

# ---- 1. build -----------------------------------------------------------------------------
cargo_args=(test --no-run --message-format=json-render-diagnostics --test 'vcan_*')
for p in ${VCAN_SUITE_PACKAGES:-rmc-can rmc-cli}; do cargo_args+=(-p "$p"); done
# shellcheck disable=SC2206
cargo_args+=(${VCAN_SUITE_CARGO_ARGS:-})
echo "vcan suite: cargo ${cargo_args[*]}"
cargo "${cargo_args[@]}" > "$ART/cargo-build.json"
brc=$?
if [ $brc != 0 ]; then echo "vcan suite: build failed (cargo exit $brc)" >&2; exit $brc; fi

# Executables from the JSON messages (no jq needed: paths with quotes/backslashes unsupported).
: > "$ART/binaries.tsv"
n=0
while IFS= read -r line; do
  [[ $line == *'"reason":"compiler-artifact"'* ]] || continue
  # only the test targets (not the `rmc` binary cargo builds for vcan_drive_sim's CARGO_BIN_EXE_rmc)
  [[ $line == *'"kind":["test"]'* ]] || continue
  [[ $line =~ \"executable\":\"([^\"]+)\" ]] || continue
  exe=${BASH_REMATCH[1]}
  [[ $line =~ \"manifest_path\":\"([^\"]+)\" ]] || continue
  dir=$(dirname "${BASH_REMATCH[1]}")
  name=$(basename "$exe"); name=${name%-*}
  [[ $line =~ \"target\":\{[^}]*\"name\":\"([^\"]+)\" ]] && name=${BASH_REMATCH[1]}
  # The guest replaces /tmp, /run and /var/tmp with empty tmpfs: stage such binaries under $ROOT.
  case $exe in "$ROOT"/*) ;; /tmp/*|/run/*|/var/tmp/*)
    mkdir -p "$ART/bin" && cp "$exe" "$ART/bin/" && exe=$ART/bin/$(basename "$exe") || exit 125 ;;
  esac
  printf '%s\t%s\t%s\n' "$name" "$dir" "$exe" >> "$ART/binaries.tsv"
  n=$((n + 1))
done < "$ART/cargo-build.json"
if [ $n = 0 ]; then
  echo "vcan suite: no vcan_* test binaries found for packages: ${VCAN_SUITE_PACKAGES:-rmc-can rmc-cli}" >&2
  exit 101
fi
t1=$(now)
echo "vcan suite: built $n test binaries in $(secs "$t0" "$t1")s; starting the vcan environment"

# ---- 2. run -------------------------------------------------------------------------------
if [ -t 1 ]; then color=--color=always; else color=--color=never; fi
VCAN_VM_LOG=$ART/console.log VCAN_VM_TIMEOUT=${VCAN_VM_TIMEOUT:-900} \
  "$HERE/run-in-vm.sh" bash "$HERE/guest-run.sh" "$ART" "$ART/binaries.tsv" "$color" "$@" 2>&1 \
  | tee "$ART/output.log"
vrc=${PIPESTATUS[0]}
t2=$(now)

# ---- 3. summary ---------------------------------------------------------------------------
echo
echo "vcan suite summary ($(secs "$t1" "$t2")s in the vcan environment, $(secs "$t0" "$t2")s total):"
if [ "$vrc" != 0 ]; then
  echo "vcan suite: HARNESS FAILURE: run-in-vm.sh exited $vrc (see messages above; console log: $ART/console.log)"
  exit 125
fi
declare -A rc_of=()
[ -f "$ART/results.tsv" ] && while IFS=$'\t' read -r name rc; do rc_of[$name]=$rc; done < "$ART/results.tsv"
failed_bins=0
while IFS=$'\t' read -r name _ _; do
  rc=${rc_of[$name]:-}
  if [ -z "$rc" ]; then echo "    $name ... FAILED (did not run)"; failed_bins=$((failed_bins + 1))
  elif [ "$rc" = 0 ]; then echo "    $name ... ok"
  else echo "    $name ... FAILED (exit $rc)"; failed_bins=$((failed_bins + 1)); fi
done < "$ART/binaries.tsv"
# Sum the binaries' own "test result:" lines.
read -r passed failed ignored filtered < <(sed 's/\x1b\[[0-9;]*m//g; s/\x1b(B//g' "$ART/output.log" | awk '
  /^test result: / { for (i = 1; i <= NF; i++) { v = $(i - 1) + 0
      if ($i ~ /^passed;/) p += v; if ($i ~ /^failed;/) f += v; if ($i ~ /^ignored;/) g += v
      if ($i == "filtered") o += v } }
  END { printf "%d %d %d %d\n", p, f, g, o }')
if [ "$failed_bins" = 0 ] && [ "$failed" = 0 ] && [ "$passed" -gt 0 ]; then status=ok; else status=FAILED; fi
# Checks that could not run: a test that skipped its main check is not counted as passed.
skipped_checks=0 skipped_tests=0
if [ -s "$ART/skipped.tsv" ]; then
  declare -A skipped_test=()
  while IFS=$'\t' read -r test check reason; do
    echo "    $test: $check ... SKIPPED ($reason)"
    skipped_checks=$((skipped_checks + 1))
    skipped_test[$test]=1
  done < "$ART/skipped.tsv"
  skipped_tests=${#skipped_test[@]}
fi
passed=$((passed - skipped_tests))
echo "test result: $status. $passed passed; $failed failed; $skipped_tests skipped ($skipped_checks checks); $ignored ignored; 0 measured; $filtered filtered out; $n binaries; finished in $(secs "$t1" "$t2")s"
echo "vcan suite: bus log $ART/candump.log, output $ART/output.log"
if [ "$status" = ok ]; then exit 0; fi
[ "$passed" -gt 0 ] || [ "$failed" -gt 0 ] || echo "vcan suite: no test ran (filter matched nothing, or the vcan tests are not #[ignore]d?)"
exit 101
