"""Load a map, run one exploration trial and plot what the robot saw and where it went.

    .venv/bin/python python/examples/run_and_plot.py [--map MAP.yaml] [--selector tour] [--seed 1] [--out trial.png]
"""
from __future__ import annotations

import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import fhdrl  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--map", default=fhdrl.shipped_map("scenario2"), help="map_server YAML [scenario II]")
    parser.add_argument("--selector", default="tour", choices=fhdrl.selector_names())
    parser.add_argument("--controller", default="classical", choices=fhdrl.controller_names())
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--out", default="trial.png")
    args = parser.parse_args()

    trial = fhdrl.run_trial(args.map, selector=args.selector, controller=args.controller, seed=args.seed)
    r = trial.result
    grid = trial.explored
    g = grid.geometry
    extent = (g.origin[0], g.origin[0] + g.width * g.resolution, g.origin[1], g.origin[1] + g.height * g.resolution)
    # Row 0 of the grid is at the origin (the bottom): origin="lower" draws it there.
    shade = np.where(grid.data < 0, 0.75, 1.0 - grid.data / 100.0)
    fig, ax = plt.subplots(figsize=(7, 7))
    ax.imshow(shade, cmap="gray", vmin=0, vmax=1, origin="lower", extent=extent)
    ax.plot(r.trajectory[:, 0], r.trajectory[:, 1], "-", color="tab:blue", lw=1.2, label="trajectory")
    if len(r.goal_points):
        ax.plot(r.goal_points[:, 0], r.goal_points[:, 1], "x", color="tab:red", ms=5, label="goals")
    ax.set_title(f"{args.selector}/{args.controller}, seed {args.seed}: {r.exploration_rate:.1f} % in "
                 f"{r.time_s:.0f} s, {r.distance_m:.1f} m, {'completed' if r.completed else r.end_reason}")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.legend(loc="upper right")
    fig.savefig(args.out, dpi=120, bbox_inches="tight")
    print(f"{args.out}: {r.exploration_rate:.1f} % explored, {r.distance_m:.1f} m, {r.time_s:.0f} s, "
          f"completed={r.completed}")


if __name__ == "__main__":
    main()
