#!/usr/bin/env bash
# Evaluates every row of Table 1 (docs/results.md) on the same windows with the same protocol and
# writes one metrics JSON per row and variant into OUT (default docs/results/table1):
#   baseline                 the codes-only baseline (no learning)
#   lctgen_like, no_interaction, full, full_no_reldist, full_rel01
#                            runs/table1-{lct,noint,full,norel,rel01} (scripts/train-table1.sh)
#   default                  the shipped model, data/models/default (configs/sumo.yaml, 1000 steps)
#   full_plain, default_plain  the same two models with the paper's plain decoding (constrain=0)
# Every learned row decodes with code-consistent start segments (docs/model.md, "Generation")
# unless named _plain. Windows: (1) every K-th window of the SUMO test split in shard order
# (default K = 5: about 1,960 windows spread over all ten test runs; --every 1 = all 9,783) and
# (2) the windows of the WOMD fixture record (a domain-shift check: no model saw WOMD), each with
# the `paper` and the `reference` metric variants. Then prints the tables (scripts/table1.py).
# SUMO TRAFFIC IS SIMULATED, NOT RECORDED.
#
#   scripts/eval-table1.sh [--every K] [--out DIR] [--threads T] [--only ROW]
set -euo pipefail
cd "$(dirname "$0")/.."
K=5; OUT=docs/results/table1; T=2; ONLY=""
while [ $# -gt 0 ]; do
  case "$1" in
    --every) K=$2; shift 2 ;;
    --only) ONLY=$2; shift 2 ;;
    --out) OUT=$2; shift 2 ;;
    --threads) T=$2; shift 2 ;;
    -h|--help) sed -n '2,13p' "$0"; exit 0 ;;
    *) echo "eval-table1: unknown flag $1" >&2; exit 1 ;;
  esac
done
[ -x build/bin/evaluate ] || bash scripts/build.sh
mkdir -p "$OUT"
WOMD_TF=../shared/fixtures/womd/motion_data_one_scenario.tfrecord
WOMD=runs/womd-fixture
if [ -f "$WOMD_TF" ] && [ ! -d "$WOMD" ]; then
  build/bin/preprocess --source womd --input "$WOMD_TF" --output "$WOMD" --stride-s 1 > /dev/null
fi
rows=(baseline: lctgen_like:runs/table1-lct no_interaction:runs/table1-noint full:runs/table1-full
      full_no_reldist:runs/table1-norel full_rel01:runs/table1-rel01 full_plain:runs/table1-full default:data/models/default
      default_plain:data/models/default)
for row in "${rows[@]}"; do
  name=${row%%:*}; ckpt=${row#*:}
  [ -z "$ONLY" ] || [ "$ONLY" = "$name" ] || continue
  if [ -z "$ckpt" ]; then gen=(--generator baseline); else
    [ -e "$ckpt" ] || { echo "eval-table1: $ckpt missing: skipping row $name" >&2; continue; }
    gen=(--generator decoder --checkpoint "$ckpt")
    case "$name" in *_plain) gen+=(--param constrain=0) ;; esac
  fi
  for variant in paper reference; do
    build/bin/evaluate "${gen[@]}" --data data/sumo --split test --every "$K" --variant "$variant" \
      --threads "$T" --quiet --no-progress --output "$OUT/sumo-$name-$variant.json"
    if [ -d "$WOMD" ]; then
      build/bin/evaluate "${gen[@]}" --data "$WOMD" --variant "$variant" --threads 1 --quiet --no-progress \
        --output "$OUT/womd-$name-$variant.json"
    fi
  done
  echo "eval-table1: $name done"
done
/usr/bin/python3 scripts/table1.py "$OUT" --targets
