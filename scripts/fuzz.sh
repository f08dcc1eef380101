#!/usr/bin/env bash
# Builds the libFuzzer targets with clang into build-fuzz/ and fuzzes the WOMD TFRecord reader and
# the Scenario -> Scene conversion for SECONDS (default 600), starting from a seed corpus cut out
# of ../shared/fixtures/womd/motion_data_one_scenario.tfrecord.
#   scripts/fuzz.sh [SECONDS]
# Environment: ITRAJ_FUZZ_BUILD_DIR (default build-fuzz), ITRAJ_JOBS (build parallelism, default 2).
# The corpus grows in $BUILD/fuzz-work/corpus across runs; crashes land in $BUILD/fuzz-work/artifacts;
# libFuzzer's log is $BUILD/fuzz-work/fuzz-0.log. docs/fuzzing.md records past runs.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
SECS=${1:-600}
BUILD=${ITRAJ_FUZZ_BUILD_DIR:-$ROOT/build-fuzz}
JOBS=${ITRAJ_JOBS:-2}
FIXTURE=$ROOT/../shared/fixtures/womd/motion_data_one_scenario.tfrecord

command -v clang++ >/dev/null || { echo "fuzz.sh: clang++ not found (scripts/install-deps.sh installs it)" >&2; exit 1; }
GEN=()
if command -v ninja >/dev/null 2>&1; then GEN=(-G Ninja); fi
CC=clang CXX=clang++ cmake -S . -B "$BUILD" "${GEN[@]}" -DCMAKE_BUILD_TYPE=Release \
  -DITRAJ_FUZZ=ON -DITRAJ_WITH_TORCH=OFF -DITRAJ_BUILD_TESTS=OFF -DITRAJ_BUILD_APPS=OFF \
  -DITRAJ_BUILD_BENCH=OFF >/dev/null
cmake --build "$BUILD" -j "$JOBS" --target womd_tfrecord_fuzz make_womd_seeds

WORK=$BUILD/fuzz-work
mkdir -p "$WORK/seeds" "$WORK/corpus" "$WORK/artifacts"
if [ -f "$FIXTURE" ]; then
  ASAN_OPTIONS=detect_leaks=0 "$BUILD/bin/make_womd_seeds" "$FIXTURE" "$WORK/seeds"
else
  echo "fuzz.sh: $FIXTURE is absent: fuzzing from an empty corpus" >&2
fi

cd "$WORK"
echo "fuzz.sh: fuzzing for ${SECS}s; log: $WORK/fuzz-0.log"
set +e
"$BUILD/bin/womd_tfrecord_fuzz" corpus seeds -jobs=1 -max_total_time="$SECS" -max_len=65536 \
  -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$WORK/artifacts/"
rc=$?
set -e
crashes=$(find "$WORK/artifacts" -type f | wc -l)
echo "fuzz.sh: libFuzzer exit status $rc; $crashes artifact(s) in $WORK/artifacts; corpus: $(ls corpus | wc -l) inputs"
exit "$rc"
