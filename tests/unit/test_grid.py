"""The grid world's tables against values worked out by hand (Section III-A), and its map
parser against malformed and arbitrary input."""
import tempfile
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from predtransfer.envs.grid import domain
from predtransfer.envs.grid import env as grid
from predtransfer.errors import InputError
from tests.helpers import REWARDS

# y grows downwards; actions up, down, left, right; s = y * width + x
TINY = """\
####
#SG#
#~.#
####
"""


UP, DOWN, LEFT, RIGHT = range(4)


def test_tables_of_a_tiny_map_with_an_absorbing_goal():
    env = grid.compile_grid(grid.parse_map(TINY, "tiny"), REWARDS, "absorbing")
    start, goal, lava, below_goal = 1 * 4 + 1, 1 * 4 + 2, 2 * 4 + 1, 2 * 4 + 2
    assert env.start == start
    assert env.next_state[start].tolist() == [start, lava, start, goal]  # walls: no move
    assert env.reward[start].tolist() == [-0.1, -1.0, -0.1, 10.0]
    assert env.next_state[lava].tolist() == [start, lava, lava, below_goal]
    assert env.reward[lava].tolist() == [-0.01, -0.1, -0.1, -0.01]
    assert env.terminal.nonzero()[0].tolist() == [goal]
    assert env.coords[below_goal].tolist() == [2, 2]
    # d = sum over (up, down, left, right) of element * 4^k; wall 1, lava 2, goal 3, open 0
    assert env.agent_state[start] == 1 * 1 + 2 * 4 + 1 * 16 + 3 * 64
    assert env.agent_state[below_goal] == 3 * 1 + 1 * 4 + 2 * 16 + 1 * 64
    assert env.pair[env.agent_state[start], RIGHT] == env.agent_state[start] * 4 + RIGHT


def test_outside_the_map_senses_and_acts_as_wall():
    env = grid.compile_grid(grid.parse_map("S.G\n", "open"), REWARDS)
    assert env.next_state[0].tolist() == [0, 0, 0, 1]
    assert env.reward[0].tolist() == [-0.1, -0.1, -0.1, -0.01]
    assert env.agent_state[0] == 1 * 1 + 1 * 4 + 1 * 16 + 0 * 64
    assert np.array_equal(env.dims, [1, 3])


def test_the_goal_move_leads_back_to_the_start():
    """The paper's "teleported the agent back to the start state": every move into the goal
    has the start as its s' (reward 10), nothing is terminal, all else as with an absorbing goal."""
    tiny = grid.parse_map(TINY, "tiny")
    env = grid.compile_grid(tiny, REWARDS, "restart")
    absorbing = grid.compile_grid(tiny, REWARDS, "absorbing")
    start, goal, below_goal = 1 * 4 + 1, 1 * 4 + 2, 2 * 4 + 2
    assert env.next_state[start, RIGHT] == start and env.reward[start, RIGHT] == 10.0
    assert env.next_state[below_goal, UP] == start and env.reward[below_goal, UP] == 10.0
    assert not env.terminal.any()
    into_goal = absorbing.next_state == goal
    assert into_goal.sum() > 2  # the two moves above and the goal cell's own moves
    assert (env.next_state[~into_goal] == absorbing.next_state[~into_goal]).all()
    assert (env.reward == absorbing.reward).all()


def test_a_run_compiles_an_edited_map_anew_and_an_unchanged_one_once(tmp_path):
    """The grid domain compiles each map once per process (envs/grid/domain.py): keyed by the
    file's text, so a map edited between runs gets its new tables, and by the rewards."""
    path = tmp_path / "m.txt"
    path.write_text(TINY)
    cond = {"env": {"rewards": REWARDS, "goal": "absorbing"}}
    first = domain._compile(cond, str(path))
    assert domain._compile(cond, str(path)) is first  # unchanged: not compiled again
    path.write_text(TINY.replace("#~.#", "#.~#"))      # lava moves right of the first column
    edited = domain._compile(cond, str(path))
    lava = 2 * 4 + 2
    assert edited.reward[1 * 4 + 2, DOWN] == -1.0 and first.reward[1 * 4 + 2, DOWN] == -0.01
    assert edited.next_state[lava].tolist() == [1 * 4 + 2, lava, 2 * 4 + 1, lava]
    cheaper = {**REWARDS, "lava": -0.5}
    assert domain._compile({"env": {"rewards": cheaper, "goal": "absorbing"}},
                           str(path)).reward[1 * 4 + 2, DOWN] == -0.5


# ------------------------------------------------------------------------------ bad input
BAD_MAPS = {
    "ragged": ("#####\n#S.G#\n###\n", "ragged rows"),
    "unknown": ("#####\n#S?G#\n#####\n", "unknown character '?'"),
    # an editor's byte-order mark, invisible: named as one
    "bom": ("\ufeff#####\n#S.G#\n#####\n", "byte-order mark .BOM, U.FEFF. at line 1, column 1"),
    "nostart": ("#####\n#..G#\n#####\n", "no start"),
    "nogoal": ("#####\n#S..#\n#####\n", "no goal"),
    "unreachable": ("#####\n#S#G#\n#####\n", "unreachable"),
}


