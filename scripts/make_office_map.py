#!/usr/bin/env python3
"""Generates a random office floor: rooms split off one another, a door in every dividing wall,
and furniture blocks inside the rooms. A map nobody has seen: for held-out benchmarks.

    python3 scripts/make_office_map.py --out /tmp/offices --seed 7 [--width 24 --height 16]

Writes office_<seed>.yaml + office_<seed>.pgm (ROS map_server format, P5, trinary: 254 free,
0 occupied) into --out. Standard library only and deterministic (the LCG of map_rng.py): the same seed gives
the same bytes everywhere.

How a floor is made: the outline (walls `--wall` thick) is split in two along its longer side at a
random place, keeping each part at least `--min-room` wide, and so on recursively while a part is
wider than twice that (each part is left whole with probability `--stop` once it is narrower than
`--max-room`). Every dividing wall gets one door (`--door-min` .. `--door-max` wide) at a random
place along it, and a later wall never ends within 0.6 m of a door, so every room is reachable from
every other through the doors alone. Furniture (`--furniture` blocks per room at most, each side
0.3 .. 1.2 m) stays `--clearance` metres from the walls and from each other, so it never closes a
door or a passage the 0.31 m wide robot needs.
"""
import argparse
import os

from map_rng import Lcg

FREE, OCCUPIED = 254, 0


def parse_args():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True, help="folder for office_<seed>.yaml and .pgm (created if missing)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--width", type=float, default=24.0, help="floor, metres")
    ap.add_argument("--height", type=float, default=16.0, help="floor, metres")
    ap.add_argument("--resolution", type=float, default=0.05, help="metres per cell")
    ap.add_argument("--wall", type=float, default=0.15, help="wall thickness, metres")
    ap.add_argument("--min-room", type=float, default=2.5, help="narrowest room side, metres")
    ap.add_argument("--max-room", type=float, default=7.0, help="rooms wider than this are always split, metres")
    ap.add_argument("--stop", type=float, default=0.35, help="chance a part narrower than --max-room stays one room")
    ap.add_argument("--door-min", type=float, default=0.8, help="metres")
    ap.add_argument("--door-max", type=float, default=1.4, help="metres")
    ap.add_argument("--furniture", type=int, default=3, help="blocks tried per room")
    ap.add_argument("--clearance", type=float, default=0.8, help="metres of floor kept around furniture")
    a = ap.parse_args()
    checks = [
        (a.width >= 4.0 and a.height >= 4.0, "--width and --height must be at least 4 m"),
        (0.01 <= a.resolution <= 0.5, "--resolution must be in [0.01, 0.5] m"),
        (a.resolution <= a.wall <= 1.0, "--wall must be in [resolution, 1] m"),
        (1.5 <= a.min_room <= min(a.width, a.height) / 1.0, "--min-room must be in [1.5 m, the floor's side]"),
        (a.max_room >= 2.0 * a.min_room, "--max-room must be at least twice --min-room"),
        (0.0 <= a.stop <= 1.0, "--stop must be in [0, 1]"),
        (0.6 <= a.door_min <= a.door_max <= a.min_room - 0.4, "need 0.6 <= --door-min <= --door-max <= --min-room - 0.4"),
        (0 <= a.furniture <= 50, "--furniture must be in [0, 50]"),
        (0.5 <= a.clearance <= 5.0, "--clearance must be in [0.5, 5] m"),
    ]
    for ok, message in checks:
        if not ok:
            ap.error(message)
    return a


