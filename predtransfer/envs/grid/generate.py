"""Seeded generator of train/test grid-world map pairs, in the shipped text format (.#~GS).

    python -m predtransfer.envs.grid.generate --seed 7 --size 30x12 --out DIR

writes DIR/train.txt and DIR/test.txt (and, with --pairs N, DIR/pair-<seed>/... for N seeds
from --seed on); never inside the package, never over a file git tracks, and over an existing
map only with --force, every target checked before the first map is written. Each map: a wall
border; interior walls as straight segments until about
``wall_density`` of the interior is wall; ``lava_pools`` pools grown cell by cell to
``pool_size`` cells from random seeds; start and goal on open cells at least half the map's
width apart. The goal is always reachable from the start (networkx, over non-wall cells); with
``lava_free`` a path avoiding lava must exist too. A draw that fails is redrawn from the same
stream (up to MAX_TRIES), so the same seed gives the same maps on every machine (numpy's
PCG64 generator, seeded through SeedSequence: its streams are fixed across platforms and
versions). The two maps of a pair come from independent child streams of the seed, with the
same parameters: the same kind of world, a different layout. Every map passes the validation
a user's map passes (env.parse_map).
"""
import argparse
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import networkx as nx
import numpy as np

from ...errors import InputError, exit_status
from . import env as grid

MAX_TRIES = 1000
# The largest map side: a 300x300 map has 90,000 cells, a tabular task of 90,000 states whose
# runs take minutes and whose model-based tables take gigabytes; beyond that, a map is not a
# quick draw of this generator's. (A hand-written map may be larger: env.parse_map's limit.)
MAX_SIDE = 300
PACKAGE = Path(__file__).resolve().parents[2]  # predtransfer/: the generator never writes there
# The most lava a map may ask for, as a share of the open interior: more cannot leave room for
# the start, the goal and a way between them.
MAX_LAVA_SHARE = 0.5


@dataclass(frozen=True)
class MapSpec:
    width: int = 30
    height: int = 12
    wall_density: float = 0.15   # fraction of interior cells that are wall (about)
    lava_pools: int = 4
    pool_size: int = 5           # cells per pool
    lava_free: bool = False      # a lava-free path from start to goal must exist

    def check(self) -> None:
        if self.width < 5 or self.height < 5:
            raise InputError("--size", f"must be at least 5x5, got {self.width}x{self.height}")
        if self.width > MAX_SIDE or self.height > MAX_SIDE:
            raise InputError("--size", f"at most {MAX_SIDE}x{MAX_SIDE} (a larger map is a task "
                             f"too large to learn here), got {self.width}x{self.height}")
        if not 0 <= self.wall_density < 0.6:
            raise InputError("--wall-density", f"must be in [0, 0.6), got {self.wall_density}")
        if self.lava_pools < 0:
            raise InputError("--lava-pools", f"must be >= 0, got {self.lava_pools}")
        if self.pool_size < 1:
            raise InputError("--pool-size", f"must be >= 1, got {self.pool_size}")
        room = int(MAX_LAVA_SHARE * (1 - self.wall_density) * (self.width - 2) * (self.height - 2))
        if self.lava_pools * self.pool_size > room:
            raise InputError("--lava-pools", f"{self.lava_pools} pools of {self.pool_size} cells "
                             f"cannot fit: a {self.width}x{self.height} map at wall density "
                             f"{self.wall_density:g} has room for {room} lava cells")


def _graph(cells, avoid_lava):
    h, w = cells.shape
    g = nx.Graph()
    for y in range(h):
        for x in range(w):
            if cells[y, x] == grid.WALL or (avoid_lava and cells[y, x] == grid.LAVA):
                continue
            g.add_node((x, y))
            for dx, dy in ((1, 0), (0, 1)):
                nx_, ny_ = x + dx, y + dy
                if nx_ < w and ny_ < h and cells[ny_, nx_] != grid.WALL and not (
                        avoid_lava and cells[ny_, nx_] == grid.LAVA):
                    g.add_edge((x, y), (nx_, ny_))
    return g