@pytest.mark.parametrize("name", BAD_MAPS)
def test_malformed_maps_are_named_with_their_problem(tmp_path, name):
    text, problem = BAD_MAPS[name]
    path = tmp_path / f"{name}.txt"
    path.write_text(text)
    with pytest.raises(InputError, match=problem) as err:
        grid.load_map(str(path))
    assert str(path) in str(err.value)


# derandomize: the same 300 examples on every run, so CI cannot fail by chance (a bug found
# is then found every time); no example database left in the checkout.
FUZZ = settings(max_examples=300, deadline=None, derandomize=True, database=None,
                suppress_health_check=[HealthCheck.too_slow])


def _load_bytes(data: bytes, suffix, load):
    """load(path) of a file holding ``data``: a valid result, or one InputError naming it."""
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / f"fuzz{suffix}"
        path.write_bytes(data)
        try:
            return load(str(path))
        except InputError as e:
            assert str(path) in str(e) and "\n" not in str(e)
            return None


MAP_TEXT = st.text(alphabet=".#~GS\n\r x\t", max_size=120)


@FUZZ
@given(st.one_of(st.binary(max_size=200), MAP_TEXT.map(str.encode)))
def test_any_bytes_give_a_valid_map_or_one_line(data):
    m = _load_bytes(data, ".txt", grid.load_map)
    if m is not None:  # valid: one start, one goal, reachable
        assert (m.cells >= 0).all() and m.cells[m.start[1], m.start[0]] != grid.WALL


def test_a_prediction_rounds_the_change_or_as_the_authors_the_position():
    """Both round half to even (numpy's rint, C#'s Math.Round). From (y, x) = (3, 2), a
    learned change of (0.5, 0.5) rounds to (0, 0) and stays at (3, 2); the authors' code
    rounds (3.5, 2.5) to (4, 2) (LinearEgoAlloValue.cs:212). A change of (-0.5, 1.5): (0, 2)
    gives (3, 4); theirs, (2.5, 3.5), gives (2, 4)."""
    from predtransfer.core import algorithm as alg
    from predtransfer.learners import predictor
    env = grid.compile_grid(grid.parse_map("\n".join(["......"] * 5 + ["S....G"]), "open"),
                            REWARDS)
    width = 6
    ak = alg.new_agent_knowledge(env.pair.size, 2, 0.0)
    s = 3 * width + 2
    assert env.coords[s].tolist() == [3, 2]
    d, a = env.agent_state[s], RIGHT
    for change, ours, theirs in (((0.5, 0.5), (3, 2), (4, 2)),
                                 ((-0.5, 1.5), (3, 4), (2, 4))):
        ak.delta[env.pair[d, a]] = change
        for round_position, (y, x) in ((False, ours), (True, theirs)):
            s_hat, _ = predictor.predict(env, ak, s, d, a, round_position)
            assert s_hat == y * width + x, (change, round_position)


def test_a_map_beyond_the_limit_is_refused_before_it_is_parsed():
    """The limit counts cells, width x height: one cell more than it is refused (naming the
    size and run.allow_large), the limit itself is read, and max_cells=None reads any size."""
    side = 20
    rows = ["#" * side] + ["#" + "." * (side - 2) + "#" for _ in range(side - 2)] + ["#" * side]
    rows[1] = "#S" + "." * (side - 4) + "G#"
    text = "\n".join(rows) + "\n"
    grid.parse_map(text, "m", max_cells=side * side)
    grid.parse_map(text, "m", max_cells=None)
    with pytest.raises(InputError, match=r"20 x 20 = 400 cells is beyond the limit of 399; "
                                         r"run.allow_large=true"):
        grid.parse_map(text, "m", max_cells=side * side - 1)


def test_mirrored_actions_swap_each_action_s_effect_and_keep_the_senses():
    """env.train_actions=mirrored: up does what down does, left what right does, in next
    states, rewards and events, while the agent-centric state of each cell (what the sensors
    see) is the same: every consequence learned there is another action's."""
    env = grid.compile_grid(grid.parse_map(TINY, "tiny"), REWARDS, "absorbing")
    mirrored = grid.with_action_effects(env, grid.ACTION_EFFECTS["mirrored"])
    for a, b in ((UP, DOWN), (DOWN, UP), (LEFT, RIGHT), (RIGHT, LEFT)):
        assert np.array_equal(mirrored.next_state[:, a], env.next_state[:, b])
        assert np.array_equal(mirrored.reward[:, a], env.reward[:, b])
    assert np.array_equal(mirrored.agent_state, env.agent_state)
    assert np.array_equal(mirrored.pair, env.pair)
    assert grid.with_action_effects(env, grid.ACTION_EFFECTS["same"]) is env
