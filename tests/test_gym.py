"""The grid worlds as Gymnasium environments (envs/gym.py): Gymnasium's own checker, and a
rollout that equals the kernel's, step for step."""
import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import predtransfer.envs.gym  # noqa: F401 (registers the ids)
from predtransfer import algorithm as alg
from predtransfer.envs import grid

from conftest import REWARDS, params

USER_MAP = """\
#######
#S.~..#
#.#~#.#
#.....#
#.~#.G#
#######
"""


@pytest.mark.parametrize("goal", grid.GOAL_TRANSITIONS)
def test_gymnasium_checker_passes(goal):
    check_env(gymnasium.make("predtransfer/GridWorld-test1-v0", goal=goal).unwrapped,
              skip_render_check=True)


@pytest.mark.parametrize("goal", grid.GOAL_TRANSITIONS)
def test_rollout_equals_the_kernel(tmp_path, goal):
    """A uniformly random agent in the kernel (epsilon = 1: numba's stream, which numpy's
    RandomState reproduces, two draws per action) and the same actions through gymnasium.make:
    the same rewards; the observed states follow the kernel's tables, with the goal ending the
    episode under ``absorbing`` and jumping to the start under ``restart``."""
    path = tmp_path / "mine.txt"
    path.write_text(USER_MAP)
    tables = grid.compile_grid(grid.load_map(str(path)), REWARDS, goal)
    p = params("q_learning", "no_transfer", epsilon=1.0)
    ek = alg.new_env_knowledge(tables.next_state.shape[0], 4, 0.0, p.learner)
    ak = alg.new_agent_knowledge(tables.pair.size, 2, 0.0)
    steps = 5000
    rewards, _ = alg.run_task(tables, ek, ak, p, steps, 9)
    env = gymnasium.make("predtransfer/GridWorld-v0", map=str(path), rewards=REWARDS, goal=goal)
    s, info = env.reset(seed=0)
    rng = np.random.RandomState(9)
    goals = 0
    for t in range(steps):
        rng.random_sample()
        a = int(rng.random_sample() * 4)
        assert info["agent_centric"] == tables.agent_state[s]
        s2, r, terminated, truncated, info = env.step(a)
        assert r == rewards[t], t
        assert s2 == tables.next_state[s, a] and not truncated
        goals += r == REWARDS["goal"]
        assert terminated == (goal == "absorbing" and r == REWARDS["goal"])
        if terminated:
            s, info = env.reset()
        else:
            s = s2
    assert goals > 0


def test_a_bad_map_stops_with_its_problem(tmp_path):
    path = tmp_path / "bad.txt"
    path.write_text("#####\n#S.x#\n#####\n")
    from predtransfer.errors import InputError
    with pytest.raises(InputError, match="unknown character 'x'"):
        gymnasium.make("predtransfer/GridWorld-v0", map=str(path))
