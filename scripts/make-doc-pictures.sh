#!/usr/bin/env bash
# Redraws the pictures of the README and docs/results.md that come from the shipped model
# (data/models/default; trained on SUMO traffic, which is simulated):
#   docs/images/demo_{overtake,merge,yield}.png       the demo's three descriptions, drawn by the model
#   docs/images/demo_{...}_baseline.png               the same codes drawn by the codes-only baseline
#   docs/images/recon_{real,model,overlay}.png        a SUMO test window, the model's rebuild of it
#                                                     from Psi's codes on its own map, and both
#                                                     (the real trajectories dashed)
# Deterministic: modes of the mixtures, interpreter seed 0.
#
#   scripts/make-doc-pictures.sh [--window SHARD:INDEX]
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${ITRAJ_BUILD_DIR:-build}/bin
WINDOW=""
while [ $# -gt 0 ]; do
  case "$1" in
    --window) WINDOW=$2; shift 2 ;;
    -h|--help) sed -n '2,13p' "$0"; exit 0 ;;
    *) echo "make-doc-pictures: unknown flag $1" >&2; exit 1 ;;
  esac
done
[ -x "$BIN/generate" ] || bash scripts/build.sh
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
while IFS=$'\t' read -r name text; do
  "$BIN/interpret" --text "$text" --format text > "$TMP/$name.txt"
  "$BIN/generate" --codes "$TMP/$name.txt" --output "$TMP/$name" > /dev/null
  cp "$TMP/$name/sample-0/scene.png" "docs/images/demo_$name.png"
  "$BIN/render" --codes "$TMP/$name.txt" --procedural --generator baseline \
    --output "docs/images/demo_${name}_baseline.png" > /dev/null
  echo "make-doc-pictures: $name: $(grep -o '"trajectory_type_agree": [0-9]*' "$TMP/$name/sample-0/consistency.json")"
done < <(/usr/bin/python3 -c 'import json, sys
for c in json.load(open(sys.argv[1]))["cases"]: print(c["name"] + "\t" + c["text"])' scripts/demo_descriptions.json)
if [ -z "$WINDOW" ]; then
  WINDOW="data/sumo/test/grid2_tls_3l-s1102-00000.h5:60"
fi
shard=${WINDOW%:*}; index=${WINDOW##*:}
if [ -f "$shard" ]; then
  "$BIN/generate" --input "$shard" --scene "$index" --output "$TMP/recon" > /dev/null
  cp "$TMP/recon/real.png" docs/images/recon_real.png
  cp "$TMP/recon/sample-0/scene.png" docs/images/recon_model.png
  cp "$TMP/recon/sample-0/overlay.png" docs/images/recon_overlay.png
  echo "make-doc-pictures: reconstruction of $shard scene $index"
else
  echo "make-doc-pictures: $shard missing (make it with scripts/make-sumo-corpus.sh --scale full data/sumo): no reconstruction" >&2
fi
