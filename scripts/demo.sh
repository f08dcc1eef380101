#!/usr/bin/env bash
# The main job, on a fresh machine: installs what is missing, builds, then
#   1. converts the real WOMD record in ../shared/fixtures into windows (HDF5 shards),
#   2. renders the first window as a PNG and an animated GIF,
#   3. prints the codes that Psi extracts from it (once the codes module is built).
# Outputs go to out/demo/ (or $1).
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${1:-out/demo}
bash scripts/build.sh
BIN=build/bin
FIXTURE=../shared/fixtures/womd/motion_data_one_scenario.tfrecord
mkdir -p "$OUT"
if [ -f "$FIXTURE" ]; then
  "$BIN/preprocess" --source womd --input "$FIXTURE" --output "$OUT/womd" --overwrite
  SHARD=$(ls "$OUT"/womd/*.h5 | head -1)
  "$BIN/render" --input "$SHARD" --scene 0 --output "$OUT/womd_scene0.png"
  "$BIN/render" --input "$SHARD" --scene 0 --output "$OUT/womd_scene0.gif"
  if [ -x "$BIN/codes" ]; then "$BIN/codes" --input "$SHARD" --scene 0 --format text; fi
  echo "demo: WOMD window rendered: $OUT/womd_scene0.png and $OUT/womd_scene0.gif"
else
  echo "demo: $FIXTURE is absent; skipping the WOMD part (bring your own WOMD files: see docs/datasets.md)"
fi
