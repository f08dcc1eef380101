#!/usr/bin/env bash
# How often a description that `interpret --strict` accepts (exit 0, seed 0) passes its blind-suite
# case, against one it flags (exit 3): the figures in docs/interpreter.md ("How far --strict can be
# trusted", "Set 12", "Known limits").
#   usage: scripts/strict-vs-blind.sh tests/text/blind/setN.json [BUILD_DIR]
set -euo pipefail
SET=${1:?usage: scripts/strict-vs-blind.sh tests/text/blind/setN.json [BUILD_DIR]}
BIN=${2:-build}/bin
[ -f "$SET" ] || { echo "strict-vs-blind: no such file: $SET" >&2; exit 2; }
for b in interpret bench_interpret; do
  [ -x "$BIN/$b" ] || { echo "strict-vs-blind: $BIN/$b not built (scripts/build.sh)" >&2; exit 2; }
done
FAILED=$("$BIN/bench_interpret" --blind "$SET" | grep -oE '^\[[^]]+\]' | tr -d '[]' || true)
python3 - "$SET" "$BIN/interpret" "$FAILED" <<'PY'
import json, subprocess, sys
path, interpret, failed = sys.argv[1], sys.argv[2], set(sys.argv[3].split())
n = {(a, f): 0 for a in (True, False) for f in (True, False)}
for case in json.load(open(path))["cases"]:
    rc = subprocess.run([interpret, "--strict", "--text", case["text"]], capture_output=True).returncode
    if rc not in (0, 3):
        sys.exit("strict-vs-blind: interpret exited %d on %s" % (rc, case["id"]))
    n[(rc == 0, case["id"] not in failed)] += 1
for accepted, name in ((True, "accepted (exit 0)"), (False, "flagged (exit 3)")):
    total = n[(accepted, True)] + n[(accepted, False)]
    share = 100.0 * n[(accepted, True)] / total if total else 0.0
    print("%s: %d of %d pass (%.0f%%)" % (name, n[(accepted, True)], total, share))
PY
