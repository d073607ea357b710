"""MiniGrid compiled into tables (envs/minigrid/env.py), against the real environment.

The oracle is the real thing: ``gymnasium.make(id)`` reset with the layout's seed, stepped by
the same actions. The compiled tables must give the same pose, reward, terminated and
truncated at every step, and the agent-centric state read from the agent's own egocentric
image must equal the tables' direct lookup in the grid.
"""
from pathlib import Path

import numpy as np
import pytest
from omegaconf import OmegaConf

from predtransfer import jit
from predtransfer.core import algorithm as alg
from predtransfer.core import optimality as opt
from predtransfer.core.algorithm import EVENT_GOAL, EVENT_LAVA
from predtransfer.envs.grid import env as grid
from predtransfer.envs.minigrid import env as mg
from predtransfer.errors import InputError
from predtransfer.learners import predictor as pred
from tests.helpers import REWARDS

ROOT = Path(__file__).resolve().parents[2]
# One layout of each family the studies use, the largest LavaCrossing among them.
LAYOUTS = [("MiniGrid-DistShift1-v0", 0), ("MiniGrid-DistShift2-v0", 0),
           ("MiniGrid-LavaCrossingS9N1-v0", 3), ("MiniGrid-LavaCrossingS11N5-v0", 0)]


STEPS = 10_000


TURNY = [0.4, 0.4, 0.2]  # left, right, forward


def _gym_pose(g):
    u = g.unwrapped
    return int(u.agent_pos[0]), int(u.agent_pos[1]), int(u.agent_dir)


@pytest.mark.parametrize("kind", mg.REWARD_KINDS)
@pytest.mark.parametrize("env_id,seed", LAYOUTS)
def test_tables_equal_the_real_environment(env_id, seed, kind):
    """10,000 random actions (turns more likely than moves) through gymnasium.make(id) and through the tables: the same pose,
    reward, terminated, truncated at every step, and every reading's agent-centric state from
    obs["image"] equals the tables' lookup. Not vacuous: episodes end both ways."""
    layout = mg.load_layout(env_id, seed)
    envs = {r: mg.compile_layout(layout, kind, REWARDS, r, "ego") for r in mg.READINGS}
    env = envs["front"]
    g = mg.make_gym(env_id, kind, REWARDS)
    obs, _ = g.reset(seed=seed)
    rng = np.random.default_rng(7)
    s, k = int(env.start), 0
    assert mg.pose_of(env, s)[:3] == _gym_pose(g)
    seen = {"terminated": 0, "truncated": 0, "lava": 0}
    for t in range(STEPS):
        for reading, e in envs.items():
            assert mg.agent_state_from_image(obs["image"], _gym_pose(g)[2], reading) == \
                e.agent_state[s], (t, reading)
        # turns weighted up, so that some episodes last to truncation even under native lava
        a = int(rng.choice(mg.N_ACTIONS, p=TURNY))
        obs, r, terminated, truncated, _ = g.step(a)
        s2, k = int(env.next_state[s, a]), k + 1
        reward = env.reward[s, a]
        if env.events[s, a] & EVENT_GOAL:
            reward = reward - env.success_decay * (k / env.time_limit)
        assert mg.pose_of(env, s2)[:3] == _gym_pose(g), t
        assert (reward, bool(env.terminal[s2]), k == env.time_limit) == \
            (r, terminated, truncated), t
        seen["terminated"] += terminated
        seen["truncated"] += truncated
        seen["lava"] += bool(env.events[s, a] & EVENT_LAVA)
        if terminated or truncated:
            obs, _ = g.reset(seed=seed)
            s, k = int(env.start), 0
        else:
            s = s2
    assert seen["lava"] > 0 and seen["terminated"] > 0
    if kind == "nodeath":  # (native lava ends S11N5's episodes before any lasts 484 steps)
        assert seen["truncated"] > 0


