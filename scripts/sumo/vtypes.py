#!/usr/bin/env python3
"""Writes the vehicle-type mix of one corpus run (a <vTypeDistribution id="mix">).

Usage: vtypes.py SEED TRUCK_SHARE OUT.add.xml
Cars of three driver profiles (speedFactor spread, imperfection sigma, lane-change eagerness)
and trucks; the profile parameters are drawn from SEED so that runs differ. Our own numbers.
"""
import random
import sys

seed, truck_share, out = int(sys.argv[1]), float(sys.argv[2]), sys.argv[3]
rng = random.Random(seed)
profiles = []
car_share = 1.0 - truck_share
for name, w in [("calm", 0.35), ("normal", 0.45), ("sporty", 0.20)]:
    sf = {"calm": 0.92, "normal": 1.0, "sporty": 1.12}[name] * rng.uniform(0.97, 1.03)
    dev = rng.uniform(0.06, 0.14)
    profiles.append(dict(
        id="car_" + name, vClass="passenger", probability="%.3f" % (car_share * w),
        length="%.2f" % rng.uniform(4.2, 4.9), width="%.2f" % rng.uniform(1.75, 1.9),
        speedFactor="normc(%.2f,%.2f,0.6,1.5)" % (sf, dev),
        sigma="%.2f" % rng.uniform(0.2, 0.7),
        accel="%.2f" % {"calm": 2.2, "normal": 2.6, "sporty": 3.2}[name],
        decel="4.5", tau="%.2f" % {"calm": 1.4, "normal": 1.1, "sporty": 0.8}[name],
        lcSpeedGain="%.2f" % {"calm": 0.5, "normal": 1.0, "sporty": 3.0}[name],
        lcCooperative="%.2f" % rng.uniform(0.3, 1.0),
        lcKeepRight="%.2f" % rng.uniform(0.5, 1.5),
        lcAssertive="%.2f" % {"calm": 1.0, "normal": 1.3, "sporty": 2.0}[name],
        jmIgnoreFoeProb="0", impatience="%.2f" % rng.uniform(0.0, 0.5)))
profiles.append(dict(
    id="truck", vClass="truck", probability="%.3f" % truck_share,
    speedFactor="normc(0.90,0.05,0.7,1.0)", sigma="0.4", lcSpeedGain="0.3", lcCooperative="0.8",
    maxSpeed="25.0"))
with open(out, "w") as f:
    f.write("<additional>\n    <vTypeDistribution id=\"mix\">\n")
    for p in profiles:
        f.write("        <vType %s/>\n" % " ".join('%s="%s"' % kv for kv in p.items()))
    f.write("    </vTypeDistribution>\n</additional>\n")
