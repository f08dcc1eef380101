#!/usr/bin/env bash
# Installs what is missing, configures and builds Release into build/, runs every test through
# ctest, prints how many were skipped, and exits non-zero on any failure.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
BUILD=${ITRAJ_BUILD_DIR:-$ROOT/build}
JOBS=${ITRAJ_JOBS:-$(nproc)}

ITRAJ_BUILD_DIR="$BUILD" ITRAJ_JOBS="$JOBS" bash scripts/build.sh

export SUMO_HOME=${SUMO_HOME:-/usr/share/sumo}
export ITRAJ_PROGRESS=0
LOG="$BUILD/ctest.log"
set +e
(cd "$BUILD" && ctest --output-on-failure -j "$JOBS" --timeout 900 "$@") 2>&1 | tee "$LOG"
rc=${PIPESTATUS[0]}
set -e
skipped=$(grep -c "\*\*\*Skipped" "$LOG" || true)
echo "test.sh: ctest exit status $rc; $skipped test(s) skipped"
if [ "$skipped" -gt 0 ]; then
  grep "\*\*\*Skipped" "$LOG" | sed 's/^/  skipped: /'
fi
exit "$rc"
