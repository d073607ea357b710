"""MiniGrid runs in the kernels: their episodes against the real environment, and the kernel
against the plain-Python reference agent."""
import numpy as np
import pytest

from predtransfer.core import algorithm as alg
from predtransfer.core.algorithm import EVENT_END, EVENT_GOAL, EVENT_TRUNCATED
from predtransfer.envs.minigrid import env as mg
from tests.helpers import FIGURE_LEARNERS, PAPER_LEARNERS, REWARDS, params
from tests.reference_agent import ReferenceAgent

STEPS = 10_000


@pytest.mark.parametrize("kind", mg.REWARD_KINDS)
def test_kernel_episodes_equal_the_real_environment(kind):
    """The kernel's own loop (truncation, reset, MiniGrid's decaying success reward) against
    gymnasium: a uniformly random agent (epsilon = 1) draws its actions from numba's stream,
    which numpy's RandomState(seed) reproduces (two draws per action)."""
    env_id, seed = "MiniGrid-DistShift1-v0", 0
    env = mg.compile_layout(mg.load_layout(env_id, seed), kind, REWARDS, "front", "ego")
    p = params("q_learning", "no_transfer", epsilon=1.0)
    ek = alg.new_env_knowledge(env.next_state.shape[0], mg.N_ACTIONS, 0.0, p.learner)
    ak = alg.new_agent_knowledge(env.pair.size, 4, 0.0)
    rewards, _, events = alg.run_task(env, ek, ak, p, STEPS, 5, with_events=True)
    rng = np.random.RandomState(5)
    g = mg.make_gym(env_id, kind, REWARDS)
    g.reset(seed=seed)
    for t in range(STEPS):
        rng.random_sample()
        a = int(rng.random_sample() * mg.N_ACTIONS)
        _, r, terminated, truncated, _ = g.step(a)
        assert rewards[t] == r, t
        assert bool(events[t] & EVENT_END) == (terminated or truncated), t
        assert bool(events[t] & EVENT_TRUNCATED) == truncated, t
        if terminated or truncated:
            g.reset(seed=seed)
    assert (events & EVENT_TRUNCATED).any() and (events & EVENT_GOAL).any()


MG_CASES = {
    "no_transfer": ("no_transfer", {}),
    "shared_features": ("shared_features", {}),
    "abstract_policy": ("abstract_policy", {"tau": 3000.0}),
    "prediction": ("prediction", {}),
    "prediction_sample_mean": ("prediction", {"sample_mean": True}),
    "prediction_confident": ("prediction", {"predicate": 3, "conf_delta": 0.05,
                                            "val_epsilon": 0.05}),
}


MG_PARTS = [(kind, reading, frame) for kind, reading in
            (("nodeath", "front"), ("native", "front_compass"), ("nodeath", "front_left_right"))
            for frame in mg.FRAMES]
# Every part for the paper's learners; for another learner, each case under one of them (its
# episodes end and are cut as any's: the layouts' parts are the domain's, not the learner's)
MG_RUNS = [(case, learner, *part) for case in MG_CASES for learner in FIGURE_LEARNERS
           for part in (MG_PARTS if learner in PAPER_LEARNERS else MG_PARTS[:1])]


@pytest.mark.parametrize("case, learner, kind, reading, frame", MG_RUNS)
def test_kernel_equals_the_reference_agent_on_minigrid(case, learner, kind, reading, frame):
    """Episodes, the decaying reward and the egocentric predictor, kernel against the plain
    Python reference agent, bit for bit, over a training and a test layout."""
    method, kw = MG_CASES[case]
    p = params(learner, method, **kw)
    train_env, test_env = (mg.compile_layout(mg.load_layout(i, 0), kind, REWARDS, reading, frame)
                           for i in ("MiniGrid-DistShift1-v0", "MiniGrid-DistShift2-v0"))
    n_pairs = train_env.pair.size
    ak = alg.new_agent_knowledge(n_pairs, 4, 10.0)
    ref = ReferenceAgent(p, n_pairs, 4)
    for env, steps, seed in ((train_env, 4000, 3), (test_env, 6000, 4)):
        ek = alg.new_env_knowledge(env.next_state.shape[0], mg.N_ACTIONS, 10.0, p.learner)
        rewards, counters = alg.run_task(env, ek, ak, p, steps, seed)
        assert np.array_equal(rewards, ref.run_task(env, steps, seed))
        assert counters.tolist() == ref.counters
        assert np.array_equal(ek.Q, np.array(ref.Q))
    assert np.array_equal(ak.delta, np.array(ref.delta))
    if method == "prediction":
        assert counters[alg.PREDICTIONS] > 0
