#!/usr/bin/env bash
# Data-parallel training on this machine: starts N ranks of `train` with the variables torchrun
# sets (docs/distributed.md), waits for them, and when one fails stops the others and exits
# with the first failing status.
#
#   scripts/train-distributed.sh N CONFIG [train args...]
#   e.g. scripts/train-distributed.sh 2 sumo --run-dir runs/sumo-dp2
#
# Each rank gets MASTER_ADDR (default 127.0.0.1), MASTER_PORT (default: a free port found now),
# WORLD_SIZE=N, RANK=LOCAL_RANK=r, and OMP_NUM_THREADS = ITRAJ_THREADS_PER_RANK (default
# max(1, cores / N)), which is also passed as --threads unless the arguments name --threads.
# Output lines are prefixed with "[rank r]". Ctrl-C reaches every rank (each writes a checkpoint
# at the same step; continue with the same command plus --resume).
# ITRAJ_TRAIN_BIN overrides the binary (default build/bin/train).
set -uo pipefail
if [ $# -lt 2 ] || ! [[ "$1" =~ ^[0-9]+$ ]] || [ "$1" -lt 1 ]; then
  echo "usage: $0 N CONFIG [train args...]   (N: number of ranks, a whole number >= 1; found '${1:-}')" >&2
  exit 1
fi
N=$1
CONFIG=$2
shift 2
cd "$(dirname "$0")/.."
BIN=${ITRAJ_TRAIN_BIN:-build/bin/train}
if [ ! -x "$BIN" ]; then
  echo "$0: $BIN is not built (scripts/build.sh, or set ITRAJ_TRAIN_BIN)" >&2
  exit 1
fi
export MASTER_ADDR=${MASTER_ADDR:-127.0.0.1}
if [ -z "${MASTER_PORT:-}" ]; then
  MASTER_PORT=$(/usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
fi
export MASTER_PORT
CORES=$(nproc)
THREADS=${ITRAJ_THREADS_PER_RANK:-$(( CORES / N > 0 ? CORES / N : 1 ))}
export OMP_NUM_THREADS=$THREADS
EXTRA=()
case " $* " in
  *" --threads "*|*" --threads="*) ;;
  *) EXTRA=(--threads "$THREADS") ;;
esac

echo "train-distributed: $N rank(s) on $MASTER_ADDR:$MASTER_PORT, $THREADS thread(s) each: $BIN --config $CONFIG $*" >&2
PIDS=()
for (( r = 0; r < N; ++r )); do
  RANK=$r LOCAL_RANK=$r WORLD_SIZE=$N "$BIN" --config "$CONFIG" "$@" "${EXTRA[@]}" \
    > >(sed -u "s/^/[rank $r] /") 2> >(sed -u "s/^/[rank $r] /" >&2) &
  PIDS+=($!)
done

stop_all() {  # $1: signal
  for p in "${PIDS[@]}"; do kill -"$1" "$p" 2>/dev/null; done
}
trap 'stop_all INT' INT
trap 'stop_all TERM' TERM

STATUS=0
REMAINING=("${PIDS[@]}")
KILLER=""
while [ ${#REMAINING[@]} -gt 0 ]; do
  DONE=""
  wait -n -p DONE "${REMAINING[@]}"
  rc=$?
  if [ -z "$DONE" ]; then continue; fi  # a trapped signal interrupted wait
  NEXT=()
  for p in "${REMAINING[@]}"; do [ "$p" != "$DONE" ] && NEXT+=("$p"); done
  REMAINING=("${NEXT[@]}")
  if [ "$rc" -ne 0 ] && [ "$STATUS" -eq 0 ]; then
    STATUS=$rc
    FAILED="?"
    for (( r = 0; r < N; ++r )); do [ "${PIDS[$r]}" = "$DONE" ] && FAILED=$r; done
    echo "train-distributed: rank $FAILED (pid $DONE) exited with status $rc; stopping the other ranks" >&2
    stop_all TERM
    ( sleep 10; for p in "${PIDS[@]}"; do kill -KILL "$p" 2>/dev/null; done ) &
    KILLER=$!
  fi
done
[ -n "$KILLER" ] && kill "$KILLER" 2>/dev/null
sleep 0.2  # let the output prefixers drain
exit "$STATUS"
