#!/usr/bin/env python3
"""Renders the scenario descriptions in data/maps/scenarios.json into ROS map_server maps.

    python3 scripts/make_scenario_maps.py [--description data/maps/scenarios.json] [--out data/maps]

Writes <name>.yaml + <name>.pgm (P5, trinary: 254 free, 0 occupied) for every scenario. Standard
library only, and deterministic: the maze uses the LCG of map_rng.py, so the same seed draws the same maze
on every Python version.
"""
import argparse
import json
import math
import os
import sys

from map_rng import Lcg

FREE, OCCUPIED = 254, 0


def maze_walls(spec, wall):
    """Segments of a perfect maze (iterative backtracker) plus `loops` extra openings."""
    nx, ny = spec["cells"]
    size = spec["cell_size"]
    rng = Lcg(spec["seed"])
    # open_[(x, y, 'E')] / open_[(x, y, 'N')]: passage from cell (x, y) to its east / north neighbour
    open_ = set()
    seen = {(0, 0)}
    stack = [(0, 0)]
    while stack:
        x, y = stack[-1]
        options = [(dx, dy) for dx, dy in ((1, 0), (-1, 0), (0, 1), (0, -1))
                   if 0 <= x + dx < nx and 0 <= y + dy < ny and (x + dx, y + dy) not in seen]
        if not options:
            stack.pop()
            continue
        dx, dy = options[rng.below(len(options))]
        nx_, ny_ = x + dx, y + dy
        if dx == 1: open_.add((x, y, "E"))
        elif dx == -1: open_.add((nx_, ny_, "E"))
        elif dy == 1: open_.add((x, y, "N"))
        else: open_.add((nx_, ny_, "N"))
        seen.add((nx_, ny_))
        stack.append((nx_, ny_))
    closed = [(x, y, d) for x in range(nx) for y in range(ny) for d in "EN"
              if (x, y, d) not in open_ and ((d == "E" and x < nx - 1) or (d == "N" and y < ny - 1))]
    for _ in range(spec.get("loops", 0)):
        if closed:
            open_.add(closed.pop(rng.below(len(closed))))
    narrow = {(x, y, d) for x, y, d in spec.get("narrow", [])}
    gap = spec.get("narrow_width", 0.75)
    segments = []
    for x in range(nx):
        for y in range(ny):
            x0, y0 = x * size, y * size
            for d in "EN":
                if d == "E" and x == nx - 1 or d == "N" and y == ny - 1:
                    continue
                seg = (x0 + size, y0, x0 + size, y0 + size) if d == "E" else (x0, y0 + size, x0 + size, y0 + size)
                if (x, y, d) in narrow:
                    # a passage narrower than the others: wall on both sides of a centred gap
                    if d == "E":
                        mid = y0 + size / 2
                        segments += [(seg[0], y0, seg[0], mid - gap / 2), (seg[0], mid + gap / 2, seg[0], y0 + size)]
                    else:
                        mid = x0 + size / 2
                        segments += [(x0, seg[1], mid - gap / 2, seg[1]), (mid + gap / 2, seg[1], x0 + size, seg[1])]
                elif (x, y, d) not in open_:
                    segments.append(seg)
    return (nx * size, ny * size), segments


def render(spec):
    res = spec["resolution"]
    wall = spec["wall"]
    if "maze" in spec:
        size, segments = maze_walls(spec["maze"], wall)
    else:
        size, segments = tuple(spec["size"]), [tuple(s) for s in spec.get("walls", [])]
    boxes = [tuple(b) for b in spec.get("boxes", [])]
    k = spec.get("scale", 1.0)
    size = tuple(v * k for v in size)
    segments = [tuple(v * k for v in s) for s in segments]
    boxes = [tuple(v * k for v in b) for b in boxes]
    w, h = int(round(size[0] / res)), int(round(size[1] / res))
    rects = []
    t = wall / 2
    for x0, y0, x1, y1 in segments:
        if x0 != x1 and y0 != y1:
            sys.exit(f"segment {(x0, y0, x1, y1)} is not axis-aligned")
        rects.append((min(x0, x1) - t, min(y0, y1) - t, max(x0, x1) + t, max(y0, y1) + t))
    rects += boxes
    # outer wall, inside the image
    rects += [(0, 0, size[0], wall), (0, size[1] - wall, size[0], size[1]),
              (0, 0, wall, size[1]), (size[0] - wall, 0, size[0], size[1])]
    pixels = bytearray([FREE]) * (w * h)
    for x0, y0, x1, y1 in rects:
        c0, c1 = max(0, int(math.floor(x0 / res + 1e-9))), min(w, int(math.ceil(x1 / res - 1e-9)))
        r0, r1 = max(0, int(math.floor(y0 / res + 1e-9))), min(h, int(math.ceil(y1 / res - 1e-9)))
        for gy in range(r0, r1):
            row = h - 1 - gy  # image row 0 is the top of the map
            pixels[row * w + c0: row * w + c1] = bytes([OCCUPIED]) * (c1 - c0)
    return w, h, res, pixels


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--description", default=os.path.join(here, "..", "data", "maps", "scenarios.json"))
    parser.add_argument("--out", default=os.path.join(here, "..", "data", "maps"))
    args = parser.parse_args()
    with open(args.description) as f:
        scenarios = {k: v for k, v in json.load(f).items() if not k.startswith("_")}
    os.makedirs(args.out, exist_ok=True)
    for name, spec in scenarios.items():
        w, h, res, pixels = render(spec)
        pgm = os.path.join(args.out, name + ".pgm")
        with open(pgm + ".tmp", "wb") as f:
            f.write(f"P5\n# {spec.get('title', name)} - generated by scripts/make_scenario_maps.py\n{w} {h}\n255\n".encode())
            f.write(pixels)
        os.replace(pgm + ".tmp", pgm)
        with open(os.path.join(args.out, name + ".yaml"), "w") as f:
            f.write(f"image: {name}.pgm\nmode: trinary\nresolution: {res}\norigin: [0.0, 0.0, 0.0]\n"
                    "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.25\n")
        print(f"{name}: {w}x{h} cells, {w * res:.2f} x {h * res:.2f} m -> {pgm}")


if __name__ == "__main__":
    main()
