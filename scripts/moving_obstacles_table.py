#!/usr/bin/env python3
"""Per map and method, from every trial's summary.json of a moving-obstacle run folder
(scripts/run_moving_obstacles_acceptance.sh): python3 moving_obstacles_table.py OUT

Columns: trials, completed, trials >= 97 % explored, the lowest exploration rate, static contacts,
contacts with moving obstacles per 100 simulated s (all trials of the cell pooled: contacts / time),
the robot's own speed toward the obstacle at those contacts (mean and max, m/s; <= 0 means the
obstacle ran into a robot that stood or backed away), how many contacts had the robot driving
into the obstacle (> 0.05 m/s), and how many came within REPEAT_S (2 s) of the trial's previous
contact with a moving obstacle: an obstacle that bounces between the robot and a wall touches it
again every few tenths of a second, and each touch is a contact episode of its own. The issue's
figure is contacts per 100 s, all of them; the repeats are listed beside it, not subtracted."""
import collections, glob, json, os, sys

REPEAT_S = 2.0

out = sys.argv[1]
cells = collections.OrderedDict()
failures = []
for p in sorted(glob.glob(os.path.join(out, "trials", "*", "*", "seed_*", "summary.json"))):
    j = json.load(open(p))
    key = (os.path.basename(j["map"]).replace(".yaml", ""), p.split(os.sep)[-3])
    c = cells.setdefault(key, dict(n=0, completed=0, ok97=0, min_rate=100.0, static=0, dyn=0, repeats=0, time=0.0, speeds=[]))
    c["n"] += 1
    c["completed"] += bool(j["completed"])
    c["ok97"] += j["completed"] and j["exploration_rate"] >= 97.0
    c["min_rate"] = min(c["min_rate"], j["exploration_rate"])
    c["time"] += j["time_s"]
    last_dynamic = None
    for e in j["collision_events"]:
        if e["with"] == "static":
            c["static"] += 1
        else:
            c["dyn"] += 1
            c["speeds"].append(e.get("robot_speed_toward", 0.0))
            if last_dynamic is not None and e["t_s"] - last_dynamic < REPEAT_S:
                c["repeats"] += 1
            last_dynamic = e["t_s"]
    if not (j["completed"] and j["exploration_rate"] >= 97.0):
        failures.append(f"{key[0]} {key[1]} seed {j['seed']}: {j['end_reason']} at {j['exploration_rate']:.1f} %")

print("| map | method | trials | completed | ≥ 97 % and completed | lowest % | static contacts | moving contacts / 100 s | robot speed toward at contact, mean / max (m/s) | driving into it | repeats within 2 s |")
print("|---|---|---|---|---|---|---|---|---|---|---|")
tot = dict(n=0, ok=0, static=0, dyn=0, time=0.0)
for (m, method), c in sorted(cells.items(), key=lambda kv: (kv[0][1], kv[0][0])):
    s = c["speeds"]
    speed = f"{sum(s) / len(s):.2f} / {max(s):.2f}" if s else "–"
    into = sum(1 for v in s if v > 0.05)
    rate = 100.0 * c["dyn"] / c["time"] if c["time"] > 0 else 0.0
    print(f"| {m} | {method} | {c['n']} | {c['completed']} | {c['ok97']} | {c['min_rate']:.1f} | {c['static']} | {rate:.2f} | {speed} | {into} | {c['repeats']} |")
    tot["n"] += c["n"]; tot["ok"] += c["ok97"]; tot["static"] += c["static"]; tot["dyn"] += c["dyn"]; tot["time"] += c["time"]
by_method = collections.defaultdict(lambda: [0, 0.0, 0])
for (m, method), c in cells.items():
    by_method[method][0] += c["dyn"]
    by_method[method][1] += c["time"]
    by_method[method][2] += c["repeats"]
print()
print(f"{tot['ok']} of {tot['n']} trials completed with >= 97 % explored; {tot['static']} static contacts.")
for method, (d, t, r) in sorted(by_method.items()):
    per = lambda k: 100.0 * k / t if t else 0.0
    print(f"{method}: {d} contacts with moving obstacles in {t:.0f} simulated s = {per(d):.2f} per 100 s "
          f"({r} of them within {REPEAT_S:g} s of the one before; the other {d - r} = {per(d - r):.2f} per 100 s)")
if failures:
    print("\nNot completed with >= 97 %:")
    for f in failures:
        print(f"- {f}")
