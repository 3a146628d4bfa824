#!/usr/bin/env python3
"""How every trial of a soak run folder ended (scripts/run_soak.sh): python3 soak_table.py OUT

Per map and method: trials, failed (threw: a crash of the trial), ended by itself (an end reason
other than "running"), the end reasons, completed, the lowest exploration rate and the longest
wall time of one trial."""
import collections, csv, os, sys

rows = list(csv.DictReader(open(os.path.join(sys.argv[1], "trials.csv"))))
cells = collections.OrderedDict()
for r in sorted(rows, key=lambda r: (r["map"], r["method"], int(r["seed"]))):
    c = cells.setdefault((r["map"], r["method"]), dict(n=0, failed=0, ended=0, completed=0, reasons=collections.Counter(),
                                                       low=100.0, wall=0.0, errors=[]))
    c["n"] += 1
    if r["status"] == "failed":
        c["failed"] += 1
        c["errors"].append(f"seed {r['seed']}: {r['error']}")
        continue
    c["ended"] += r["end_reason"] not in ("", "running")
    c["completed"] += r["completed"] == "1"
    c["reasons"][r["end_reason"]] += 1
    c["low"] = min(c["low"], float(r["exploration_rate"]))
    c["wall"] = max(c["wall"], float(r["wall_s"]))
print("| map | method | trials | failed | ended by itself | end reasons | completed | lowest % | longest wall s |")
print("|---|---|---|---|---|---|---|---|---|")
tot = collections.Counter()
for (m, method), c in cells.items():
    reasons = ", ".join(f"{k} {v}" for k, v in sorted(c["reasons"].items()))
    print(f"| {m} | {method} | {c['n']} | {c['failed']} | {c['ended']} | {reasons} | {c['completed']} | {c['low']:.1f} | {c['wall']:.1f} |")
    for k in ("n", "failed", "ended", "completed"):
        tot[k] += c[k]
print(f"\n{tot['n']} trials: {tot['failed']} failed (crashed), {tot['ended']} ended by themselves, {tot['completed']} completed.")
for (m, method), c in cells.items():
    for e in c["errors"]:
        print(f"- {m} {method} {e}")
