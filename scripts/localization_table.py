#!/usr/bin/env python3
"""Table of a localization acceptance run folder (scripts/run_localization_acceptance.sh): python3 localization_table.py OUT"""
import glob, json, os, sys
out = sys.argv[1]
rows = []
for p in sorted(glob.glob(os.path.join(out, "trials", "*", "*", "seed_*", "summary.json"))):
    j = json.load(open(p))
    static = sum(1 for e in j["collision_events"] if e["with"] == "static")
    m, l = j["map_accuracy"], j["localization_error"]
    rows.append((os.path.basename(j["map"]).replace(".yaml", ""), j["selector"], j["seed"], j["exploration_rate"],
                 j["completed"], j["end_reason"], static, m["agreement_pct"], m["free_agreement_pct"],
                 m["occupied_agreement_pct"], m["known_cells"], l["mean_xy_m"] * 100, l["max_xy_m"] * 100,
                 l["mean_yaw_rad"] * 57.29577951308232, l["max_yaw_rad"] * 57.29577951308232, j["time_s"]))
rows.sort(key=lambda r: (r[1], r[0], r[2]))
print("| map | selector | seed | explored % | completed | end reason | static collisions | map agreement % | free % | occupied % | known cells | loc. error mean / max (cm) | yaw mean / max (deg) | time (s) |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for r in rows:
    print(f"| {r[0]} | {r[1]} | {r[2]} | {r[3]:.1f} | {'yes' if r[4] else 'no'} | {r[5]} | {r[6]} | {r[7]:.2f} | {r[8]:.2f} | {r[9]:.2f} | {r[10]} | {r[11]:.1f} / {r[12]:.1f} | {r[13]:.2f} / {r[14]:.2f} | {r[15]:.0f} |")
ok = [r for r in rows if r[3] >= 97.0 and r[6] == 0]
print(f"\n{len(ok)} of {len(rows)} trials >= 97 % explored with 0 static collisions")
