#!/usr/bin/env bash
# SUMO corpus generation time per stage (network, routes, simulation, conversion) and the
# conversion's windows/s, from a corpus made by scripts/make-sumo-corpus.sh (which times every
# stage of every run into OUTDIR/corpus.json). With --make SCALE it first makes a fresh corpus.
#   bench/bench_sumo.sh [--make small|full] OUTDIR
set -euo pipefail
if [ "${1:-}" = "--help" ] || [ $# -lt 1 ]; then
  echo "usage: bench/bench_sumo.sh [--make small|full] OUTDIR"; exit 0
fi
if [ "$1" = "--make" ]; then
  scale=$2; out=$3
  bash "$(dirname "$0")/../scripts/make-sumo-corpus.sh" --scale "$scale" "$out" > /dev/null
else
  out=$1
fi
python3 - "$out/corpus.json" <<'PY'
import json, sys
c = json.load(open(sys.argv[1]))
st = c["stage_seconds_summed_over_jobs"]
wins = sum(r["conversion"].get("windows", 0) for r in c["runs"] if "conversion" in r)
conv = sum(r["conversion"]["seconds"]["total"] for r in c["runs"] if "conversion" in r)
states = sum(r["conversion"]["run"]["vehicle_states"] for r in c["runs"] if "conversion" in r)
print(f"corpus {sys.argv[1]}: scale {c['scale']}, {len(c['runs'])} runs, {c['jobs']} jobs, {wins} windows")
print(f"wall: {c['wall_seconds']['total']:.1f} s (networks {c['wall_seconds']['networks']:.1f} s, runs {c['wall_seconds']['runs']:.1f} s)")
print("stage seconds summed over jobs: " + ", ".join(f"{k} {v:.1f}" for k, v in st.items()))
print(f"conversion (sumo-corpus: read + choose/cut + write): {wins / conv:.0f} windows/s, {states / conv / 1e6:.2f} M vehicle states/s")
PY