def test_egocentric_moves_by_hand():
    """Hand-derived: a forward step is (forward 1, sideways 0) whatever the heading, and the
    prediction learned facing east is rotated to move south when facing south. In the map
    frame the same training predicts east again (the paper's reading)."""
    env_id = "MiniGrid-DistShift1-v0"
    layout = mg.load_layout(env_id, 0)   # the agent starts at (1, 1) facing east
    assert layout.start == (1, 1, 0)
    @jit.kernel
    def train_then_predict(env, ak, s, d, a, s2, r, s_query):
        pred.train(env, ak, s, d, a, s2, r, 1.0, True, False)
        return pred.predict(env, ak, s_query, d, a, False)

    for frame, expected in (("ego", (1, 2, 1)), ("map", (2, 1, 1))):
        env = mg.compile_layout(layout, "nodeath", REWARDS, "front", frame)
        ak = alg.new_agent_knowledge(env.pair.size, 4, 0.0)
        dims = env.dims
        s = mg.state_index(dims, 0, 1, 1, 0)                        # (1, 1) east
        s2 = int(env.next_state[s, mg.FORWARD])
        assert mg.pose_of(env, s2) == (2, 1, 0, 0)
        d = int(env.agent_state[s])
        s_query = mg.state_index(dims, 0, 1, 1, 1)                  # (1, 1) facing south
        s_hat, r_hat = train_then_predict(env, ak, s, d, mg.FORWARD, s2, -0.01, s_query)
        assert mg.pose_of(env, s_hat)[:3] == expected, frame
        if frame == "ego":
            assert ak.delta[env.pair[d, mg.FORWARD]].tolist() == [0.0, 0.0, 1.0, 0.0]
            # a sideways move (no MiniGrid action makes one, a domain of yours may): a step to
            # the right facing east is a step south; facing north, the right is east
            ak = alg.new_agent_knowledge(env.pair.size, 4, 0.0)
            right_of_east = mg.state_index(dims, 0, 2, 1, 0)       # (1, 2) still facing east
            north = mg.state_index(dims, 0, 3, 3, 3)               # (3, 3) facing north
            s_hat, _ = train_then_predict(env, ak, s, d, mg.RIGHT, right_of_east, -0.01, north)
            assert ak.delta[env.pair[d, mg.RIGHT]].tolist() == [0.0, 1.0, 0.0, 0.0]
            assert mg.pose_of(env, s_hat)[:3] == (4, 3, 3)


def test_native_lava_ends_the_episode_and_the_predictor_learns_it():
    """Under native rewards a step into lava is terminal; the predictor records ended +1 for it
    (and does not under nodeath), so its predictions carry termination."""
    layout = mg.load_layout("MiniGrid-LavaCrossingS9N1-v0", 0)
    for kind, ends in (("native", 1), ("nodeath", 0)):
        env = mg.compile_layout(layout, kind, REWARDS, "front", "ego")
        lava = np.argwhere(env.events & EVENT_LAVA)
        assert len(lava)
        s, a = lava[0]
        assert mg.pose_of(env, env.next_state[s, a])[3] == ends
        assert env.terminal[env.next_state[s, a]] == bool(ends)
        assert env.reward[s, a] == (0.0 if kind == "native" else REWARDS["lava"])


def test_bad_ids_stop_with_one_line():
    with pytest.raises(InputError, match=r"close: .*MiniGrid-DistShift1-v0"):
        mg.check_id("MiniGrid-DistShift-v0", "env.train_id")
    with pytest.raises(InputError, match="not a fixed layout"):
        mg.check_id("MiniGrid-Dynamic-Obstacles-5x5-v0", "env.train_id")
    mg.check_id("MiniGrid-LavaCrossingS9N2-v0", "env.test_id")  # a fixed layout passes


def _layout(rows, blockers=None):
    """A hand-made layout: '.' open, '#' wall, '~' lava, 'G' goal, 'S' the start (east)."""
    codes = {".": grid.OPEN, "#": grid.WALL, "~": grid.LAVA, "G": grid.GOAL, "S": grid.OPEN}
    cells = np.array([[codes[c] for c in r] for r in rows], dtype=np.int64)
    (y,), (x,) = np.nonzero(np.array([list(r) for r in rows]) == "S")
    return mg.Layout("hand", 0, cells, (int(x), int(y), 0), 100, blockers)


