#!/usr/bin/env python3
"""Reads scene INDEX of an interacttraj shard with h5py alone (no project code) and prints a JSON
summary. The layout is described in docs/data-format.md, "Shard layout".

    /usr/bin/python3 scripts/read_shard_example.py SHARD.h5 INDEX

Needs python3, numpy and h5py (Debian: python3-h5py, for /usr/bin/python3).
"""
import json
import sys

import h5py
import numpy as np


def read_agent_states(f, i):
    """Scene i's agent states as float64 [num_agents, T, 6]: x_m, y_m, heading_rad, vx_mps,
    vy_mps, valid (1.0 / 0.0). Reads only scene i's rows."""
    T = int(f["scenes/num_steps"][i])
    a0, a1 = f["agents/scene_offset"][i:i + 2]
    s0, s1 = f["states/scene_offset"][i:i + 2]
    return np.asarray(f["states/state"][s0:s1]).reshape(a1 - a0, T, 6)


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: read_shard_example.py SHARD.h5 INDEX")
    path, i = sys.argv[1], int(sys.argv[2])
    with h5py.File(path, "r") as f:
        if f.attrs["magic"] != "interacttraj-shard":
            sys.exit(f"{path}: not an interacttraj shard")
        if int(f.attrs["schema_version"]) != 2:
            sys.exit(f"{path}: schema_version {f.attrs['schema_version']}, this script reads 2")
        n = int(f.attrs["num_scenes"])
        if not 0 <= i < n:
            sys.exit(f"{path}: scene index {i} out of range [0, {n})")
        states = read_agent_states(f, i)
        ego = int(f["scenes/ego_index"][i])
        scenario_id = f["scenes/scenario_id"][i]
        if isinstance(scenario_id, bytes):
            scenario_id = scenario_id.decode("utf-8")
        summary = {
            "scenario_id": scenario_id,
            "num_agents": int(states.shape[0]),
            "num_steps": int(states.shape[1]),
            "ego_index": ego,
            "ego_xy_step0": [float(states[ego, 0, 0]), float(states[ego, 0, 1])],
            "num_valid_states": int(states[:, :, 5].sum()),
        }
    print(json.dumps(summary))


if __name__ == "__main__":
    main()
