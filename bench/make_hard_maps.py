#!/usr/bin/env python3
"""Regenerate the hard held-out maps in bench/hard/<set>/<name>.toml (8 sets of 3 maps).

    python3 bench/make_hard_maps.py [--rlpath target/release/rlpath] [--out bench/hard] [SET ...]

Maps of every kind, to test whether per-map training (`rlpath train --algo her-sac --map
MAP --seed S`, bench/heldout.py --maps bench/hard) converges on layouts nobody tuned on.
Keep them apart from anything a default is chosen on (bench/maps/, make_heldout_maps.py).
Each map comes from its own `random.Random(seed)`, seed = the set's base + index (1-3), so
adding a set never changes another; a draw is kept once `rlpath check-map --json` says it is
valid (start and goal free, the goal reachable) and, for the sets marked *, the exact
optimum is at least 1.15 x the straight line (1.02 for shapes and robots: the straight line
blocked); otherwise the same stream draws again.
Robot radius 0.25 and goal tolerance 0.5 unless said; obstacles are clipped to the world.

  detour*  (1001-) 20 x 20 or 30 x 20: 2-4 walls (thickness 0.5-1) alternately from the
           bottom and top borders, a serpentine, each leaving a gap of 1.5-3 at its far end;
           start left of the first wall, goal right of the last (maybe mirrored).
  door*    (2001-) 20 x 20: one wall (0.5-1 thick) across the whole world, horizontal or
           vertical, with one door whose free width for the robot centre (door - 2 x radius)
           is 0.3-0.6, 1-3 from one end of the wall; start and goal on opposite sides, both
           in the half away from the door; 0-3 blocks (0.5-2) at least 2.5 from the door.
  cup*     (3001-) 20 x 20: a U of three rectangles (0.5-1 thick, inside 4-7 wide, 4-8
           deep) opening towards the start, the straight line from start to goal running
           into it and through its back wall (a local minimum); goal 0.8-3 behind the back
           wall; 0-2 blocks (0.5-2) away from the cup.
  spiral*  (4001-) 20 x 20 or 24 x 24: a rectangular spiral wall of 2-3 turns (corridor
           1.5-2.5 wide between the wall faces, walls 0.5-0.8 thick); goal in its innermost
           room, start outside it.
  rooms    `rlpath gen-maps --family rooms --split test --seed 7101 --count 3`, maps
           copied as rooms-1..3 (content kept, the command in a comment at the top).
  clutter  likewise, `--family clutter --split test --seed 7102`.
  shapes   (5001-) 40 x 12, 12 x 30 and 30 x 30: 5-10 random rectangles as in
           make_heldout_maps.py (3-8 by 1-2.5, scaled by sqrt(area / 400), at most 0.75
           of the side they lie along); start and goal at least 0.6 x the long side apart.
  robots   (6001-) 20 x 20: robots-1 robot radius 0.6 in a city of blocks (1.5-3.5) with
           streets 1.5-2 wide (some closed, some blocks left out), start and goal on
           street crossings at least 14 apart, in different streets both ways; robots-2 robot radius 0.1, two walls across
           the world with slits 0.45-0.55 wide (two each) and one 2-wide opening at an end,
           kept only if the optimum with the slits closed is at least 1.1 x longer (the
           shortest path goes through slits); robots-3 goal tolerance 0.25, otherwise as
           make_heldout_maps.py.

Prints one line per map: file, start, goal, optimal length, optimal / straight line. The
rooms and clutter copies depend on rlpath's generator (same version, same maps).
Standard library only.
"""

import argparse
import json
import math
import os
import random
import subprocess
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))

BASE = {"detour": 1000, "door": 2000, "cup": 3000, "spiral": 4000, "shapes": 5000, "robots": 6000}
GEN_MAPS = {"rooms": 7101, "clutter": 7102}
SETS = ["detour", "door", "cup", "spiral", "rooms", "clutter", "shapes", "robots"]
HARD = {"detour", "door", "cup", "spiral"}  # optimal >= 1.15 x straight line
BLOCKED = {"shapes", "robots"}  # optimal >= 1.02 x straight line: the straight line blocked
COUNT = 3