def test_a_layout_is_solvable_only_when_the_three_actions_reach_the_goal():
    """Open cells and goals pass; lava only where it does not end the episode (nodeath); a
    door (or any blocking object but a wall) never, as left, right and forward cannot open it."""
    mg.check_solvable(_layout(["#####", "#S.G#", "#####"]), "native", "x")
    lava = _layout(["#####", "#S~G#", "#####"])
    mg.check_solvable(lava, "nodeath", "x")
    with pytest.raises(InputError, match="without stepping into lava"):
        mg.check_solvable(lava, "native", "x")
    door = _layout(["#####", "#S#G#", "#####"], {(2, 1): "door"})
    with pytest.raises(InputError, match="behind a door, and the agent's actions are left"):
        mg.check_solvable(door, "nodeath", "x")
    with pytest.raises(InputError, match="cannot be reached from the start"):
        mg.check_solvable(_layout(["#####", "#S#G#", "#####"]), "nodeath", "x")
    # the real layouts: DoorKey's goal is behind its locked door (and its key may stand in the
    # corridor); DistShift's is open
    with pytest.raises(InputError, match=r"behind objects in the way \(door, key\)"):
        mg.check_solvable(mg.load_layout("MiniGrid-DoorKey-5x5-v0", 0), "nodeath", "x")
    mg.check_solvable(mg.load_layout("MiniGrid-DistShift2-v0", 0), "native", "x")


def _study_layouts() -> set:
    """Every layout (Gymnasium id, seed) of experiments/minigrid.yaml's pairs."""
    spec = OmegaConf.load(ROOT / "experiments" / "minigrid.yaml").study
    layouts = set()
    for overrides in spec.pairs.values():
        keys = dict(str(o).split("=", 1) for o in overrides)
        for task in ("train", "test"):
            layouts.add((keys[f"env.{task}_id"], int(keys[f"env.{task}_seed"])))
    return layouts


def _config_rewards_and_gamma():
    env_cfg = OmegaConf.load(ROOT / "conf" / "env" / "minigrid.yaml")
    gamma = float(OmegaConf.load(ROOT / "conf" / "learner" / "tabular.yaml").gamma)
    return dict(env_cfg.rewards), gamma


def _lava_steps_of_the_optimum(env, gamma) -> int:
    states, actions = opt.optimal_episode(env, gamma, int(env.time_limit))
    assert env.events[states[-1], actions[-1]] & EVENT_GOAL  # it reaches the goal
    return int(np.count_nonzero(env.events[states, actions] & EVENT_LAVA))


@pytest.mark.parametrize("kind", mg.REWARD_KINDS)
def test_the_optimal_policy_steps_into_no_lava_in_any_study_layout(kind):
    """Under the configured rewards and gamma; and at the grid's lava reward (-1) the optimum
    of DistShift walks through lava, which is why MiniGrid's lava costs more."""
    rewards, gamma = _config_rewards_and_gamma()
    for env_id, seed in sorted(_study_layouts()):
        env = mg.compile_layout(mg.load_layout(env_id, seed), kind, rewards, "front", "ego")
        assert _lava_steps_of_the_optimum(env, gamma) == 0, (env_id, seed)
    grid_lava = {**rewards, "lava": REWARDS["lava"]}
    env = mg.compile_layout(mg.load_layout("MiniGrid-DistShift1-v0", 0), "nodeath", grid_lava,
                            "front", "ego")
    assert _lava_steps_of_the_optimum(env, gamma) > 0


@pytest.mark.parametrize("seed", range(10))
def test_under_the_configured_rewards_no_step_into_lava_is_optimal_anywhere(seed):
    """The bound the config states: in any layout (random ones, lava everywhere), from every
    state with lava ahead, forward is worth less than the best action."""
    rng = np.random.default_rng(seed)
    rewards, gamma = _config_rewards_and_gamma()
    cells = rng.choice([grid.OPEN, grid.LAVA, grid.WALL], size=(7, 7), p=[0.5, 0.4, 0.1])
    cells[[0, -1], :] = cells[:, [0, -1]] = grid.WALL
    cells[1, 1], cells[5, 5] = grid.OPEN, grid.GOAL
    env = mg.compile_layout(mg.Layout("random", seed, cells, (1, 1, 0), 100), "nodeath",
                            rewards, "front", "ego")
    Q = opt.optimal_q(env, gamma)
    into_lava = np.argwhere(env.events & EVENT_LAVA)
    assert len(into_lava) > 0
    for s, a in into_lava:
        assert Q[s, a] < Q[s].max() - 0.5, (s, a)  # below by at least -0.1 - (-1), less slack
