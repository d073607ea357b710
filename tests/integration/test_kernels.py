"""Whole kernel runs against known values: value iteration, make bench's bare loops, and
Gymnasium rollouts of the grid worlds; what a kernel compiles."""
import os
import subprocess
import sys

import gymnasium
import numpy as np
import pytest

import predtransfer.envs.gym  # noqa: F401 (registers the ids)
from benchmarks import bare_loops
from predtransfer.core import algorithm as alg
from predtransfer.envs.grid import env as grid
from predtransfer.learners import LEARNERS
from tests.helpers import FIGURE_LEARNERS, REWARDS, ROOT, params


def _value_iteration(env, gamma, sweeps=2000):
    n_states = env.next_state.shape[0]
    V = np.zeros(n_states)
    for _ in range(sweeps):
        Q = env.reward + gamma * np.where(env.terminal[env.next_state], 0.0, V[env.next_state])
        V = Q.max(axis=1)
    return Q


SMALL_MAP = """\
#######
#S..~.#
#.#.~.#
#...#G#
#.~...#
#######
"""


@pytest.mark.parametrize("goal", grid.GOAL_TRANSITIONS)
@pytest.mark.parametrize("latest", [False, True])
def test_model_based_learner_converges_to_value_iteration(goal, latest):
    """A real run with the production sweep (theta 1e-5, 200 backups): acting at random
    (epsilon 1) so every action of every reachable state is tried, so the model is the true (deterministic) MDP, and
    Q must be value iteration's up to what theta leaves unpropagated: each skipped change is
    below theta, and the last sweep from each state clears its own, so errors stay well within
    10 theta / (1 - gamma). The tracking model (latest) holds the last observed transition of
    each pair, here the true one: the same fixed point."""
    env = grid.compile_grid(grid.parse_map(SMALL_MAP, "small"), REWARDS, goal)
    p = params("model_based", "no_transfer", epsilon=1.0, model_latest=latest)
    assert (p.theta, p.max_backups) == (1e-5, 200)  # the production values (conf/learner)
    ek = alg.new_env_knowledge(env.next_state.shape[0], 4, 10.0, p.learner)
    ak = alg.new_agent_knowledge(grid.N_AGENT_STATES * 4, 2, 10.0)
    alg.run_task(env, ek, ak, p, 60000, 3)
    Q_star = _value_iteration(env, p.gamma)
    reachable = (ek.visits > 0) & ~env.terminal
    assert reachable.sum() == (grid.parse_map(SMALL_MAP, "s").cells != grid.WALL).sum() - 1
    assert (ek.total[reachable] > 0).all()
    assert np.abs(ek.Q[reachable] - Q_star[reachable]).max() < 10 * p.theta / (1 - p.gamma)


def test_the_bare_loops_of_make_bench_do_the_kernels_work(test1, train_env):
    """make bench compares the general kernel's speed with bare loops (baseline.py); the
    comparison is fair only if both do the same work: the same rewards, step for step."""
    steps = 30000
    for method in ("no_transfer", "prediction"):
        p = params("q_learning", method)
        ak = alg.new_agent_knowledge(train_env.pair.size, 2, 10.0)
        if method == "prediction":
            ek = alg.new_env_knowledge(train_env.next_state.shape[0], 4, 10.0, p.learner)
            alg.run_task(train_env, ek, ak, p, 20000, 1)
        bare_rewards, bare_Q = bare_loops.run(test1, p, ak, steps, 2, method)
        ek = alg.new_env_knowledge(test1.next_state.shape[0], 4, 10.0, p.learner)
        rewards, _ = alg.run_task(test1, ek, ak, p, steps, 2)
        assert np.array_equal(rewards, bare_rewards), method
        assert np.array_equal(ek.Q, bare_Q), method


USER_MAP = """\
#######
#S.~..#
#.#~#.#
#.....#
#.~#.G#
#######
"""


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


_TASKS = """
from predtransfer.core import algorithm as alg
from predtransfer.learners import LEARNERS
from tests.helpers import params
from tests.unit.test_sweeping import _bare_env
for name in LEARNERS:
    p = params(name)
    env = _bare_env(3, [2])
    ek = alg.new_env_knowledge(3, 4, 10.0, p.learner)
    alg.run_task(env, ek, alg.new_agent_knowledge(env.pair.size, 1, 10.0), p, 50, 1)
    kernel = alg.task_kernel(*alg.kernel_key(p))
    print(name, "prioritized_sweep" in "".join(kernel.inspect_llvm().values()))
"""


def test_a_kernel_compiles_only_its_own_learner(tmp_path):
    """learners.update picks the learner's update when the kernel is typed (the learner is a
    constant of each kernel), so no kernel carries another learner's code: only the
    model-based learner's calls its prioritized sweep (a kernel of its own, so named in the
    machine code). A fresh process and an empty cache: a kernel loaded from the cache has no
    IR to inspect."""
    env = {**os.environ, "PREDTRANSFER_NUMBA_CACHE_ROOT": str(tmp_path)}
    out = subprocess.run([sys.executable, "-c", _TASKS], env=env, capture_output=True,
                         text=True, check=True, cwd=ROOT).stdout
    sweeps = [f"{name} {'prioritized_sweep' in vars(m)}" for name, m in LEARNERS.items()]
    assert out.split("\n")[-1 - len(LEARNERS):-1] == sweeps
    assert sweeps.count("model_based True") == 1  # (the test can see a sweep)


@pytest.mark.parametrize("learner", FIGURE_LEARNERS)
def test_checkpoints_are_the_greedy_policy_of_the_shorter_run_and_change_nothing(learner):
    """A snapshot after step t is the Q that a run of t steps (same seed, same start) ends with;
    the run with snapshots has the very rewards of the run without."""
    env = grid.compile_grid(grid.parse_map(SMALL_MAP, "small"), REWARDS, grid.GOAL_TRANSITIONS[0])
    p = params(learner, "no_transfer")
    n_states = env.next_state.shape[0]

    def run(steps, **kw):
        ek = alg.new_env_knowledge(n_states, 4, 10.0, p.learner)
        ak = alg.new_agent_knowledge(grid.N_AGENT_STATES * 4, 2, 10.0)
        return ek, alg.run_task(env, ek, ak, p, steps, 7, **kw)

    ek, (rewards, _, snaps) = run(900, snapshot_at=[1, 250, 600, 900])
    _, (plain, _) = run(900)
    assert np.array_equal(rewards, plain)
    assert np.array_equal(snaps[-1], np.argmax(ek.Q, axis=1))  # the first of tied maxima
    for i, t in enumerate([1, 250, 600]):
        shorter, _ = run(t)
        assert np.array_equal(snaps[i], np.argmax(shorter.Q, axis=1))
    assert not np.array_equal(snaps[0], snaps[-1])  # the policy learned in between
    with pytest.raises(ValueError, match="snapshot_at"):
        run(900, snapshot_at=[0, 900])