class Map:
    def __init__(self, width, height, start, goal, obstacles, robot_radius=0.25, goal_tolerance=0.5):
        self.width, self.height = float(width), float(height)
        self.start, self.goal = start, goal
        self.obstacles = obstacles  # (x0, y0, x1, y1)
        self.robot_radius, self.goal_tolerance = robot_radius, goal_tolerance

    def transformed(self, k):
        """One of the square's symmetries: bit 0 mirrors x, bit 1 mirrors y, bit 2 swaps x
        and y (square worlds only)."""
        w, h = self.width, self.height

        def pt(p):
            x, y = p
            if k & 1:
                x = w - x
            if k & 2:
                y = h - y
            if k & 4:
                x, y = y, x
            return (x, y)

        def rect(o):
            a, b = pt(o[:2]), pt(o[2:])
            return (min(a[0], b[0]), min(a[1], b[1]), max(a[0], b[0]), max(a[1], b[1]))

        assert not (k & 4) or w == h
        return Map(w, h, pt(self.start), pt(self.goal), [rect(o) for o in self.obstacles],
                   self.robot_radius, self.goal_tolerance)


def r2(v):
    return round(float(v), 2) + 0.0  # + 0.0: no "-0.0"


def toml(name, m, comment):
    t = "".join(f"# {line}\n" for line in comment.splitlines())
    t += (
        f'name = "{name}"\nwidth = {r2(m.width)}\nheight = {r2(m.height)}\n'
        f"robot_radius = {m.robot_radius}\ngoal_tolerance = {m.goal_tolerance}\n"
        f"start = [{r2(m.start[0])}, {r2(m.start[1])}]\ngoal = [{r2(m.goal[0])}, {r2(m.goal[1])}]\n"
    )
    for o in m.obstacles:
        x0, y0 = r2(max(0.0, o[0])), r2(max(0.0, o[1]))
        x1, y1 = r2(min(m.width, o[2])), r2(min(m.height, o[3]))
        if x1 > x0 and y1 > y0:
            t += f"\n[[obstacles]]\nmin = [{x0}, {y0}]\nmax = [{x1}, {y1}]\n"
    return t


def rect_point_distance(o, p):
    dx = max(o[0] - p[0], 0.0, p[0] - o[2])
    dy = max(o[1] - p[1], 0.0, p[1] - o[3])
    return math.hypot(dx, dy)


def overlaps(a, b, margin=0.0):
    return (a[0] - margin < b[2] and b[0] - margin < a[2]
            and a[1] - margin < b[3] and b[1] - margin < a[3])


def small_blocks(rnd, n, w, h, keep_clear, points, lo=0.5, hi=2.0):
    """n random blocks lo-hi a side, none overlapping a keep_clear rectangle and none within
    1.5 of a point (start, goal); gives up on a block after 100 tries."""
    out = []
    for _ in range(n):
        for _ in range(100):
            bw, bh = rnd.uniform(lo, hi), rnd.uniform(lo, hi)
            x, y = rnd.uniform(0, w - bw), rnd.uniform(0, h - bh)
            b = (x, y, x + bw, y + bh)
            if any(overlaps(b, k) for k in keep_clear):
                continue
            if any(rect_point_distance(b, p) < 1.5 for p in points):
                continue
            out.append(b)
            break
    return out


# --- the sets ---------------------------------------------------------------------------

