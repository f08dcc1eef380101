#!/usr/bin/env bash
# ctest: scripts/make-sumo-corpus.sh --scale small end to end (real SUMO runs), then checks the
# corpus: every split has windows in shards, no (network, seed) of test or val appears in train,
# every parameter is recorded, and the run stayed within the 2-minute budget of `small`.
# Usage: sumo_corpus_test.sh REPO SUMO_CORPUS_BINARY SCRATCH
set -euo pipefail
repo=$1; bin=$2; scratch=$3
if ! command -v sumo >/dev/null || ! command -v netgenerate >/dev/null; then
  echo "sumo / netgenerate not installed: skipped"; exit 77
fi
rm -rf "$scratch"; mkdir -p "$(dirname "$scratch")"
start=$(date +%s)
SUMO_CORPUS=$bin bash "$repo/scripts/make-sumo-corpus.sh" --scale small "$scratch" > "$scratch.log" 2>&1 || {
  tail -30 "$scratch.log"; exit 1; }
secs=$(( $(date +%s) - start ))
python3 - "$scratch" "$secs" <<'PY'
import glob, json, os, sys
d, secs = sys.argv[1], int(sys.argv[2])
c = json.load(open(os.path.join(d, "corpus.json")))
assert c["scale"] == "small", c["scale"]
assert "SUMO traffic is simulated" in c["note"]
for split in ("train", "val", "test"):
    shards = glob.glob(os.path.join(d, split, "*.h5"))
    assert shards, f"no shards in {split}"
    assert c["splits"][split]["windows"] > 0, f"{split}: no windows"
keys = {s: {(r["net"], r["seed"]) for r in c["runs"] if r["split"] == s} for s in ("train", "val", "test")}
assert not (keys["test"] & keys["train"]), "a (network, seed) of test is in train"
assert not (keys["val"] & keys["train"]), "a (network, seed) of val is in train"
for r in c["runs"]:
    for k in ("seed", "insertion_density", "end_s", "lanechange_duration_s", "truck_share"):
        assert k in r, f"run {r.get('run')}: parameter {k} not recorded"
print(f"small corpus: {sum(c['splits'][s]['windows'] for s in c['splits'])} windows in {secs} s")
assert secs <= 240, f"small corpus took {secs} s (budget: 2 min on an idle machine; 4 min allowed here)"
PY
