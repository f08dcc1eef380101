#!/usr/bin/env python3
"""Writes the plain-XML inputs (nodes, edges) of the hand-designed SUMO corpus networks.

Usage: plain_networks.py KIND LANES OUT_PREFIX
  KIND   tjunctions | highway | roundabout
  LANES  lanes per direction of the main road (1-4)
Writes OUT_PREFIX.nod.xml and OUT_PREFIX.edg.xml for netconvert. Coordinates in metres.
Part of interacttraj (scripts/make-sumo-corpus.sh); the geometry is our own.
"""
import math
import sys


def write(prefix, nodes, edges, extra=""):
    with open(prefix + ".nod.xml", "w") as f:
        f.write("<nodes>\n")
        for n in nodes:
            attrs = " ".join('%s="%s"' % kv for kv in n.items())
            f.write("    <node %s/>\n" % attrs)
        f.write("</nodes>\n")
    with open(prefix + ".edg.xml", "w") as f:
        f.write("<edges>\n")
        for e in edges:
            attrs = " ".join('%s="%s"' % kv for kv in e.items())
            f.write("    <edge %s/>\n" % attrs)
        f.write(extra)
        f.write("</edges>\n")


def two_way(edges, a, b, lanes, speed):
    edges.append(dict(id="%s%s" % (a, b), **{"from": a, "to": b}, numLanes=lanes, speed=speed))
    edges.append(dict(id="%s%s" % (b, a), **{"from": b, "to": a}, numLanes=lanes, speed=speed))


def tjunctions(lanes, prefix):
    # A main road W-E with four T-junctions of alternating control, side arms of one lane.
    types = ["priority", "traffic_light", "allway_stop", "right_before_left"]
    nodes = [dict(id="W", x=0, y=0, type="dead_end")]
    edges = []
    prev = "W"
    for k, t in enumerate(types):
        j = "J%d" % k
        x = 220 * (k + 1)
        nodes.append(dict(id=j, x=x, y=0, type=t))
        side = "S%d" % k
        nodes.append(dict(id=side, x=x, y=(-160 if k % 2 == 0 else 160), type="dead_end"))
        two_way(edges, prev, j, lanes, 13.89)
        two_way(edges, j, side, 1, 11.11)
        prev = j
    nodes.append(dict(id="E", x=220 * (len(types) + 1), y=0, type="dead_end"))
    two_way(edges, prev, "E", lanes, 13.89)
    write(prefix, nodes, edges)


def highway(lanes, prefix):
    # A motorway with an on-ramp, an acceleration lane that ends (lane drop), a second lane drop,
    # then an off-ramp: merging is forced twice.
    lanes = max(2, lanes)
    nodes = [dict(id=n, x=x, y=y) for n, x, y in [
        ("A", 0, 0), ("B", 700, 0), ("C", 950, 0), ("D", 1500, 0), ("E", 1900, 0), ("F", 2500, 0),
        ("R", 400, -90), ("X", 2200, -90)]]
    nodes[0]["type"] = "dead_end"
    edges = [
        dict(id="AB", **{"from": "A", "to": "B"}, numLanes=lanes, speed=33.33),
        dict(id="RB", **{"from": "R", "to": "B"}, numLanes=1, speed=22.22),
        dict(id="BC", **{"from": "B", "to": "C"}, numLanes=lanes + 1, speed=33.33),
        dict(id="CD", **{"from": "C", "to": "D"}, numLanes=lanes, speed=33.33),
        dict(id="DE", **{"from": "D", "to": "E"}, numLanes=lanes - 1 if lanes > 2 else lanes, speed=33.33),
        dict(id="EF", **{"from": "E", "to": "F"}, numLanes=lanes - 1 if lanes > 2 else lanes, speed=33.33),
        dict(id="EX", **{"from": "E", "to": "X"}, numLanes=1, speed=22.22),
    ]
    write(prefix, nodes, edges)


def roundabout(lanes, prefix):
    # A four-arm roundabout (radius 30 m, counter-clockwise) with 200 m approaches.
    r, arm = 30.0, 200.0
    nodes, edges = [], []
    ring = []
    for k, ang in enumerate([0, 90, 180, 270]):
        a = math.radians(ang)
        rn = "R%d" % k
        ring.append(rn)
        nodes.append(dict(id=rn, x="%.2f" % (r * math.cos(a)), y="%.2f" % (r * math.sin(a)), type="priority"))
        on = "O%d" % k
        nodes.append(dict(id=on, x="%.2f" % (arm * math.cos(a)), y="%.2f" % (arm * math.sin(a)), type="dead_end"))
        two_way(edges, on, rn, lanes, 13.89)
    ring_ids = []
    for k in range(4):
        a0, a1 = math.radians(90 * k), math.radians(90 * (k + 1))
        pts = " ".join("%.2f,%.2f" % (r * math.cos(a0 + (a1 - a0) * i / 8.0), r * math.sin(a0 + (a1 - a0) * i / 8.0))
                       for i in range(9))
        eid = "ring%d" % k
        ring_ids.append(eid)
        edges.append(dict(id=eid, **{"from": ring[k], "to": ring[(k + 1) % 4]}, numLanes=min(lanes, 2),
                          speed=8.33, shape=pts))
    extra = '    <roundabout nodes="%s" edges="%s"/>\n' % (" ".join(ring), " ".join(ring_ids))
    write(prefix, nodes, edges, extra)


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    kind, lanes, prefix = sys.argv[1], int(sys.argv[2]), sys.argv[3]
    {"tjunctions": tjunctions, "highway": highway, "roundabout": roundabout}[kind](lanes, prefix)
