#!/usr/bin/env python3
"""Per-map means and ratios to nf from a fhdrl_bench trials.csv (and reference.csv when present).

Usage: selector_summary.py RUN_DIR > summary.md
Writes a markdown table: per map and method the mean distance and time over seeds, their ratio to
nf's mean on that map, distance / reference, completed trials, the lowest exploration rate and the
collisions; then the median over maps of each method's ratios. Standard library only.
"""
import csv
import os
import statistics as st
import sys
from collections import defaultdict

run = sys.argv[1]
rows = list(csv.DictReader(open(os.path.join(run, "trials.csv"))))
refs = {}
ref_path = os.path.join(run, "reference.csv")
if os.path.exists(ref_path):
    for r in csv.DictReader(open(ref_path)):
        refs[(r["map"], r["seed"])] = float(r["reference_distance_m"])

by = defaultdict(list)
for r in rows:
    by[(r["map"], r["method"])].append(r)
maps = sorted({m for m, _ in by})
order = ["nf", "explore-lite", "fh", "fh-path", "gain", "tour", "tour-td3", "fh-td3"]
methods = [m for m in order if any((mp, m) for mp in maps if (mp, m) in by)]
methods += sorted({m for _, m in by} - set(methods))

def mean(rs, key):
    return st.mean(float(r[key]) for r in rs)

ratios_d, ratios_t, ratios_ref = defaultdict(list), defaultdict(list), defaultdict(list)
print("| map | method | trials | completed | min explored % | collisions | distance m | time s | dist / nf | time / nf | dist / reference |")
print("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
for mp in maps:
    base = by.get((mp, "nf"))
    for me in methods:
        rs = by.get((mp, me))
        if not rs:
            continue
        d, t = mean(rs, "distance_m"), mean(rs, "time_s")
        done = sum(r["completed"] in ("1", "true") for r in rs)
        low = min(float(r["exploration_rate"]) for r in rs)
        col = sum(int(r["collisions"]) for r in rs)
        dn = tn = ""
        if base:
            dn_v, tn_v = d / mean(base, "distance_m"), t / mean(base, "time_s")
            ratios_d[me].append(dn_v)
            ratios_t[me].append(tn_v)
            dn, tn = f"{dn_v:.2f}", f"{tn_v:.2f}"
        rr = [float(r["distance_m"]) / refs[(r["map"], r["seed"])] for r in rs if (r["map"], r["seed"]) in refs]
        ref = ""
        if rr:
            ratios_ref[me].append(st.mean(rr))
            ref = f"{st.mean(rr):.2f}"
        print(f"| {mp} | {me} | {len(rs)} | {done} | {low:.1f} | {col} | {d:.1f} | {t:.0f} | {dn} | {tn} | {ref} |")
print()
print("Median over maps of each method's per-map ratio (mean over seeds first):")
print()
print("| method | maps | median dist / nf | median time / nf | median dist / reference |")
print("|---|---:|---:|---:|---:|")
for me in methods:
    if not ratios_d[me]:
        continue
    ref = f"{st.median(ratios_ref[me]):.2f}" if ratios_ref[me] else ""
    print(f"| {me} | {len(ratios_d[me])} | {st.median(ratios_d[me]):.3f} | {st.median(ratios_t[me]):.3f} | {ref} |")
