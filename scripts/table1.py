#!/usr/bin/env python3
"""Markdown tables of Table 1 from the metrics JSONs that scripts/eval-table1.sh writes.

    python3 scripts/table1.py docs/results/table1 [--targets]

Rows (when their files exist): baseline, lctgen_like, no_interaction, full, full_no_reldist,
full_plain, default, default_plain (the _plain rows decode without code-consistent start segments). Tables: the main metrics (paper variant, reference variant beside), ADE per trajectory
type, ADE per interaction, code consistency; for the SUMO test windows and for the WOMD fixture.
With --targets it also prints the issue's targets met or missed (SUMO rows). Standard library only.
"""
import json
import math
import os
import sys

ROWS = [("baseline", "codes-only baseline"), ("lctgen_like", "`lctgen_like`"),
        ("no_interaction", "`no_interaction`"), ("full", "`full`"),
        ("full_no_reldist", "`full` w/o rel. distance"), ("full_rel01", "`full`, rel. distance x 0.1"),
        ("full_plain", "`full`, plain decoding"),
        ("default", "shipped model (`full`, 1000 steps)"), ("default_plain", "shipped model, plain decoding")]
TYPES = ["straight", "left-turn", "right-turn", "left-change-lane", "right-change-lane", "stop"]
INTER = ["follow", "yield", "merge", "overtake"]


def load(d, data, row, variant):
    p = os.path.join(d, f"{data}-{row}-{variant}.json")
    return json.load(open(p)) if os.path.exists(p) else None


def f(v, nd=2):
    return "-" if v is None or (isinstance(v, float) and math.isnan(v)) else f"{v:.{nd}f}"


def tables(d, data):
    out = []
    have = [(r, label) for r, label in ROWS if load(d, data, r, "paper")]
    if not have:
        return out
    n = load(d, data, have[0][0], "paper")["n_scenes"]
    out.append(f"{n} windows; paper variant, reference variant in brackets (docs/metrics.md).\n")
    out.append("| row | mADE (m) | minADE (m) | mFDE (m) | minFDE (m) | SCR | HD (m) |")
    out.append("|---|---:|---:|---:|---:|---:|---:|")
    for r, label in have:
        p, q = load(d, data, r, "paper"), load(d, data, r, "reference") or {}
        cells = [f"{f(p[k])} ({f(q.get(k))})" for k in ("mADE", "minADE", "mFDE", "minFDE")]
        cells.append(f"{f(p['SCR'], 4)} ({f(q.get('SCR'), 4)})")
        cells.append(f"{f(p['HD'])} ({f(q.get('HD'))})")
        out.append(f"| {label} | " + " | ".join(cells) + " |")
    scr_real = load(d, data, have[0][0], "paper").get("SCR_real")
    out.append(f"\nSCR of the real scenes (paper variant): {f(scr_real, 4)}.\n")
    out.append("ADE (m) per trajectory type of the real vehicle (Psi), paper variant:\n")
    out.append("| row | " + " | ".join(TYPES) + " |")
    out.append("|---|" + "---:|" * len(TYPES))
    for r, label in have:
        pt = load(d, data, r, "paper")["per_type"]
        out.append(f"| {label} | " + " | ".join(f(pt.get(t, {}).get("ADE")) for t in TYPES) + " |")
    out.append("\nADE (m) of the actors per interaction, paper variant:\n")
    out.append("| row | " + " | ".join(INTER) + " |")
    out.append("|---|" + "---:|" * len(INTER))
    for r, label in have:
        pi = load(d, data, r, "paper")["per_interaction"]
        out.append(f"| {label} | " + " | ".join(f(pi.get(t, {}).get("ADE")) for t in INTER) + " |")
    out.append("\nCode consistency (Psi of the generated scene against the codes it was drawn from):\n")
    out.append("| row | trajectory type | final region | speed bins exact | speed bins within one | overall |")
    out.append("|---|---:|---:|---:|---:|---:|")
    for r, label in have:
        c = load(d, data, r, "paper")["consistency"]
        out.append(f"| {label} | {f(c.get('vehicle_type'), 3)} | {f(c.get('interaction_final_region'), 3)} | "
                   f"{f(c.get('vehicle_speed'), 3)} | {f(c.get('vehicle_speed_within_one'), 3)} | "
                   f"{f(c.get('overall'), 3)} |")
    return out


def targets(d):
    out = []
    g = lambda r: load(d, "sumo", r, "paper")
    full, noint, lct, base = g("full"), g("no_interaction"), g("lctgen_like"), g("baseline")
    def line(ok, text):
        out.append(f"- {'met' if ok else '**missed**'}: {text}")
    def gain_text(gain, other):
        return (f"`full` mADE {100 * gain:.1f}% lower than `{other}`" if gain >= 0
                else f"`full` mADE {-100 * gain:.1f}% higher than `{other}`")
    if full and noint:
        gain = 1 - full["mADE"] / noint["mADE"]
        line(gain >= 0.15, gain_text(gain, "no_interaction") + " (target: at least 15% lower)")
    if full and lct:
        gain = 1 - full["mADE"] / lct["mADE"]
        line(gain >= 0.20, gain_text(gain, "lctgen_like") + " (target: at least 20% lower)")
    if base:
        for r, label in ROWS[1:]:
            x = g(r)
            if x:
                line(x["mADE"] < base["mADE"], f"{label} mADE {x['mADE']:.2f} m against the baseline's "
                     f"{base['mADE']:.2f} m (target: below)")
    for r, label in ROWS[1:]:
        x = g(r)
        if x:
            line(x["SCR"] <= x["SCR_real"] + 0.01, f"{label} SCR {x['SCR']:.4f} against the real scenes' "
                 f"{x['SCR_real']:.4f} + 0.01")
    return out


def main(argv):
    if len(argv) < 2:
        sys.stderr.write("table1: usage: table1.py DIR [--targets]\n")
        return 1
    d = argv[1]
    for data, title in (("sumo", "SUMO test split (simulated traffic)"), ("womd", "WOMD fixture (real; never seen)")):
        t = tables(d, data)
        if t:
            print(f"### {title}\n")
            print("\n".join(t))
            print()
    if "--targets" in argv:
        print("### Targets\n")
        print("\n".join(targets(d)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