def _draw(rng, spec: MapSpec):
    """One candidate map: element codes, start, goal (or None if this draw fails)."""
    h, w = spec.height, spec.width
    cells = np.full((h, w), grid.OPEN, np.int64)
    cells[0, :] = cells[-1, :] = cells[:, 0] = cells[:, -1] = grid.WALL
    interior = (h - 2) * (w - 2)
    while (cells[1:-1, 1:-1] == grid.WALL).sum() < spec.wall_density * interior:
        horizontal = rng.random() < 0.5
        length = int(rng.integers(2, max(3, (w if horizontal else h) // 2)))
        x, y = int(rng.integers(1, w - 1)), int(rng.integers(1, h - 1))
        for k in range(length):
            cx, cy = (x + k, y) if horizontal else (x, y + k)
            if 0 < cx < w - 1 and 0 < cy < h - 1:
                cells[cy, cx] = grid.WALL
    for _ in range(spec.lava_pools):
        open_cells = np.argwhere(cells == grid.OPEN)
        if len(open_cells) == 0:
            return None  # walls and lava took every cell: redraw
        y, x = open_cells[int(rng.integers(len(open_cells)))]
        pool = [(int(x), int(y))]
        cells[y, x] = grid.LAVA
        while len(pool) < spec.pool_size:
            px, py = pool[int(rng.integers(len(pool)))]
            dx, dy = ((1, 0), (-1, 0), (0, 1), (0, -1))[int(rng.integers(4))]
            qx, qy = px + dx, py + dy
            if cells[qy, qx] == grid.OPEN:
                cells[qy, qx] = grid.LAVA
                pool.append((qx, qy))
            elif all(cells[py + ey, px + ex] != grid.OPEN
                     for _, (ex, ey) in zip(range(4), ((1, 0), (-1, 0), (0, 1), (0, -1)))):
                break  # boxed in: a smaller pool
    open_cells = [tuple(int(v) for v in c[::-1]) for c in np.argwhere(cells == grid.OPEN)]
    if len(open_cells) < 2:
        return None
    start = open_cells[int(rng.integers(len(open_cells)))]
    far = [c for c in open_cells if abs(c[0] - start[0]) + abs(c[1] - start[1]) >= w // 2]
    if not far:
        return None
    goal = far[int(rng.integers(len(far)))]
    cells[goal[1], goal[0]] = grid.GOAL
    if not nx.has_path(_graph(cells, False), start, goal):
        return None
    if spec.lava_free and not nx.has_path(_graph(cells, True), start, goal):
        return None
    return cells, start, goal


def map_text(cells, start, goal) -> str:
    chars = {grid.OPEN: ".", grid.WALL: "#", grid.LAVA: "~", grid.GOAL: "G"}
    rows = [[chars[int(c)] for c in row] for row in cells]
    rows[start[1]][start[0]] = "S"
    return "\n".join("".join(r) for r in rows) + "\n"


def generate_map(rng, spec: MapSpec) -> str:
    for _ in range(MAX_TRIES):
        drawn = _draw(rng, spec)
        if drawn is not None:
            text = map_text(*drawn)
            grid.parse_map(text, "generated")  # the validation a user's map gets
            return text
    raise InputError("map generator", f"no valid map in {MAX_TRIES} draws for {spec}: "
                     "lower --wall-density or the lava")


def generate_pair(seed: int, spec: MapSpec) -> tuple:
    """(train map text, test map text) of a seed."""
    spec.check()
    train, test = np.random.SeedSequence(seed).spawn(2)
    return (generate_map(np.random.default_rng(train), spec),
            generate_map(np.random.default_rng(test), spec))


def write_pair(seed: int, spec: MapSpec, out: Path) -> tuple:
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    paths = out / "train.txt", out / "test.txt"
    for path, text in zip(paths, generate_pair(seed, spec)):
        path.write_text(text)
    return paths


def _tracked(path: Path) -> bool:
    """Whether git tracks ``path`` (False outside a checkout or without git)."""
    try:
        return subprocess.run(["git", "-C", str(path.parent), "ls-files", "--error-unmatch",
                               path.name], capture_output=True).returncode == 0
    except OSError:
        return False


def check_target(out: Path, force: bool) -> None:
    """InputError unless a pair may be written into the folder ``out``: not a file, not inside
    the package, and its train.txt and test.txt new (or, with ``force``, untracked)."""
    where = f"--out {out}"
    if out.exists() and not out.is_dir():
        raise InputError(where, "is a file: give a folder (the maps are FOLDER/train.txt and "
                         "FOLDER/test.txt)")
    resolved = out.resolve()
    if resolved == PACKAGE or PACKAGE in resolved.parents:
        raise InputError(where, f"lies inside the package ({PACKAGE}), whose maps are the "
                         "paper's: write generated maps elsewhere")
    for name in ("train.txt", "test.txt"):
        path = resolved / name
        if path.exists() and _tracked(path):
            raise InputError(where, f"{path} is a file git tracks: it is never replaced")
        if path.exists() and not force:
            raise InputError(where, f"{path} exists: it is kept (--force replaces it)")


def _size(text: str) -> tuple:
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise InputError("--size", f"must be WIDTHxHEIGHT, e.g. 30x12, got {text!r}") from None
    return w, h


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m predtransfer.envs.grid.generate",
                                 description="Write a seeded train/test pair of grid maps.")
    ap.add_argument("--seed", type=int, required=True)
    ap.add_argument("--size", default="30x12", help="WIDTHxHEIGHT (default 30x12)")
    ap.add_argument("--wall-density", type=float, default=MapSpec.wall_density)
    ap.add_argument("--lava-pools", type=int, default=MapSpec.lava_pools)
    ap.add_argument("--pool-size", type=int, default=MapSpec.pool_size)
    ap.add_argument("--lava-free", action="store_true",
                    help="require a path from start to goal that avoids lava")
    ap.add_argument("--pairs", type=int, default=1,
                    help="N pairs, seeds --seed .. --seed+N-1, into OUT/pair-<seed>/")
    ap.add_argument("--out", required=True, help="the folder the maps go in (not inside the "
                    "package; an existing map is kept unless --force)")
    ap.add_argument("--force", action="store_true",
                    help="replace maps already there (never a file git tracks)")
    args = ap.parse_args(argv)

    def body():
        if args.seed < 0:
            raise InputError("--seed", f"must be >= 0, got {args.seed}")
        if args.pairs < 1:
            raise InputError("--pairs", f"must be >= 1, got {args.pairs}")
        w, h = _size(args.size)
        spec = MapSpec(w, h, args.wall_density, args.lava_pools, args.pool_size, args.lava_free)
        spec.check()
        seeds = range(args.seed, args.seed + args.pairs)
        outs = [Path(args.out) / f"pair-{seed}" if args.pairs > 1 else Path(args.out)
                for seed in seeds]
        for out in outs:  # every target checked before the first map is written
            check_target(out, args.force)
        for seed, out in zip(seeds, outs):
            paths = write_pair(seed, spec, out)
            print(f"seed {seed}: {paths[0]}, {paths[1]}")

    return exit_status("predtransfer.envs.grid.generate", body)


if __name__ == "__main__":
    sys.exit(main())
