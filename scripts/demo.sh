#!/usr/bin/env bash
# The main job, on a fresh machine: installs what is missing, builds, then turns three
# descriptions (an overtake, a merge, a yield at an intersection) into codes with the offline
# interpreter, builds a road from each map code, drives the vehicles with the codes-only
# baseline and draws each scene as a PNG and an animated GIF. Then it converts the real WOMD
# record of ../shared/fixtures (when present) and draws it too. Outputs: out/demo/ (or $1).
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
  "$BIN/render" --codes "$OUT/$name.codes.txt" --procedural --output "$OUT/$name.png"
  "$BIN/render" --codes "$OUT/$name.codes.txt" --procedural --output "$OUT/$name.gif" --width 600 > /dev/null
}

describe overtake "The ego drives in the middle lane of a three-lane road. A red car behind it overtakes it and ends up in front of it."
describe merge "On a highway with two lanes in our direction the ego drives in the right lane. A truck in the left lane ahead of the ego merges into the ego's lane in front of it."
describe yield "The ego goes straight through a four-way intersection 20 m ahead. A car on the crossing road from the right stops and yields to the ego."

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
