#!/usr/bin/env python3
"""Write large MovingAI-format grids for timing the planners on maps bigger than the
32 x 32 benchmarks:

    python3 bench/big_grids.py OUT_DIR

- random512-20.map: 512 x 512, each cell blocked with probability 0.2 (seed 3), like the
  MovingAI `random512-20-*` maps;
- random256-20.map: 256 x 256, the same at seed 5;
- maze255-1.map: a 255 x 255 maze of corridors one cell wide (a depth-first maze, seed 3),
  like the MovingAI `maze512-1-*` maps at half the size.

Standard library only; the same files on every run.
"""

import os
import random
import sys


def write(path, cells):
    with open(path, "w") as f:
        f.write(f"type octile\nheight {len(cells)}\nwidth {len(cells[0])}\nmap\n")
        for row in cells:
            f.write("".join(row) + "\n")


def random_grid(size, p, seed):
    rng = random.Random(seed)
    return [["@" if rng.random() < p else "." for _ in range(size)] for _ in range(size)]


def maze(size, seed):
    rng = random.Random(seed)
    c = [["@"] * size for _ in range(size)]
    c[1][1] = "."
    stack = [(1, 1)]
    while stack:
        x, y = stack[-1]
        nb = [(x + dx, y + dy, dx, dy) for dx, dy in ((2, 0), (-2, 0), (0, 2), (0, -2))
              if 0 < x + dx < size - 1 and 0 < y + dy < size - 1 and c[y + dy][x + dx] == "@"]
        if not nb:
            stack.pop()
            continue
        nx, ny, dx, dy = rng.choice(nb)
        c[y + dy // 2][x + dx // 2] = "."
        c[ny][nx] = "."
        stack.append((nx, ny))
    return c


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    out = sys.argv[1]
    os.makedirs(out, exist_ok=True)
    # The order of the draws matters: each map has its own generator.
    write(os.path.join(out, "random512-20.map"), random_grid(512, 0.2, 3))
    write(os.path.join(out, "maze255-1.map"), maze(255, 3))
    write(os.path.join(out, "random256-20.map"), random_grid(256, 0.2, 5))
    print(f"wrote random512-20.map, maze255-1.map, random256-20.map to {out}")


if __name__ == "__main__":
    main()
