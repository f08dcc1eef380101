#!/usr/bin/env bash
# Trains the learned rows of Table 1 (docs/results.md) on the full SUMO corpus, all with the
# recipe of configs/sumo.yaml cut to a common budget (STEPS steps, default 500, warm-up 50, one
# intra-op thread per run), two runs at a time (one per core):
#   runs/table1-full     model.variant=full
#   runs/table1-norel    model.variant=full, loss.relative_distance=0 (no Eq. 9 term)
#   runs/table1-noint    model.variant=no_interaction
#   runs/table1-lct      model.variant=lctgen_like
#   runs/table1-rel01    model.variant=full, loss.relative_distance=0.1 (the term at a tenth)
# Each run resumes when its directory already has checkpoints. Then evaluate them with
# scripts/eval-table1.sh. SUMO TRAFFIC IS SIMULATED, NOT RECORDED.
#
#   scripts/train-table1.sh [--steps N] [--only NAME]
set -euo pipefail
cd "$(dirname "$0")/.."
STEPS=500
ONLY=""
while [ $# -gt 0 ]; do
  case "$1" in
    --steps) STEPS=$2; shift 2 ;;
    --only) ONLY=$2; shift 2 ;;
    -h|--help) sed -n '2,13p' "$0"; exit 0 ;;
    *) echo "train-table1: unknown flag $1" >&2; exit 1 ;;
  esac
done
[ -x build/bin/train ] || bash scripts/build.sh
[ -f data/sumo/corpus.json ] || bash scripts/make-sumo-corpus.sh --scale full data/sumo
export ITRAJ_COMMIT=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)
COMMON=(--set train.max_steps="$STEPS" --set train.warmup_steps=50 --set train.val_every=250
        --set train.checkpoint_every=250 --threads 1)
run() {  # NAME SETS...
  local name=$1; shift
  [ -z "$ONLY" ] || [ "$ONLY" = "$name" ] || return 0
  local dir=runs/table1-$name
  if [ -n "$(ls -d "$dir"/ckpt-* 2>/dev/null)" ]; then
    build/bin/train --resume --run-dir "$dir" --threads 1 > "$dir.log" 2>&1
  else
    build/bin/train --config sumo --run-dir "$dir" "${COMMON[@]}" "$@" > "$dir.log" 2>&1
  fi
  echo "train-table1: $name finished: $(tail -1 "$dir.log")"
}
mkdir -p runs
( run full --set model.variant=full; run norel --set model.variant=full --set loss.relative_distance=0
  run rel01 --set model.variant=full --set loss.relative_distance=0.1 ) &
a=$!
( run noint --set model.variant=no_interaction; run lct --set model.variant=lctgen_like ) &
b=$!
wait $a; wait $b
