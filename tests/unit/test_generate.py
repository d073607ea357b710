"""The seeded map generator (predtransfer/envs/grid/generate.py): its promises, checked by a
breadth-first search written here, not by the generator's networkx."""
import subprocess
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


@pytest.mark.parametrize("args, says", [
    (["--pairs", "0"], "--pairs: must be >= 1"),
    (["--pairs", "-3"], "--pairs: must be >= 1"),
    (["--lava-pools", "100"], "cannot fit"),
    (["--pool-size", "0"], "--pool-size: must be >= 1"),
    (["--size", "5000x5000"], f"at most {gen.MAX_SIDE}x{gen.MAX_SIDE}"),
])
def test_each_argument_out_of_range_stops_in_one_line_naming_it(tmp_path, capsys, args, says):
    assert gen.main(["--seed", "1", *args, "--out", str(tmp_path / "x")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and says in err[0], err
    assert not (tmp_path / "x").exists()


def test_the_most_lava_that_fits_is_drawn():
    """The fit check refuses only what cannot fit: the largest amount it accepts is drawn."""
    room = int(gen.MAX_LAVA_SHARE * 64)
    full = gen.MapSpec(10, 10, 0.0, room, 1)
    full.check()
    assert gen.generate_pair(3, full)[0].count("~") == room
    with pytest.raises(gen.InputError, match="cannot fit"):
        gen.MapSpec(10, 10, 0.0, room + 1, 1).check()


def test_the_generator_never_replaces_a_map(tmp_path, capsys):
    """An existing map is kept (one line, nothing written) unless --force; a file as --out and
    a folder inside the package (the paper's own maps) are refused."""
    out = tmp_path / "maps"
    assert gen.main(["--seed", "1", "--out", str(out)]) == 0
    before = (out / "train.txt").read_text()
    assert gen.main(["--seed", "2", "--out", str(out)]) == 2
    assert "exists: it is kept" in capsys.readouterr().err
    assert (out / "train.txt").read_text() == before
    assert gen.main(["--seed", "2", "--out", str(out), "--force"]) == 0
    assert (out / "train.txt").read_text() != before
    assert gen.main(["--seed", "1", "--out", str(out / "train.txt")]) == 2
    assert "is a file" in capsys.readouterr().err
    shipped = gen.PACKAGE / "envs" / "grid" / "maps"
    text = (shipped / "train.txt").read_text()
    for target in (shipped, gen.PACKAGE):
        assert gen.main(["--seed", "7", "--out", str(target), "--force"]) == 2
        assert "inside the package" in capsys.readouterr().err
    assert (shipped / "train.txt").read_text() == text


def test_a_file_git_tracks_is_never_replaced(tmp_path, capsys):
    """Outside the package too: --force does not replace a tracked map."""
    subprocess.run(["git", "init", "-q", str(tmp_path)], check=True)
    assert gen.main(["--seed", "1", "--out", str(tmp_path)]) == 0
    subprocess.run(["git", "-C", str(tmp_path), "add", "train.txt"], check=True)
    before = (tmp_path / "train.txt").read_text()
    assert gen.main(["--seed", "2", "--out", str(tmp_path), "--force"]) == 2
    assert "git tracks" in capsys.readouterr().err
    assert (tmp_path / "train.txt").read_text() == before
