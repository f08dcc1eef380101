#!/usr/bin/env python3
"""scene.json (written by `generate` / io::scene_to_scenario_json) -> a ScenarioNet scenario pickle.

    python3 scripts/to_scenarionet.py out/req/sample-0/scene.json scenario.pkl

Needs numpy only. The pickle holds the dict layout of ScenarioNet's ScenarioDescription: top-level
id, version, length, tracks, dynamic_map_states, map_features, metadata; per track a type, a state
dict of numpy arrays (position [T, 3], heading [T], velocity [T, 2], valid [T], length, width,
height [T, 1]) and metadata; per map feature a type and a polyline [P, 3] or polygon [P, 3];
metadata with sdc_id, ts [T], dataset, scenario_id, coordinate, metadrive_processed, source_file,
object_summary (per track: type, object_id, track_length, moving_distance, valid_length,
continuous_valid_length) and number_summary. Units: metres,
seconds, radians, m/s. docs/data-format.md ("Exports") lists every field.
"""
import json
import pickle
import sys

import numpy as np


def convert(scene):
    T = int(scene["length"])
    tracks = {}
    for tid, tr in scene["tracks"].items():
        st = tr["state"]
        tracks[tid] = {
            "type": tr["type"],
            "state": {
                "position": np.asarray(st["position"], dtype=np.float32).reshape(T, 3),
                "heading": np.asarray(st["heading"], dtype=np.float32).reshape(T),
                "velocity": np.asarray(st["velocity"], dtype=np.float32).reshape(T, 2),
                "valid": np.asarray(st["valid"], dtype=bool).reshape(T),
                "length": np.asarray(st["length"], dtype=np.float32).reshape(T, 1),
                "width": np.asarray(st["width"], dtype=np.float32).reshape(T, 1),
                "height": np.asarray(st["height"], dtype=np.float32).reshape(T, 1),
            },
            "metadata": dict(tr.get("metadata", {}), track_length=T, object_id=tid, type=tr["type"]),
        }
    features = {}
    for fid, f in scene["map_features"].items():
        out = {"type": f["type"]}
        if "polyline" in f:
            out["polyline"] = np.asarray(f["polyline"], dtype=np.float32).reshape(-1, 3)
        if "polygon" in f:
            out["polygon"] = np.asarray(f["polygon"], dtype=np.float32).reshape(-1, 3)
        for k in ("entry_lanes", "exit_lanes", "left_neighbor", "right_neighbor", "speed_limit_kmh"):
            if k in f:
                out[k] = f[k]
        features[fid] = out
    dynamic = {}
    for lid, d in scene.get("dynamic_map_states", {}).items():
        dynamic[lid] = {
            "type": d["type"],
            "state": {"object_state": list(d["state"]["object_state"])},
            "lane": d["lane"],
            "stop_point": np.asarray(d["stop_point"], dtype=np.float32),
            "metadata": {"track_length": T, "type": d["type"], "object_id": lid},
        }
    meta = dict(scene["metadata"])
    meta["ts"] = np.asarray(meta["ts"], dtype=np.float64)
    meta.setdefault("coordinate", meta.get("coordinate_frame", "ego_at_window_start"))
    meta.setdefault("metadrive_processed", False)
    meta.setdefault("source_file", meta.get("scenario_id", scene["id"]))
    summary = {}
    for tid, tr in tracks.items():
        st = tr["state"]
        valid = st["valid"]
        pos = st["position"][:, :2]
        steps = np.linalg.norm(np.diff(pos, axis=0), axis=1) if T > 1 else np.zeros(0)
        both = valid[1:] & valid[:-1] if T > 1 else np.zeros(0, dtype=bool)
        run = best = 0
        for v in valid:
            run = run + 1 if v else 0
            best = max(best, run)
        summary[tid] = {
            "type": tr["type"],
            "object_id": tid,
            "track_length": T,
            "moving_distance": float(steps[both].sum()),
            "valid_length": int(valid.sum()),
            "continuous_valid_length": int(best),
        }
    meta["object_summary"] = summary
    meta["number_summary"] = {
        "num_objects": len(tracks),
        "object_types": sorted({t["type"] for t in tracks.values()}),
        "num_map_features": len(features),
        "num_traffic_lights": len(dynamic),
    }
    return {
        "id": scene["id"],
        "version": scene["version"],
        "length": T,
        "tracks": tracks,
        "dynamic_map_states": dynamic,
        "map_features": features,
        "metadata": meta,
    }


def main(argv):
    if len(argv) != 3:
        sys.stderr.write("to_scenarionet: usage: to_scenarionet.py SCENE.json OUT.pkl\n")
        return 1
    try:
        with open(argv[1]) as f:
            scene = json.load(f)
        sd = convert(scene)
    except (OSError, ValueError, KeyError) as e:
        sys.stderr.write(f"to_scenarionet: {argv[1]}: {type(e).__name__}: {e}\n")
        return 2
    with open(argv[2], "wb") as f:
        pickle.dump(sd, f)
    print(f"to_scenarionet: {argv[1]} -> {argv[2]} ({len(sd['tracks'])} tracks, {len(sd['map_features'])} map features)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
