#!/usr/bin/env python3
"""Writes an additional file that makes SUMO save every traffic light's state at every step.

Usage: tls_add.py NET.xml OUT.add.xml TLS_STATES.xml
Prints the number of traffic lights; writes nothing (and prints 0) when the net has none.
"""
import re
import sys

net, out, dest = sys.argv[1:4]
ids = []
with open(net) as f:
    for line in f:
        m = re.search(r'<tlLogic id="([^"]+)"', line)
        if m and m.group(1) not in ids:
            ids.append(m.group(1))
if ids:
    with open(out, "w") as f:
        f.write("<additional>\n")
        for i in ids:
            f.write('    <timedEvent type="SaveTLSStates" source="%s" dest="%s"/>\n' % (i, dest))
        f.write("</additional>\n")
print(len(ids))
