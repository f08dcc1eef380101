#!/usr/bin/env bash
# Installs what is missing, configures and builds Release into build/, runs every test through
# ctest, prints how many were skipped, and exits non-zero on any failure.
#
#   scripts/test.sh [--sanitize] [ctest arguments ...]
#
# --sanitize: the same suite built with AddressSanitizer + UndefinedBehaviorSanitizer
# (-DITRAJ_SANITIZE=ON, -fno-sanitize-recover) into build-asan/ (ITRAJ_SANITIZE_BUILD_DIR), run
# with leak detection on. Every process writes its reports to build-asan/sanitizer/ (log_path), so
# a report from a child process whose exit status a test ignores is caught too: any report fails
# the run, and the reports are printed. docs/sanitizers.md has its wall time and findings.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
SANITIZE=0
ARGS=()
for a in "$@"; do
  if [ "$a" = "--sanitize" ]; then SANITIZE=1; else ARGS+=("$a"); fi
done
if [ "$SANITIZE" = 1 ]; then
  BUILD=${ITRAJ_SANITIZE_BUILD_DIR:-$ROOT/build-asan}
  export ITRAJ_CMAKE_ARGS="-DITRAJ_SANITIZE=ON ${ITRAJ_CMAKE_ARGS:-}"
else
  BUILD=${ITRAJ_BUILD_DIR:-$ROOT/build}
fi
JOBS=${ITRAJ_JOBS:-$(nproc)}
T0=$(date +%s)

ITRAJ_BUILD_DIR="$BUILD" ITRAJ_JOBS="$JOBS" bash scripts/build.sh

export SUMO_HOME=${SUMO_HOME:-/usr/share/sumo}
export ITRAJ_PROGRESS=0
REPORTS="$BUILD/sanitizer"
if [ "$SANITIZE" = 1 ]; then
  rm -rf "$REPORTS"
  mkdir -p "$REPORTS"
  export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:abort_on_error=0:detect_stack_use_after_return=1:strict_string_checks=1:check_initialization_order=1:log_path=$REPORTS/asan:${ASAN_OPTIONS:-}"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:log_path=$REPORTS/ubsan:${UBSAN_OPTIONS:-}"
  export LSAN_OPTIONS="suppressions=$ROOT/scripts/sanitizer/lsan.supp:print_suppressions=0:${LSAN_OPTIONS:-}"
  # The sanitized tests run several times slower; give each one more time.
  TIMEOUT=2700
else
  TIMEOUT=900
fi
LOG="$BUILD/ctest.log"
set +e
(cd "$BUILD" && ctest --output-on-failure -j "$JOBS" --timeout "$TIMEOUT" ${ARGS[@]+"${ARGS[@]}"}) 2>&1 | tee "$LOG"
rc=${PIPESTATUS[0]}
set -e
skipped=$(grep -c "\*\*\*Skipped" "$LOG" || true)
echo "test.sh: ctest exit status $rc; $skipped test(s) skipped"
if [ "$skipped" -gt 0 ]; then
  grep "\*\*\*Skipped" "$LOG" | sed 's/^/  skipped: /'
fi
if [ "$SANITIZE" = 1 ]; then
  # A report that only says an allocation failed is the documented libhdf5 behaviour on a damaged
  # file (tests/io/shard_fuzz_inputs_test.cc, HugeMetadataSizeIsAnError: libhdf5 mallocs 72 PB,
  # gets NULL and fails to open the file, which the test expects): listed, not a finding.
  for f in "$REPORTS"/*; do
    [ -f "$f" ] || continue
    if ! grep -qvE '^(==[0-9]+==WARNING: AddressSanitizer failed to allocate 0x[0-9a-f]+ bytes)?$' "$f"; then
      echo "test.sh: expected allocation failure (libhdf5 on a damaged file), not a finding: $(cat "$f")"
      rm -f "$f"
    fi
  done
  reports=$(find "$REPORTS" -type f | wc -l)
  if [ "$reports" -gt 0 ]; then
    echo "test.sh: $reports sanitizer report(s) in $REPORTS:"
    for f in "$REPORTS"/*; do
      echo "---- $f"
      head -n 60 "$f"
    done
    [ "$rc" -ne 0 ] || rc=1
  else
    echo "test.sh: no sanitizer report (ASan, UBSan, LeakSanitizer)"
  fi
  echo "test.sh: sanitized build and run took $(( $(date +%s) - T0 )) s"
fi
exit "$rc"
