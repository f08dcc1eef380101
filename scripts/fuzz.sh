#!/usr/bin/env bash
# Builds the libFuzzer targets with clang into build-fuzz/ and fuzzes, for SECONDS each (default
# 600):
#   womd   the WOMD TFRecord reader and the Scenario -> Scene conversion, from a seed corpus cut
#          out of ../shared/fixtures/womd/motion_data_one_scenario.tfrecord;
#   codes  the strict parsers of the codes (the prompt's answer format and JSON), from two
#          well-formed answers.
#   scripts/fuzz.sh [SECONDS] [womd|codes|all]      (default: all)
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
WHICH=${2:-all}
case "$WHICH" in womd|codes|all) ;; *) echo "fuzz.sh: target must be womd, codes or all; found '$WHICH'" >&2; exit 1 ;; esac
cmake --build "$BUILD" -j "$JOBS" --target womd_tfrecord_fuzz make_womd_seeds codes_parse_fuzz

WORK=$BUILD/fuzz-work
mkdir -p "$WORK/seeds" "$WORK/corpus" "$WORK/artifacts"
if [ -f "$FIXTURE" ]; then
  ASAN_OPTIONS=detect_leaks=0 "$BUILD/bin/make_womd_seeds" "$FIXTURE" "$WORK/seeds"
else
  echo "fuzz.sh: $FIXTURE is absent: fuzzing from an empty corpus" >&2
fi

# fuzz NAME BINARY DIR MAX_LEN: runs one target from DIR/seeds into DIR/corpus; sets $last.
fuzz() {
  local name=$1 bin=$2 dir=$3 max_len=$4
  cd "$dir"
  echo "fuzz.sh: fuzzing $name for ${SECS}s; log: $dir/fuzz-0.log"
  set +e
  "$BUILD/bin/$bin" corpus seeds -jobs=1 -max_total_time="$SECS" -max_len="$max_len" \
    -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$dir/artifacts/"
  last=$?
  set -e
  local crashes
  crashes=$(find "$dir/artifacts" -type f | wc -l)
  echo "fuzz.sh: $name: libFuzzer exit status $last; $crashes artifact(s) in $dir/artifacts; corpus: $(ls corpus | wc -l) inputs"
  cd "$ROOT"
}

rc=0
if [ "$WHICH" != codes ]; then
  fuzz "the WOMD reader" womd_tfrecord_fuzz "$WORK" 65536
  rc=$last
fi
if [ "$WHICH" != womd ]; then
  CW=$BUILD/fuzz-work-codes
  mkdir -p "$CW/seeds" "$CW/corpus" "$CW/artifacts"
  printf "Vehicle Code:\n- 'V1': [-1, 0, 0, 4, 4, 4, 4, 4, 4, 1]\n- 'V2': [0, 1, 0, 4, 4, 4, 3, 2, 0, 0]\nMap Code:\n- 'Map': [2, 2, 1, 1, 1, 1]\nInteraction Code:\n- 'I1': [0, 0, 0, 0, 0] | [0, 0, 0, 0, 0]\n- 'I2': [1, 1, 1, 0, 0] | [0, 0, 0, 0, 0]\n" > "$CW/seeds/answer.txt"
  printf '{"map_code": [2, 2, 0, 0, -1, 1], "vehicle_codes": [[-1, 0, 0, 4, 4, 4, 4, 4, 4, 1]], "interaction_codes": [[0, 0, 0, 0, 0, 0, 0, 0, 0, 0]]}\n' > "$CW/seeds/answer.json"
  fuzz "the codes parsers" codes_parse_fuzz "$CW" 8192
  [ "$rc" -ne 0 ] || rc=$last
fi
exit "$rc"