def generate(a):
    rng = Lcg(a.seed)
    walls = []  # (x0, y0, x1, y1) rectangles, metres
    doors = []  # (x0, y0, x1, y1) rectangles cut from the walls afterwards
    w, t = a.wall, a.wall / 2.0

    def near_door(axis, at, lo, hi):
        # Whether a wall across `axis` at `at`, spanning lo..hi along the other axis, would end within
        # 0.6 m of a door in a wall it meets.
        for (dx0, dy0, dx1, dy1) in doors:
            d0, d1 = (dx0, dx1) if axis == 0 else (dy0, dy1)  # the door's extent along `axis`
            e0, e1 = (dy0, dy1) if axis == 0 else (dx0, dx1)  # and across it
            ends_at_door = min(abs(e0 - lo), abs(e1 - lo), abs(e0 - hi), abs(e1 - hi)) < w + 1e-9
            if ends_at_door and d0 - 0.6 < at < d1 + 0.6:
                return True
        return False

    W, H = a.width, a.height
    walls += [(0, 0, W, w), (0, H - w, W, H), (0, 0, w, H), (W - w, 0, W, H)]
    leaves = []  # the rooms: parts left whole

    def split_leaf(x0, y0, x1, y1):
        if not split(x0, y0, x1, y1):
            leaves.append((x0, y0, x1, y1))

    def split(x0, y0, x1, y1):
        # Splits the part in two (each then split in turn) and returns True, or leaves it whole.
        sw, sh = x1 - x0, y1 - y0
        longest = max(sw, sh)
        if longest < 2.0 * a.min_room:
            return False
        if longest < a.max_room and rng.uniform(0.0, 1.0) < a.stop:
            return False
        axis = 0 if sw >= sh else 1  # 0: a wall across x (vertical), 1: across y
        lo, hi = (x0, x1) if axis == 0 else (y0, y1)
        olo, ohi = (y0, y1) if axis == 0 else (x0, x1)
        at = None
        for _ in range(20):
            c = rng.uniform(lo + a.min_room, hi - a.min_room)
            if not near_door(axis, c, olo, ohi):
                at = c
                break
        if at is None:
            return False
        door_w = rng.uniform(a.door_min, a.door_max)
        d = rng.uniform(olo + 0.3, ohi - 0.3 - door_w)
        if axis == 0:
            walls.append((at - t, y0, at + t, y1))
            doors.append((at - t, d, at + t, d + door_w))
            split_leaf(x0, y0, at - t, y1)
            split_leaf(at + t, y0, x1, y1)
        else:
            walls.append((x0, at - t, x1, at + t))
            doors.append((d, at - t, d + door_w, at + t))
            split_leaf(x0, y0, x1, at - t)
            split_leaf(x0, at + t, x1, y1)
        return True

    split_leaf(w, w, W - w, H - w)

    furniture = []
    c = a.clearance
    for (x0, y0, x1, y1) in leaves:
        placed = []
        for _ in range(a.furniture):
            fw, fh = rng.uniform(0.3, 1.2), rng.uniform(0.3, 1.2)
            if x1 - x0 < fw + 2 * c or y1 - y0 < fh + 2 * c:
                continue
            fx = rng.uniform(x0 + c, x1 - c - fw)
            fy = rng.uniform(y0 + c, y1 - c - fh)
            box = (fx, fy, fx + fw, fy + fh)
            if all(box[2] + c <= p[0] or p[2] + c <= box[0] or box[3] + c <= p[1] or p[3] + c <= box[1] for p in placed):
                placed.append(box)
        furniture += placed
    return walls, doors, furniture, len(leaves)


def rasterise(a, walls, doors, furniture):
    res = a.resolution
    cols, rows = int(round(a.width / res)), int(round(a.height / res))
    grid = bytearray([FREE]) * (cols * rows)

    def fill(box, value):
        x0, y0, x1, y1 = box
        # A cell belongs to a box when its centre lies inside it (rows counted from the bottom).
        for cy in range(max(0, int(y0 / res - 0.5)), min(rows, int(y1 / res + 0.5) + 1)):
            yc = (cy + 0.5) * res
            if not (y0 <= yc <= y1):
                continue
            r = rows - 1 - cy
            for cx in range(max(0, int(x0 / res - 0.5)), min(cols, int(x1 / res + 0.5) + 1)):
                xc = (cx + 0.5) * res
                if x0 <= xc <= x1:
                    grid[r * cols + cx] = value

    for box in walls:
        fill(box, OCCUPIED)
    for box in doors:
        fill(box, FREE)
    for box in furniture:
        fill(box, OCCUPIED)
    return cols, rows, grid


def main():
    a = parse_args()
    walls, doors, furniture, rooms = generate(a)
    cols, rows, grid = rasterise(a, walls, doors, furniture)
    os.makedirs(a.out, exist_ok=True)
    stem = "office_%d" % a.seed
    pgm, yaml = os.path.join(a.out, stem + ".pgm"), os.path.join(a.out, stem + ".yaml")
    # Written beside and renamed into place, so an interrupted run leaves no half-written map.
    with open(pgm + ".tmp", "wb") as f:
        f.write(b"P5\n%d %d\n255\n" % (cols, rows))
        f.write(bytes(grid))
    with open(yaml + ".tmp", "w") as f:
        f.write("image: %s.pgm\nresolution: %g\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
                "occupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n" % (stem, a.resolution))
    os.replace(pgm + ".tmp", pgm)
    os.replace(yaml + ".tmp", yaml)
    print("%s: %d x %d cells, %d rooms, %d doors, %d furniture blocks" % (yaml, cols, rows, rooms, len(doors), len(furniture)))


if __name__ == "__main__":
    main()
