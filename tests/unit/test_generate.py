"""The seeded map generator (predtransfer/envs/grid/generate.py): its promises, checked by a
breadth-first search written here, not by the generator's networkx."""
from collections import deque

import pytest

from predtransfer.envs.grid import env as grid
from predtransfer.envs.grid import generate as gen


def _path_exists(m: grid.GridMap, avoid_lava: bool) -> bool:
    seen, todo = {m.start}, deque([m.start])
    while todo:
        x, y = todo.popleft()
        if (x, y) == m.goal:
            return True
        for dx, dy in ((1, 0), (-1, 0), (0, 1), (0, -1)):
            nx, ny = x + dx, y + dy
            if not (0 <= nx < m.width and 0 <= ny < m.height) or (nx, ny) in seen:
                continue
            cell = m.cells[ny, nx]
            if cell == grid.WALL or (avoid_lava and cell == grid.LAVA):
                continue
            seen.add((nx, ny))
            todo.append((nx, ny))
    return False


@pytest.mark.parametrize("lava_free", [False, True])
def test_every_generated_map_is_valid_and_its_goal_reachable(lava_free):
    spec = gen.MapSpec(width=30, height=12, lava_free=lava_free)
    for seed in range(25):
        for text in gen.generate_pair(seed, spec):
            m = grid.parse_map(text, f"seed {seed}")  # a user's map's validation
            assert (m.width, m.height) == (30, 12)
            assert (m.cells[0] == grid.WALL).all() and (m.cells[:, -1] == grid.WALL).all()
            assert _path_exists(m, avoid_lava=False)
            if lava_free:
                assert _path_exists(m, avoid_lava=True)
            interior = m.cells[1:-1, 1:-1]
            assert 0.15 <= (interior == grid.WALL).mean() < 0.25  # about the asked density
            assert (m.cells == grid.LAVA).sum() > 0


def test_the_same_seed_gives_the_same_pair_and_the_two_maps_differ():
    spec = gen.MapSpec()
    a, b = gen.generate_pair(7, spec), gen.generate_pair(7, spec)
    assert a == b and a[0] != a[1]
    assert gen.generate_pair(8, spec) != a


def test_the_maps_do_not_depend_on_the_machine():
    """PCG64 through SeedSequence gives the same stream everywhere; this pins seed 7's test
    map's first rows as drawn on the machine that wrote this test (a changed generator shows
    here, and must say so in its commit)."""
    _, test = gen.generate_pair(7, gen.MapSpec())
    assert test.splitlines()[:3] == ["##############################",
                                     "#.....~~~.########..~~~......#",
                                     "#....~~#############..~......#"]


def test_bad_arguments_stop_in_one_line(tmp_path, capsys):
    assert gen.main(["--seed", "1", "--size", "3x12", "--out", str(tmp_path / "x")]) == 2
    assert gen.main(["--seed", "1", "--size", "30by12", "--out", str(tmp_path / "x")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 2 and all(line.startswith("predtransfer.envs.grid.generate: error:")
                                 for line in err)
    assert not (tmp_path / "x").exists()
