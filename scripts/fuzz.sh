#!/usr/bin/env bash
# Builds the libFuzzer targets with clang into build-fuzz/ and fuzzes NAME for SECONDS (default
# 600; `all`: each target SECONDS in turn):
#   womd        the WOMD TFRecord reader and the Scenario -> Scene conversion, from a seed corpus
#               cut out of ../shared/fixtures/womd/motion_data_one_scenario.tfrecord;
#   codes       the strict parsers of the codes (the prompt's answer format and JSON), from two
#               well-formed answers;
#   shard       the shard reader (io/shard.h), from shards written by ShardWriter;
#   sumo        the SUMO net and FCD readers (and the lane-change, SSM, vType and TLS-states
#               files), from tests/data/sumo; sumo_net and sumo_fcd are other names for it;
#   gpkg        the GeoPackage geometry / WKB parser, from the blobs of the tests' synthetic
#               nuPlan map;
#   config      the YAML training-config loader and --set overrides, from configs/*.yaml;
#   checkpoint  the checkpoint loader (state.json, config.yaml, then the decoder from the shipped
#               weights), from data/models/default; needs LibTorch and builds its own directory
#               (ITRAJ_FUZZ_TORCH_BUILD_DIR, default build-fuzz-torch) with -DITRAJ_WITH_TORCH=ON.
#   scripts/fuzz.sh [NAME] [SECONDS]     (default: all 600; the old order SECONDS NAME works too)
# Environment: ITRAJ_FUZZ_BUILD_DIR (default build-fuzz), ITRAJ_JOBS (build parallelism, default 2).
# Each target's corpus grows in $BUILD/fuzz-work[-NAME]/corpus across runs (womd: fuzz-work/);
# crashes land in its artifacts/; libFuzzer's log is its fuzz-0.log. docs/fuzzing.md records runs.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
WHICH=all
SECS=600
for a in "$@"; do
  if [[ "$a" =~ ^[0-9]+$ ]]; then SECS=$a; else WHICH=$a; fi
done
case "$WHICH" in sumo_net|sumo_fcd) WHICH=sumo ;; esac
case "$WHICH" in womd|codes|shard|sumo|gpkg|config|checkpoint|all) ;;
  *) echo "fuzz.sh: target must be womd, codes, shard, sumo (sumo_net, sumo_fcd), gpkg, config, checkpoint or all; found '$WHICH'" >&2
     exit 1 ;;
esac
BUILD=${ITRAJ_FUZZ_BUILD_DIR:-$ROOT/build-fuzz}
TBUILD=${ITRAJ_FUZZ_TORCH_BUILD_DIR:-$ROOT/build-fuzz-torch}
JOBS=${ITRAJ_JOBS:-2}
FIXTURE=$ROOT/../shared/fixtures/womd/motion_data_one_scenario.tfrecord

command -v clang++ >/dev/null || { echo "fuzz.sh: clang++ not found (scripts/install-deps.sh installs it)" >&2; exit 1; }
GEN=()
if command -v ninja >/dev/null 2>&1; then GEN=(-G Ninja); fi
# configure DIR TORCH: a clang fuzz build (tests, apps and bench off).
configure() {
  CC=clang CXX=clang++ cmake -S . -B "$1" "${GEN[@]}" -DCMAKE_BUILD_TYPE=Release \
    -DITRAJ_FUZZ=ON -DITRAJ_WITH_TORCH="$2" -DITRAJ_BUILD_TESTS=OFF -DITRAJ_BUILD_APPS=OFF \
    -DITRAJ_BUILD_BENCH=OFF >/dev/null
}
wants() { [ "$WHICH" = all ] || [ "$WHICH" = "$1" ]; }

if [ "$WHICH" != checkpoint ]; then
  configure "$BUILD" OFF
  targets=()
  wants womd && targets+=(womd_tfrecord_fuzz make_womd_seeds)
  wants codes && targets+=(codes_parse_fuzz)
  wants shard && targets+=(shard_reader_fuzz make_fuzz_seeds)
  wants sumo && targets+=(sumo_fuzz)
  wants gpkg && targets+=(gpkg_geometry_fuzz make_fuzz_seeds)
  wants config && targets+=(train_config_fuzz make_fuzz_seeds)
  cmake --build "$BUILD" -j "$JOBS" --target "${targets[@]}"
fi
if wants checkpoint; then
  configure "$TBUILD" ON
  cmake --build "$TBUILD" -j "$JOBS" --target checkpoint_fuzz
fi

# fuzz NAME BINARY DIR MAX_LEN [FLAG...]: runs one target from DIR/seeds into DIR/corpus; sets $last.
fuzz() {
  local name=$1 bin=$2 dir=$3 max_len=$4
  shift 4
  cd "$dir"
  echo "fuzz.sh: fuzzing $name for ${SECS}s; log: $dir/fuzz-0.log"
  set +e
  "$bin" corpus seeds -jobs=1 -max_total_time="$SECS" -max_len="$max_len" \
    -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$dir/artifacts/" "$@"
  last=$?
  set -e
  local crashes
  crashes=$(find "$dir/artifacts" -type f | wc -l)
  echo "fuzz.sh: $name: libFuzzer exit status $last; $crashes artifact(s) in $dir/artifacts; corpus: $(ls corpus | wc -l) inputs"
  cd "$ROOT"
}
# workdir DIR: creates DIR/{seeds,corpus,artifacts}.
workdir() { mkdir -p "$1/seeds" "$1/corpus" "$1/artifacts"; }
# route_seed OUT BYTE FILE: FILE with a route byte (decimal BYTE) in front.
route_seed() { { printf "\\$(printf '%03o' "$2")"; cat "$3"; } > "$1"; }
SEEDS="env ASAN_OPTIONS=detect_leaks=0 $BUILD/bin/make_fuzz_seeds"

