#!/bin/sh
# ctest io.read_shard_example: writes a shard with io_write_example_shard, reads scene 1 with
# scripts/read_shard_example.py under /usr/bin/python3 and checks the summary against the values
# written (see tests/io/write_example_shard.cc). Exit 77 (ctest SKIP) when h5py is missing.
# Usage: read_shard_example_test.sh WRITER_BINARY SOURCE_DIR WORK_DIR
set -eu
writer=$1 src=$2 work=$3
PY=/usr/bin/python3
if ! "$PY" -c "import h5py, numpy" 2>/dev/null; then
  echo "SKIP: $PY lacks h5py/numpy (Debian: apt-get install python3-h5py)"
  exit 77
fi
mkdir -p "$work"
"$writer" "$work/example.h5"
out=$("$PY" "$src/scripts/read_shard_example.py" "$work/example.h5" 1)
echo "read_shard_example.py: $out"
"$PY" - "$out" <<'PYEOF'
import json, sys
got = json.loads(sys.argv[1])
want = {"scenario_id": "example-1", "num_agents": 3, "num_steps": 20, "ego_index": 1,
        "ego_xy_step0": [12.5, -3.25], "num_valid_states": 54}
if got != want:
    sys.exit(f"summary mismatch:\n got  {got}\n want {want}")
PYEOF
