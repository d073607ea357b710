"""The grid world's tables against values worked out by hand (Section III-A)."""
import numpy as np

from predtransfer.envs import grid

from conftest import REWARDS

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
    """The grid domain compiles each map once per process (domains/grid.py): keyed by the
    file's text, so a map edited between runs gets its new tables, and by the rewards."""
    from predtransfer.domains import grid as domain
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