def draw_detour(rnd):
    w, h = rnd.choice([20.0, 30.0]), 20.0
    n = rnd.randint(2, 4)
    t = rnd.uniform(0.5, 1.0)
    first, last = rnd.uniform(3.0, 5.0), rnd.uniform(w - 5.0 - t, w - 3.0 - t)
    step = (last - first) / (n - 1)
    xs = [first + i * step + (rnd.uniform(-0.4, 0.4) if 0 < i < n - 1 else 0.0) for i in range(n)]
    from_bottom = rnd.random() < 0.5
    obstacles = []
    for i, x in enumerate(xs):
        gap = rnd.uniform(1.5, 3.0)
        if (i % 2 == 0) == from_bottom:
            obstacles.append((x, 0.0, x + t, h - gap))
        else:
            obstacles.append((x, gap, x + t, h))
    start = (rnd.uniform(0.8, xs[0] - 1.0), rnd.uniform(0.8, h - 0.8))
    goal = (rnd.uniform(xs[-1] + t + 1.0, w - 0.8), rnd.uniform(0.8, h - 0.8))
    m = Map(w, h, start, goal, obstacles)
    return m.transformed(rnd.randint(0, 1)), f"{n} walls"


def draw_door(rnd):
    w = h = 20.0
    r = 0.25
    xw, t = rnd.uniform(8.0, 11.0), rnd.uniform(0.5, 1.0)
    free = rnd.uniform(0.3, 0.6)
    lo = r2(rnd.uniform(1.0, 3.0))
    hi = r2(lo + free + 2 * r)
    xw, t = r2(xw), r2(t)
    wall = [(xw, 0.0, xw + t, lo), (xw, hi, xw + t, h)]
    start = (rnd.uniform(1.0, xw - 2.0), rnd.uniform(9.0, 19.0))
    goal = (rnd.uniform(xw + t + 2.0, 19.0), rnd.uniform(9.0, 19.0))
    door_centre = (xw + t / 2, (lo + hi) / 2)
    near_door = (door_centre[0] - 2.5, door_centre[1] - 2.5, door_centre[0] + 2.5, door_centre[1] + 2.5)
    blocks = small_blocks(rnd, rnd.randint(0, 3), w, h, [near_door, (xw - 0.6, 0, xw + t + 0.6, h)],
                          [start, goal])
    m = Map(w, h, start, goal, wall + blocks)
    return m.transformed(rnd.randint(0, 7)), f"door free width {hi - lo - 2 * r:.2f}, {len(blocks)} block{'s' * (len(blocks) != 1)}"


def draw_cup(rnd):
    w = h = 20.0
    t = rnd.uniform(0.5, 1.0)
    half = rnd.uniform(2.0, 3.5)  # inside half-width
    depth = rnd.uniform(4.0, 8.0)  # outside, along the line
    xb = rnd.uniform(12.0, 15.5)  # back wall's inner face
    yc = rnd.uniform(half + t + 2.0, h - half - t - 2.0)
    x_open = xb - depth + t
    if x_open < 4.0:
        return None, ""
    cup = [
        (xb, yc - half - t, xb + t, yc + half + t),  # back
        (x_open, yc + half, xb, yc + half + t),  # arms
        (x_open, yc - half - t, xb, yc - half),
    ]
    band = (yc - half + 0.6, yc + half - 0.6)
    start = (rnd.uniform(1.0, x_open - 2.5), rnd.uniform(*band))
    goal = (rnd.uniform(xb + t + 0.8, min(xb + t + 3.0, w - 0.6)), rnd.uniform(*band))
    keep = (x_open - 1.0, yc - half - t - 1.0, xb + t + 1.0, yc + half + t + 1.0)
    blocks = small_blocks(rnd, rnd.randint(0, 2), w, h, [keep], [start, goal])
    m = Map(w, h, start, goal, cup + blocks)
    return m.transformed(rnd.randint(0, 7)), f"inside {2 * half:.1f} wide, {depth:.1f} deep, {len(blocks)} block{'s' * (len(blocks) != 1)}"


