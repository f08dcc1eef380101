#!/usr/bin/env python3
"""Collects the per-run records of a SUMO corpus into OUTDIR/corpus.json and prints a summary.

Usage: summarize.py OUTDIR SCALE JOBS T_START T_NET0 T_NET1 T_RUN0 T_RUN1  (called by
scripts/make-sumo-corpus.sh; the T_* are `date +%s.%N` stamps of the stages).
"""
import glob
import json
import os
import subprocess
import sys
import time

out, scale, jobs = sys.argv[1], sys.argv[2], int(sys.argv[3])
t_start, t_net0, t_net1, t_run0, t_run1 = (float(x) for x in sys.argv[4:9])
work = os.path.join(out, "work")

networks = []
with open(os.path.join(work, "networks.txt")) as f:
    for line in f:
        name, path, desc, how = line.rstrip("\n").split("|", 3)
        rec = {"name": name, "net": path, "description": desc, "build": how}
        tf = os.path.join(work, "nets", name + ".timing.json")
        if os.path.exists(tf):
            rec["build_seconds"] = json.load(open(tf))["seconds"]
        networks.append(rec)

runs = []
for tf in sorted(glob.glob(os.path.join(work, "*", "timing.json"))):
    if os.path.basename(os.path.dirname(tf)) == "nets":
        continue
    rec = json.load(open(tf))
    sf = os.path.join(os.path.dirname(tf), "summary.json")
    rec["conversion"] = json.load(open(sf)) if os.path.exists(sf) else None
    runs.append(rec)

splits = {}
stage = {"network": sum(n.get("build_seconds", 0.0) for n in networks), "routes": 0.0, "simulation": 0.0,
         "conversion": 0.0}
for r in runs:
    for k in ("routes", "simulation", "conversion"):
        stage[k] += r["seconds"][k]
    c = r["conversion"] or {}
    s = splits.setdefault(r["split"], {"runs": 0, "windows": 0, "interactive_windows": 0, "agents_in_windows": 0,
                                        "vehicle_states_simulated": 0, "labels_in_windows": {}})
    s["runs"] += 1
    s["windows"] += c.get("windows", 0)
    s["interactive_windows"] += c.get("interactive_windows", 0)
    s["agents_in_windows"] += c.get("agents_in_windows", 0)
    s["vehicle_states_simulated"] += c.get("run", {}).get("vehicle_states", 0)
    for k, v in c.get("labels_in_windows", {}).items():
        s["labels_in_windows"][k] = s["labels_in_windows"].get(k, 0) + v
for s in splits.values():
    s["agents_per_window"] = round(s["agents_in_windows"] / s["windows"], 2) if s["windows"] else 0
    s["interactive_fraction"] = round(s["interactive_windows"] / s["windows"], 4) if s["windows"] else 0

try:
    sumo_version = subprocess.run(["sumo", "--version"], capture_output=True, text=True).stdout.splitlines()[0]
except Exception:  # noqa: BLE001
    sumo_version = "unknown"
wall = {"total": round(t_run1 - t_start, 1), "networks": round(t_net1 - t_net0, 1),
        "runs": round(t_run1 - t_run0, 1)}
corpus = {
    "schema": "interacttraj-sumo-corpus", "version": 1,
    "note": "SUMO traffic is simulated (microscopic traffic models), not recorded driving.",
    "scale": scale, "jobs": jobs, "sumo": sumo_version,
    "created": time.strftime("%Y-%m-%dT%H:%M:%S"),
    "split_rule": "run 0 of network i -> test (i even) / val (i odd); runs 1.. -> train",
    "simulation": {"step_length_s": 0.1, "fcd_attributes": "x,y,angle,type,speed,lane,leaderID",
                   "max_leader_distance_m": 50, "ssm_measures": "TTC DRAC PET", "ssm_range_m": 30, "ssm_extratime_s": 1,
                   "lanechange_duration_s": "2-4 (per run)", "time_to_teleport_s": 120},
    "splits": splits,
    "stage_seconds_summed_over_jobs": {k: round(v, 1) for k, v in stage.items()},
    "wall_seconds": wall,
    "networks": networks,
    "runs": runs,
}
with open(os.path.join(out, "corpus.json"), "w") as f:
    json.dump(corpus, f, indent=1)

print("make-sumo-corpus: %s corpus in %s (SUMO traffic is simulated)" % (scale, out))
print("  %-6s %5s %8s %12s %9s" % ("split", "runs", "windows", "interactive", "agents/w"))
for name in ("train", "val", "test"):
    s = splits.get(name, {"runs": 0, "windows": 0, "interactive_fraction": 0, "agents_per_window": 0})
    print("  %-6s %5d %8d %11.1f%% %9.1f" % (name, s["runs"], s["windows"], 100 * s["interactive_fraction"],
                                              s["agents_per_window"]))
print("  stage seconds (summed over %d jobs): network %.1f, routes %.1f, simulation %.1f, conversion %.1f"
      % (jobs, stage["network"], stage["routes"], stage["simulation"], stage["conversion"]))
print("  wall seconds: total %.1f (networks %.1f, runs %.1f)" % (wall["total"], wall["networks"], wall["runs"]))
