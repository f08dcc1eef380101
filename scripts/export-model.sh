#!/usr/bin/env bash
# Exports a run's best checkpoint (RUN/best, else its newest) as a model directory that
# `evaluate`, `generate` and `render --codes` load: model.pt, config.yaml, state.json, the loss
# curves, and a model card README.md written from state.json (plus RUN/NOTES.md, when the run has
# one: what happened during the run that state.json cannot say). No optimizer state.
#
#   scripts/export-model.sh RUN_DIR OUT_DIR
set -euo pipefail
[ $# -eq 2 ] || { echo "export-model: usage: scripts/export-model.sh RUN_DIR OUT_DIR" >&2; exit 1; }
run=$1; out=$2
[ -d "$run" ] || { echo "export-model: run directory $run does not exist" >&2; exit 2; }
if [ -f "$run/best" ]; then ckpt="$run/$(head -1 "$run/best")"; else ckpt=$(ls -d "$run"/ckpt-* | tail -1); fi
[ -f "$ckpt/state.json" ] || { echo "export-model: $ckpt has no state.json (not a checkpoint)" >&2; exit 2; }
mkdir -p "$out"
tmp=$(mktemp -d "$out/.export.XXXXXX")
cp "$ckpt/model.pt" "$ckpt/config.yaml" "$ckpt/state.json" "$tmp/"
for f in loss_curve.png val_curve.png train_log.csv val_log.csv; do
  [ -f "$run/$f" ] && cp "$run/$f" "$tmp/"
done
/usr/bin/python3 - "$tmp" "$ckpt" <<'PY'
import json, os, sys
d, ckpt = sys.argv[1], sys.argv[2]
s = json.load(open(os.path.join(d, "state.json")))
m, x, met = s["model"], s.get("extra", {}), s.get("metrics", {})
size = os.path.getsize(os.path.join(d, "model.pt")) / 1e6
lines = [
  "# interacttraj default model",
  "",
  "The code-to-trajectory decoder of InteractTraj (docs/model.md), trained by",
  "`scripts/train-default-model.sh` with `configs/sumo.yaml`.",
  "",
  "**Trained on simulated traffic only**: SUMO runs made by `scripts/make-sumo-corpus.sh`",
  "(20 networks, synthetic and two real-geometry road maps shipped with SUMO). It has never seen",
  "recorded driving: on WOMD or nuPlan it is a domain-shifted model (docs/results.md).",
  "",
  "| | |",
  "|---|---|",
  f"| variant | {m['variant']} |",
  f"| size | d_model {m['d_model']}, {m['num_layers']} decoder layer(s), {m['num_heads']} heads, "
  f"{x.get('parameters', '?')} parameters, {size:.1f} MB |",
  f"| training | {s['step']} steps, {x.get('train_windows', '?')} windows in {x.get('train_shards', '?')} shards, "
  f"{x.get('train_wall_s', 0) / 60:.0f} min wall on 2 CPU cores |",
  f"| checkpoint | `{os.path.basename(ckpt)}` (lowest validation mADE) |",
  f"| validation ({x.get('val_windows', '?')} SUMO val windows, modes, ego frame) | mADE {met.get('val_made_m', float('nan')):.2f} m, "
  f"mFDE {met.get('val_mfde_m', float('nan')):.2f} m |",
  f"| commit | {x.get('commit', 'unknown')} |",
  f"| interacttraj | {s['version']} |",
  "",
  "Limits: SUMO's car-following and lane-changing models, SUMO's junction geometry, no pedestrians",
  "or cyclists, 5 s windows at 10 Hz, at most 32 vehicles; the code book of `config.yaml`",
  "(a model trained with another code book is refused). Figures on the SUMO test split and on",
  "the WOMD fixture: docs/results.md.",
  "",
] + ([open(os.path.join(os.path.dirname(ckpt), "NOTES.md")).read().rstrip(), ""]
       if os.path.exists(os.path.join(os.path.dirname(ckpt), "NOTES.md")) else []) + [
  "![loss curve](loss_curve.png)",
  "",
  "![validation](val_curve.png)",
]
open(os.path.join(d, "README.md"), "w").write("\n".join(lines) + "\n")
PY
rm -rf "$out.old"
for f in "$tmp"/*; do mv -f "$f" "$out/"; done
rmdir "$tmp"
echo "export-model: $ckpt -> $out ($(du -sh "$out" | cut -f1))"