rc=0
keep() { [ "$rc" -ne 0 ] || rc=$last; }
if wants womd; then
  WORK=$BUILD/fuzz-work
  workdir "$WORK"
  if [ -f "$FIXTURE" ]; then
    ASAN_OPTIONS=detect_leaks=0 "$BUILD/bin/make_womd_seeds" "$FIXTURE" "$WORK/seeds"
  else
    echo "fuzz.sh: $FIXTURE is absent: fuzzing from an empty corpus" >&2
  fi
  fuzz "the WOMD reader" "$BUILD/bin/womd_tfrecord_fuzz" "$WORK" 65536
  keep
fi
if wants codes; then
  CW=$BUILD/fuzz-work-codes
  workdir "$CW"
  printf "Vehicle Code:\n- 'V1': [-1, 0, 0, 4, 4, 4, 4, 4, 4, 1]\n- 'V2': [0, 1, 0, 4, 4, 4, 3, 2, 0, 0]\nMap Code:\n- 'Map': [2, 2, 1, 1, 1, 1]\nInteraction Code:\n- 'I1': [0, 0, 0, 0, 0] | [0, 0, 0, 0, 0]\n- 'I2': [1, 1, 1, 0, 0] | [0, 0, 0, 0, 0]\n" > "$CW/seeds/answer.txt"
  printf '{"map_code": [2, 2, 0, 0, -1, 1], "vehicle_codes": [[-1, 0, 0, 4, 4, 4, 4, 4, 4, 1]], "interaction_codes": [[0, 0, 0, 0, 0, 0, 0, 0, 0, 0]]}\n' > "$CW/seeds/answer.json"
  fuzz "the codes parsers" "$BUILD/bin/codes_parse_fuzz" "$CW" 8192
  keep
fi
if wants shard; then
  W=$BUILD/fuzz-work-shard
  workdir "$W"
  $SEEDS shard "$W/seeds"
  # Leaks inside libhdf5 are HDF5's (fuzz/hdf5.lsan.supp). HDF5 mallocs sizes read from the file
  # and handles NULL, as glibc's malloc gives for an absurd size; ASan would abort instead
  # (allocation-size-too-big). C++ new in the project's code still aborts on such a size.
  export LSAN_OPTIONS=suppressions=$ROOT/fuzz/hdf5.lsan.supp ASAN_OPTIONS=allocator_may_return_null=1
  # libhdf5 can spin on, or overrun a buffer reading, a damaged global heap (docs/fuzzing.md):
  # -fork=1 keeps fuzzing past such a timeout or crash instead of ending the run on the first.
  # Every one is still written to artifacts/, and each must be looked at: one whose stack has a
  # frame of the project's code is a finding to fix.
  fuzz "the shard reader" "$BUILD/bin/shard_reader_fuzz" "$W" 393216 -fork=1 -ignore_timeouts=1 -ignore_crashes=1
  keep
  unset LSAN_OPTIONS ASAN_OPTIONS
fi
if wants sumo; then
  W=$BUILD/fuzz-work-sumo
  workdir "$W"
  D=$ROOT/tests/data/sumo
  route_seed "$W/seeds/net" 0 "$D/tiny.net.xml"
  route_seed "$W/seeds/fcd" 1 "$D/tiny.fcd.xml"
  route_seed "$W/seeds/fcd-segments" 2 "$D/tiny.fcd.xml"
  route_seed "$W/seeds/lanechanges" 3 "$D/tiny.lc.xml"
  route_seed "$W/seeds/ssm" 4 "$D/tiny.ssm.xml"
  route_seed "$W/seeds/vtypes" 5 "$D/tiny.rou.xml"
  gzip -c "$D/tiny.fcd.xml" > "$W/seeds/fcd.gz.tmp"
  route_seed "$W/seeds/fcd-gzip" 1 "$W/seeds/fcd.gz.tmp"
  rm -f "$W/seeds/fcd.gz.tmp"
  fuzz "the SUMO readers" "$BUILD/bin/sumo_fuzz" "$W" 65536
  keep
fi
if wants gpkg; then
  W=$BUILD/fuzz-work-gpkg
  workdir "$W"
  $SEEDS gpkg "$W/seeds"
  fuzz "the GeoPackage geometry parser" "$BUILD/bin/gpkg_geometry_fuzz" "$W" 4096
  keep
fi
if wants config; then
  W=$BUILD/fuzz-work-config
  workdir "$W"
  $SEEDS config "$W/seeds"
  for f in "$ROOT"/configs/*.yaml; do route_seed "$W/seeds/$(basename "$f")" 0 "$f"; done
  fuzz "the config loader" "$BUILD/bin/train_config_fuzz" "$W" 16384
  keep
fi
if wants checkpoint; then
  W=$TBUILD/fuzz-work-checkpoint
  workdir "$W"
  M=$ROOT/data/models/default
  route_seed "$W/seeds/state-meta" 0 "$M/state.json"
  route_seed "$W/seeds/state-load" 1 "$M/state.json"
  export ITRAJ_FUZZ_MODEL_DIR=$M
  fuzz "the checkpoint loader" "$TBUILD/bin/checkpoint_fuzz" "$W" 8192
  keep
fi
exit "$rc"
