#!/usr/bin/env bash
# The main job, on a fresh machine: installs what is missing, builds, then turns three
# descriptions (an overtake, a merge, a yield at an intersection) into codes with the offline
# interpreter, builds a road from each map code, drives the vehicles with the shipped learned
# model (data/models/default: trained on SUMO traffic, which is simulated) and writes each scene
# as a PNG, an animated GIF, scene.json (ScenarioNet's fields) and Psi's check against the codes;
# the codes-only baseline draws the same codes beside it (NAME.baseline.png). Then it converts the
# real WOMD record of ../shared/fixtures (when present) and draws it too. Outputs: out/demo/ (or $1).
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${1:-out/demo}
bash scripts/build.sh
BIN=${ITRAJ_BUILD_DIR:-build}/bin
mkdir -p "$OUT"

describe() {  # name, description
  local name=$1 text=$2
  echo
  echo "== $name: \"$text\""
  "$BIN/interpret" --text "$text" --format text | tee "$OUT/$name.codes.txt"
  "$BIN/generate" --codes "$OUT/$name.codes.txt" --output "$OUT/$name"
  cp "$OUT/$name/sample-0/scene.png" "$OUT/$name.png"
  cp "$OUT/$name/sample-0/scene.gif" "$OUT/$name.gif"
  "$BIN/render" --codes "$OUT/$name.codes.txt" --procedural --generator baseline \
    --output "$OUT/$name.baseline.png" > /dev/null
}

# The descriptions live in scripts/demo_descriptions.json (bench_interpret measures the same three).
while IFS=$'\t' read -r name text; do
  describe "$name" "$text" < /dev/null
done < <(python3 -c 'import json, sys
for c in json.load(open(sys.argv[1]))["cases"]: print(c["name"] + "\t" + c["text"])' scripts/demo_descriptions.json)

FIXTURE=../shared/fixtures/womd/motion_data_one_scenario.tfrecord
if [ -f "$FIXTURE" ]; then
  echo
  echo "== the real WOMD record in $FIXTURE"
  "$BIN/preprocess" --source womd --input "$FIXTURE" --output "$OUT/womd" --overwrite
  SHARD=$(ls "$OUT"/womd/*.h5 | head -1)
  "$BIN/render" --input "$SHARD" --scene 0 --output "$OUT/womd_scene0.png"
  "$BIN/codes" --input "$SHARD" --scene 0 --format text
fi

echo
echo "demo: pictures in $OUT/:"
ls -1 "$OUT"/*.png "$OUT"/*.gif | sed 's/^/  /'
