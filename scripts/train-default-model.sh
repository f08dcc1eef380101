#!/usr/bin/env bash
# Reproduces the shipped default model, data/models/default/, from nothing:
#   1. installs what is missing and builds (scripts/build.sh);
#   2. makes the full SUMO corpus in data/sumo when it is missing (scripts/make-sumo-corpus.sh);
#   3. trains configs/sumo.yaml into runs/default-model (build/bin/train; resumes when the run
#      directory already holds checkpoints);
#   4. exports the best checkpoint (lowest validation mADE) into data/models/default: the weights,
#      the resolved config (with the code book), state.json (training metadata: corpus, steps,
#      wall time, validation figures, commit) and a model card README.md.
# SUMO TRAFFIC IS SIMULATED, NOT RECORDED: the model has never seen real driving.
#
#   scripts/train-default-model.sh [--run-dir DIR] [--set k=v ...]   (extra flags go to train)
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
RUN=runs/default-model
ARGS=()
while [ $# -gt 0 ]; do
  case "$1" in
    --run-dir) RUN=$2; shift 2 ;;
    -h|--help) sed -n '2,13p' "$0"; exit 0 ;;
    *) ARGS+=("$1"); shift ;;
  esac
done
bash scripts/build.sh
export SUMO_HOME=${SUMO_HOME:-/usr/share/sumo}
if [ ! -f data/sumo/corpus.json ]; then
  bash scripts/make-sumo-corpus.sh --scale full data/sumo
fi
export ITRAJ_COMMIT=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)
if [ -n "$(ls -d "$RUN"/ckpt-* 2>/dev/null)" ]; then
  build/bin/train --resume --run-dir "$RUN" "${ARGS[@]}"
else
  build/bin/train --config sumo --run-dir "$RUN" "${ARGS[@]}"
fi
bash scripts/export-model.sh "$RUN" data/models/default