def draw_spiral(rnd):
    w = rnd.choice([20.0, 24.0])
    turns = rnd.randint(2, 3)
    c, t = rnd.uniform(1.5, 2.5), rnd.uniform(0.5, 0.8)
    p = c + t  # pitch: wall centre to wall centre
    size = (2 * turns - 1) * p + rnd.uniform(0.6, 1.2) * p  # the outer segments' length
    spare = w - size - t
    if spare < 4.0:  # room for a start outside (3) and a way round (1)
        return None, ""
    ox = rnd.uniform(1.0 + t / 2, w - size - t / 2 - 1.0)
    oy = rnd.uniform(1.0 + t / 2, w - size - t / 2 - 1.0)
    # the wall's centre line: right, up, left, down, ... lengths L, L, L, L-p, L-p, L-2p, ...
    pts = [(ox, oy)]
    dirs = [(1, 0), (0, 1), (-1, 0), (0, -1)]
    for i in range(4 * turns):
        length = size - p * max(0, (i - 1) // 2)
        d = dirs[i % 4]
        x, y = pts[-1]
        pts.append((x + d[0] * length, y + d[1] * length))
    walls = []
    for a, b in zip(pts, pts[1:]):
        walls.append((min(a[0], b[0]) - t / 2, min(a[1], b[1]) - t / 2,
                      max(a[0], b[0]) + t / 2, max(a[1], b[1]) + t / 2))
    inner = pts[-4:]
    goal = ((min(q[0] for q in inner) + max(q[0] for q in inner)) / 2,
            (min(q[1] for q in inner) + max(q[1] for q in inner)) / 2)
    box = (ox - t / 2 - 0.8, oy - t / 2 - 0.8, ox + size + t / 2 + 0.8, oy + size + t / 2 + 0.8)
    while True:
        start = (rnd.uniform(0.6, w - 0.6), rnd.uniform(0.6, w - 0.6))
        if rect_point_distance(box, start) > 0:
            break
    m = Map(w, w, start, goal, walls)
    return m.transformed(rnd.randint(0, 7)), f"{turns} turns, corridor {c:.2f}"


def random_rects(rnd, n, w, h, scale=1.0):
    out = []
    for _ in range(n):
        if rnd.random() < 0.5:
            rw, rh = min(rnd.uniform(3, 8) * scale, 0.75 * w), rnd.uniform(1, 2.5) * scale
        else:
            rw, rh = rnd.uniform(1, 2.5) * scale, min(rnd.uniform(3, 8) * scale, 0.75 * h)
        x, y = rnd.uniform(0, w - rw), rnd.uniform(0, h - rh)
        out.append((x, y, x + rw, y + rh))
    return out


def random_point(rnd, w, h, margin=0.5):
    return (rnd.uniform(margin, w - margin), rnd.uniform(margin, h - margin))


def draw_shapes(rnd, index):
    w, h = [(40.0, 12.0), (12.0, 30.0), (30.0, 30.0)][index - 1]
    obstacles = random_rects(rnd, rnd.randint(5, 10), w, h, math.sqrt(w * h / 400))
    start, goal = random_point(rnd, w, h), random_point(rnd, w, h)
    if math.dist(start, goal) < 0.6 * max(w, h):
        return None, ""
    return Map(w, h, start, goal, obstacles), f"{len(obstacles)} rectangles"


def city_axis(rnd, size):
    """Street and block intervals along one axis: streets 1.5-2 wide (the borders' too),
    blocks 1.5-3.5; returns (blocks, street centres)."""
    blocks, streets = [], []
    pos = rnd.uniform(1.5, 2.0)
    streets.append(pos / 2)
    while True:
        b, g = rnd.uniform(1.5, 3.5), rnd.uniform(1.5, 2.0)
        if pos + b + g > size:
            break
        blocks.append([pos, pos + b])
        streets.append(pos + b + g / 2)
        pos += b + g
    # stretch the last block so that the last street (against the border) is 1.5-2 wide
    g_last = size - blocks[-1][1]
    if g_last > 2.0:
        blocks[-1][1] = size - rnd.uniform(1.5, 2.0)
        streets[-1] = (blocks[-1][1] + size) / 2
    return blocks, streets


def draw_robots(rnd, index):
    w = h = 20.0
    if index == 1:
        bx, sx = city_axis(rnd, w)
        by, sy = city_axis(rnd, h)
        cells = {(i, j): [bx[i][0], by[j][0], bx[i][1], by[j][1]] for i in range(len(bx)) for j in range(len(by))}
        for (i, j), c in cells.items():  # close a street here and there
            if i + 1 < len(bx) and rnd.random() < 0.2:
                c[2] = bx[i + 1][0]
            elif j + 1 < len(by) and rnd.random() < 0.2:
                c[3] = by[j + 1][0]
        for key in rnd.sample(sorted(cells), rnd.randint(0, 2)):  # a square or two
            del cells[key]
        start, goal = (rnd.choice(sx), rnd.choice(sy)), (rnd.choice(sx), rnd.choice(sy))
        if math.dist(start, goal) < 14 or start[0] == goal[0] or start[1] == goal[1]:
            return None, ""
        m = Map(w, h, start, goal, [tuple(c) for c in cells.values()], robot_radius=0.6)
        return m.transformed(rnd.randint(0, 7)), f"radius 0.6, {len(cells)} blocks, {len(bx)} x {len(by)} grid"
    if index == 2:
        walls, closed = [], []
        xs = [rnd.uniform(5.5, 7.5), rnd.uniform(12.0, 14.0)]
        open_low = rnd.random() < 0.5
        for k, x in enumerate(xs):
            t = rnd.uniform(0.5, 1.0)
            low = open_low == (k == 0)  # the wide openings at opposite ends
            a, b = (2.0, h) if low else (0.0, h - 2.0)  # the wall spans a..b
            s1 = rnd.uniform(4.0, 9.5)
            s2 = rnd.uniform(s1 + 2.5, 16.0)
            cuts = [a]
            for s in (s1, s2):
                sw = rnd.uniform(0.45, 0.55)
                cuts += [s, s + sw]
            cuts.append(b)
            for lo, hi in zip(cuts[0::2], cuts[1::2]):
                walls.append((x, lo, x + t, hi))
            closed.append((x, a, x + t, b))
        start = (rnd.uniform(0.8, xs[0] - 1.5), rnd.uniform(5.0, 15.0))
        goal = (rnd.uniform(xs[1] + 2.5, w - 0.8), rnd.uniform(5.0, 15.0))
        m = Map(w, h, start, goal, walls, robot_radius=0.1)
        k = rnd.randint(0, 7)
        return m.transformed(k), Map(w, h, start, goal, closed, robot_radius=0.1).transformed(k)
    if index == 3:
        obstacles = random_rects(rnd, rnd.randint(6, 9), w, h)
        start, goal = random_point(rnd, w, h), random_point(rnd, w, h)
        if math.dist(start, goal) < 14:
            return None, ""
        return Map(w, h, start, goal, obstacles, goal_tolerance=0.25), "goal tolerance 0.25"


# --- drawing and checking ---------------------------------------------------------------

def check(rlpath, path):
    r = subprocess.run([rlpath, "check-map", "--json", path], capture_output=True, text=True)
    try:
        return json.loads(r.stdout)
    except json.JSONDecodeError:
        return {"valid": False, "error": r.stderr.strip()}


def report(path, info, note=""):
    ratio = info["optimal_length"] / info["straight_line_length"]
    print(f"{os.path.relpath(path)}: start {tuple(info['start'])}, goal {tuple(info['goal'])}, "
          f"optimal {info['optimal_length']:.3f}, optimal/straight {ratio:.3f}" + (f" ({note})" if note else ""),
          flush=True)


def make(set_name, index, rlpath, out_dir):
    seed = BASE[set_name] + index
    rnd = random.Random(seed)
    name = f"{set_name}-{index}"
    path = os.path.join(out_dir, f"{name}.toml")
    comment = f"Hard held-out map, drawn by bench/make_hard_maps.py: set {set_name}, seed {seed}."
    for attempt in range(1, 10001):
        if set_name in ("shapes", "robots"):
            m, note = globals()[f"draw_{set_name}"](rnd, index)
        else:
            m, note = globals()[f"draw_{set_name}"](rnd)
        if m is None:
            continue
        with open(path, "w") as f:
            f.write(toml(name, m, comment))
        info = check(rlpath, path)
        if not info.get("valid"):
            continue
        ratio = info["optimal_length"] / info["straight_line_length"]
        if set_name in HARD and ratio < 1.15:
            continue
        if set_name in BLOCKED and ratio < 1.02:
            continue
        if set_name == "robots" and index == 2:
            closed = note
            with tempfile.TemporaryDirectory() as tmp:
                p2 = os.path.join(tmp, "closed.toml")
                with open(p2, "w") as f:
                    f.write(toml(name, closed, comment))
                info2 = check(rlpath, p2)
            if not info2.get("valid") or info2["optimal_length"] < 1.1 * info["optimal_length"]:
                continue
            note = (f"radius 0.1, slits closed: optimal {info2['optimal_length']:.3f} "
                    f"({info2['optimal_length'] / info['optimal_length']:.2f} x)")
        report(path, info, f"{note}; draw {attempt}")
        return
    raise SystemExit(f"{path}: no valid draw in 10000 tries")


def copy_family(set_name, rlpath, out_dir):
    seed = GEN_MAPS[set_name]
    cmd = ["gen-maps", "--family", set_name, "--split", "test", "--seed", str(seed),
           "--count", str(COUNT), "--out"]
    with tempfile.TemporaryDirectory() as tmp:
        gen = os.path.join(tmp, "maps")
        subprocess.run([rlpath, *cmd, gen], check=True, capture_output=True, text=True)
        files = sorted(f for f in os.listdir(gen) if f.endswith(".toml") and f != "family.toml")
        assert len(files) == COUNT, files
        for i, f in enumerate(files, 1):
            old = f[:-len(".toml")]
            name = f"{set_name}-{i}"
            with open(os.path.join(gen, f)) as fh:
                text = fh.read()
            head = (f"# Hard held-out map, copied by bench/make_hard_maps.py: set {set_name}, map {i - 1} "
                    f"({old}) of\n# `rlpath {' '.join(cmd)} DIR`, renamed {name}; otherwise as generated.\n")
            lines = [f'name = "{name}"' if ln.startswith("name = ") else ln for ln in text.splitlines()]
            path = os.path.join(out_dir, f"{name}.toml")
            with open(path, "w") as fh:
                fh.write(head + "\n".join(lines) + "\n")
            info = check(rlpath, path)
            if not info.get("valid"):
                raise SystemExit(f"{path}: check-map says invalid: {info.get('error')}")
            report(path, info, f"was {old}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rlpath", default=os.path.join(HERE, "..", "target", "release", "rlpath"))
    ap.add_argument("--out", default=os.path.join(HERE, "hard"))
    ap.add_argument("sets", nargs="*", metavar="SET", help=f"which sets (default all): {', '.join(SETS)}")
    args = ap.parse_args()
    for s in args.sets:
        if s not in SETS:
            ap.error(f"unknown set {s!r}: {', '.join(SETS)}")
    for s in args.sets or SETS:
        out_dir = os.path.join(args.out, s)
        os.makedirs(out_dir, exist_ok=True)
        for f in os.listdir(out_dir):  # no stale maps of an earlier version
            if f.endswith(".toml"):
                os.remove(os.path.join(out_dir, f))
        if s in GEN_MAPS:
            copy_family(s, args.rlpath, out_dir)
        else:
            for i in range(1, COUNT + 1):
                make(s, i, args.rlpath, out_dir)


if __name__ == "__main__":
    main()
