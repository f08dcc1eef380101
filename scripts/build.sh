#!/usr/bin/env bash
# Installs what is missing and builds Release into build/ (used by demo.sh and test.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${ITRAJ_BUILD_DIR:-$(pwd)/build}
bash scripts/install-deps.sh
GEN=()
if command -v ninja >/dev/null 2>&1; then GEN=(-G Ninja); fi
if [ ! -f "$BUILD/CMakeCache.txt" ]; then
  cmake -S . -B "$BUILD" "${GEN[@]}" -DCMAKE_BUILD_TYPE=Release ${ITRAJ_CMAKE_ARGS:-}
else
  cmake -S . -B "$BUILD" ${ITRAJ_CMAKE_ARGS:-} >/dev/null
fi
cmake --build "$BUILD" -j "${ITRAJ_JOBS:-$(nproc)}"
