#!/usr/bin/env bash
# Psi per window before and after a change, in one run: the same driver
# (bench/psi_before_after/psi_driver.cc) is built against an older commit's sources and against this
# tree's, then both are timed on the same shards, alternating, ROUNDS times. Prints each build's
# median CPU time per window (with its range), the ratio of the medians, the per-round ratios, and
# how many code rows differ between the two builds.
#
#   bench/bench_psi_before_after.sh [--before COMMIT] [--rounds N] [--reps N] SHARD.h5 [SHARD.h5 ...]
#
# COMMIT defaults to ba1a5c6, the last commit before Psi's lane index (issue 15). Builds go to
# build-psi/ (torch-free, Release). Shards: `preprocess` the WOMD fixture, and
# `bench_codes_metrics --write-town FILE.h5` for the synthetic town (docs/performance.md).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
before=ba1a5c6 rounds=7 reps=40
shards=()
while (($#)); do
  case "$1" in
    --before) before="$2"; shift 2 ;;
    --rounds) rounds="$2"; shift 2 ;;
    --reps) reps="$2"; shift 2 ;;
    -h|--help) sed -n '2,13p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "bench_psi_before_after: unknown option '$1' (see --help)" >&2; exit 2 ;;
    *) shards+=("$1"); shift ;;
  esac
done
((${#shards[@]})) || { echo "bench_psi_before_after: give at least one shard (see --help)" >&2; exit 2; }
for s in "${shards[@]}"; do [[ -f "$s" ]] || { echo "bench_psi_before_after: no such shard: $s" >&2; exit 2; }; done
commit="$(git -C "$root" rev-parse --verify "$before^{commit}")" ||
  { echo "bench_psi_before_after: '$before' is not a commit of $root" >&2; exit 2; }

out="$root/build-psi"
mkdir -p "$out"
src_before="$out/src-${commit:0:12}"
if [[ ! -f "$src_before/CMakeLists.txt" ]]; then
  rm -rf "$src_before"; mkdir -p "$src_before"
  git -C "$root" archive "$commit" | tar -x -C "$src_before"
fi
build() {  # build NAME SOURCE_TREE
  cmake -S "$root/bench/psi_before_after" -B "$out/$1" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DITRAJ_SOURCE="$2" >"$out/$1.configure.log" 2>&1 ||
    { echo "bench_psi_before_after: configuring $1 failed, see $out/$1.configure.log" >&2; exit 1; }
  cmake --build "$out/$1" --target psi_driver >"$out/$1.build.log" 2>&1 ||
    { echo "bench_psi_before_after: building $1 failed, see $out/$1.build.log" >&2; exit 1; }
}
echo "building the driver against ${commit:0:12} (before) and this tree (after) in $out ..." >&2
build before "$src_before"
build after "$root"

median_range() { sort -g | awk '{v[NR]=$1} END {m=(NR%2)?v[(NR+1)/2]:(v[NR/2]+v[NR/2+1])/2; printf "%.1f us (%.1f-%.1f)", m, v[1], v[NR]}'; }
median() { sort -g | awk '{v[NR]=$1} END {print (NR%2)?v[(NR+1)/2]:(v[NR/2]+v[NR/2+1])/2}'; }
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), load average $(cut -d' ' -f1-3 /proc/loadavg)"
for s in "${shards[@]}"; do
  b=() a=() ratios=()
  for ((r = 0; r < rounds; r++)); do
    if ((r % 2)); then order=(after before); else order=(before after); fi
    for w in "${order[@]}"; do
      line="$("$out/$w/psi_driver" "$s" "$reps" "$out/$w.codes.txt")"
      if [[ $w == before ]]; then b+=("${line%% *}"); else a+=("${line%% *}"); fi
    done
    ratios+=("$(awk -v x="${b[-1]}" -v y="${a[-1]}" 'BEGIN {printf "%.2f", x / y}')")
  done
  mb="$(printf '%s\n' "${b[@]}" | median)" ma="$(printf '%s\n' "${a[@]}" | median)"
  rows="$(wc -l <"$out/after.codes.txt")"
  differ="$(diff <(sort "$out/before.codes.txt") <(sort "$out/after.codes.txt") | grep -c '^>' || true)"
  echo "$(basename "$s"): Psi per window (CPU time, median of $rounds rounds of $reps passes):"
  echo "  before ${commit:0:12}: $(printf '%s\n' "${b[@]}" | median_range)"
  echo "  after  (this tree):  $(printf '%s\n' "${a[@]}" | median_range)"
  echo "  before / after: $(awk -v x="$mb" -v y="$ma" 'BEGIN {printf "%.2f", x / y}')x (per round: ${ratios[*]})"
  echo "  code rows that differ: $differ of $rows"
done
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
