#!/bin/sh
# generate end to end with the shipped model, then the exports through other people's readers:
#   generate_app_test.sh GENERATE SCENE_JSON_CHECK SOURCE_DIR WORK_DIR
# 1. `generate --codes request.txt --samples 2 --seed 3 --fcd` writes every file of both samples;
#    the two samples differ; sample 0 is a valid scene of three vehicles (the project's reader);
# 2. a missing model is exit 2 with a message naming it;
# 3. scripts/to_scenarionet.py writes a pickle with the fields ScenarioNet's ScenarioDescription
#    requires (checked with numpy and pickle alone);
# 4. SUMO's own tools read the FCD export: traceExporter.py (to GPSDAT) and plot_trajectories.py
#    (to a PNG).
set -eu
GEN=$1; CHECK=$2; SRC=$3; WORK=$4
PY=/usr/bin/python3
SUMO_HOME=${SUMO_HOME:-/usr/share/sumo}
rm -rf "$WORK"; mkdir -p "$WORK"
fail() { echo "generate_app_test: FAIL: $*" >&2; exit 1; }

"$GEN" --codes "$SRC/examples/codes_to_scene/request.txt" --samples 2 --seed 3 --output "$WORK/out" \
  --fcd "$WORK/fcd.xml" > "$WORK/generate.log" 2>&1 || { cat "$WORK/generate.log"; fail "generate exited $?"; }
cat "$WORK/generate.log"
for k in 0 1; do
  for f in codes.txt drawn_codes.txt scene.json scene.png scene.gif consistency.json; do
    [ -s "$WORK/out/sample-$k/$f" ] || fail "sample-$k/$f missing or empty"
  done
done
cmp -s "$WORK/out/sample-0/scene.json" "$WORK/out/sample-1/scene.json" && fail "the two samples are identical"
"$CHECK" "$WORK/out/sample-0/scene.json" 3 || fail "sample-0/scene.json is not a valid scene of 3 vehicles"
grep -q '"generator": "decoder"' "$WORK/out/sample-0/consistency.json" || fail "consistency.json does not name the decoder"

# A missing model: exit 2, the path named.
set +e
"$GEN" --codes "$SRC/examples/codes_to_scene/request.txt" --checkpoint "$WORK/no-such-model" --output "$WORK/x" \
  > "$WORK/missing.log" 2>&1
rc=$?
set -e
[ "$rc" -eq 2 ] || { cat "$WORK/missing.log"; fail "a missing model exited $rc, expected 2"; }
grep -q "no-such-model" "$WORK/missing.log" || fail "the error does not name the missing model"

# ScenarioNet's pickle.
"$PY" "$SRC/scripts/to_scenarionet.py" "$WORK/out/sample-0/scene.json" "$WORK/scenario.pkl" || fail "to_scenarionet.py"
"$PY" - "$WORK/scenario.pkl" <<'PYEOF' || fail "the pickle lacks fields ScenarioNet reads"
import pickle, sys
import numpy as np
sd = pickle.load(open(sys.argv[1], "rb"))
for k in ("id", "version", "length", "tracks", "dynamic_map_states", "map_features", "metadata"):
    assert k in sd, k
T = sd["length"]
md = sd["metadata"]
for k in ("ts", "sdc_id", "dataset", "scenario_id", "coordinate", "metadrive_processed", "object_summary",
          "number_summary", "source_file"):
    assert k in md, "metadata." + k
assert md["sdc_id"] in sd["tracks"], "sdc_id names no track"
assert md["ts"].shape == (T,), md["ts"].shape
assert len(sd["tracks"]) == 3, len(sd["tracks"])
for tid, tr in sd["tracks"].items():
    assert tr["type"] == "VEHICLE", tr["type"]
    st = tr["state"]
    assert st["position"].shape == (T, 3) and st["heading"].shape == (T,) and st["velocity"].shape == (T, 2)
    assert st["valid"].dtype == bool and st["valid"].shape == (T,)
    for k in ("length", "width", "height"):
        assert st[k].shape == (T, 1), k
    assert np.isfinite(st["position"]).all()
    assert tid in md["object_summary"] and md["object_summary"][tid]["valid_length"] == T
lanes = [f for f in sd["map_features"].values() if f["type"].startswith("LANE_")]
assert lanes and all(f["polyline"].ndim == 2 and f["polyline"].shape[1] == 3 for f in lanes)
assert md["number_summary"]["num_objects"] == 3
print("scenario pickle: %d tracks, %d map features, %d steps" % (len(sd["tracks"]), len(sd["map_features"]), T))
PYEOF

# SUMO's tools on the FCD export.
"$PY" "$SUMO_HOME/tools/traceExporter.py" --fcd-input "$WORK/fcd.xml" --gpsdat-output "$WORK/trace.dat" \
  || fail "traceExporter.py could not read the FCD export"
[ -s "$WORK/trace.dat" ] || fail "traceExporter.py wrote nothing"
n=$(cut -f1 "$WORK/trace.dat" | sort -u | wc -l)
[ "$n" -eq 3 ] || fail "traceExporter.py saw $n vehicles, expected 3"
MPLBACKEND=Agg "$PY" "$SUMO_HOME/tools/plot_trajectories.py" "$WORK/fcd.xml" -t xy -o "$WORK/xy.png" \
  || fail "plot_trajectories.py could not read the FCD export"
[ -s "$WORK/xy.png" ] || fail "plot_trajectories.py wrote no picture"
echo "generate_app_test: ok"
