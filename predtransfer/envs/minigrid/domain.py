"""MiniGrid layouts (envs/minigrid.py) in the experiment protocol: each task a fixed layout
(a Gymnasium id and its reset seed) compiled into tables, run by Algorithm 1's kernel with
MiniGrid's episodes (termination, truncation at max_steps, reset)."""
import functools
from dataclasses import dataclass, field

import numpy as np

from ...core import algorithm as alg
from ...core import optimality
from ...core.algorithm import EVENT_END, EVENT_GOAL, EVENT_LAVA
from ...schema import check, key, need
from .. import (YARDSTICK_METRICS, EnvFamilyConfig, new_env_knowledge, optimal_q,
                run_test_task, used_accuracy, yardstick_facts)
from . import env as mg


@dataclass
class Rewards:
    open: float = key("a turn, or a step onto open floor")
    wall: float = key("a forward move into something that blocks (no move)")
    lava: float = key("a step into lava (the agent lives on)")
    goal: float = key("reaching the goal; the episode ends")


@dataclass
class MiniGridEnvConfig(EnvFamilyConfig):
    """conf/env/minigrid.yaml's keys (its values and their reasons are there)."""
    train_id: str = key("the training layout's Gymnasium id")
    train_seed: int = key("the reset seed that fixes the training layout", lo=0)
    test_id: str = key("the test layout's Gymnasium id")
    test_seed: int = key("the reset seed that fixes the test layout", lo=0)
    rewards_kind: str = key("nodeath: lava passable, the grid's rewards | native: MiniGrid's",
                            choices=mg.REWARD_KINDS)
    rewards: Rewards = field(default_factory=Rewards)
    reading: str = key("the agent-centric state from the egocentric view",
                       choices=tuple(mg.READINGS))
    frame: str = key("ego: moves in the agent's frame | map: the map's", choices=mg.FRAMES)


TASK_WORD = "layout"  # how a figure's title names a task
METRICS = {
    "lava_deaths": "steps into lava in the test",
    "lava_deaths_before_success": "of them, before the first success",
    "episodes": "episodes in the test",
    "successes": "episodes that reached the goal",
    "episodes_to_first_success": "the episode (1-based) of the first success",
    "train_successes": "successes in training",
    "prediction_accuracy": "share of the predictions used whose s'^ was the real next state",
    **YARDSTICK_METRICS,
    "optimal_lava_steps": "steps into lava in one episode of the optimal policy",
    "final_policy_lava_steps": "steps into lava in one episode of the final greedy policy",
}
# The yardstick's metrics (an episode's optimum, policy gap, lava steps) joined the stored
# runs: runs stored without them are recomputed.
RESULTS_VERSION = 1

def validate(cfg) -> None:
    check(cfg.env, MiniGridEnvConfig, "env")
    for task in ("train", "test"):
        env_id = cfg.env[f"{task}_id"]
        need(env_id != "", f"env.{task}_id", "must be a Gymnasium id, e.g. MiniGrid-DistShift1-v0")
        mg.check_id(env_id, f"env.{task}_id={env_id}")
        seed = int(cfg.env[f"{task}_seed"])
        mg.check_solvable(mg.load_layout(env_id, seed), str(cfg.env.rewards_kind),
                          f"env.{task}_id={env_id} (seed {seed})")


def task_names(env_cfg) -> tuple:
    return (f"{env_cfg.train_id}@{env_cfg.train_seed}", f"{env_cfg.test_id}@{env_cfg.test_seed}")


def _layout(cond, key):
    return mg.load_layout(cond["env"][f"{key}_id"], int(cond["env"][f"{key}_seed"]))


def env_texts(cond) -> list:
    """The layouts themselves (a new minigrid release that moves a wall reruns the runs)."""
    return [_layout(cond, key).text() for key in ("train", "test")]


def _compile(cond, key):
    e = cond["env"]
    return _compiled(e[f"{key}_id"], int(e[f"{key}_seed"]), e["rewards_kind"],
                     tuple(sorted(e["rewards"].items())), e["reading"], e["frame"])


@functools.lru_cache(maxsize=32)
def _compiled(env_id, seed, rewards_kind, rewards, reading, frame):
    """A worker compiles each layout once (the kernels never write an env's tables)."""
    return mg.compile_layout(mg.load_layout(env_id, seed), rewards_kind, dict(rewards),
                             reading, frame)


def _run(cond, p, env, ak, steps, seed):
    ek = new_env_knowledge(cond, env.next_state.shape[0], env.next_state.shape[1], p.learner)
    return alg.run_task(env, ek, ak, p, steps, seed, with_events=True)


def episode_facts(events: np.ndarray) -> dict:
    """Lava entries (total, and before the first success), episodes and successes, and the
    episode (1-based) of the first success (NaN if none), from a run's per-step events."""
    goal = np.flatnonzero(events & EVENT_GOAL)
    lava = events & EVENT_LAVA != 0
    ends = np.flatnonzero(events & EVENT_END)
    first = int(goal[0]) if goal.size else len(events)
    return {
        "lava_deaths": int(lava.sum()),
        "lava_deaths_before_success": int(lava[:first].sum()),
        "episodes": int(ends.size),
        "successes": int(goal.size),
        "episodes_to_first_success": (float(np.searchsorted(ends, first) + 1) if goal.size
                                      else float("nan")),
    }


def train(cond, p, seed):
    env = _compile(cond, "train")
    ak = alg.new_agent_knowledge(env.pair.size, len(env.dims), cond["sf_q_init"])
    _, _, events = _run(cond, p, env, ak, cond["train_steps"], seed)
    return ak, {"train_successes": int((events & EVENT_GOAL != 0).sum())}


def lava_steps(env, policy) -> int:
    """Steps into lava in one episode (to the time limit) of a greedy policy (each state's
    action)."""
    states, actions = optimality.greedy_episode(env, policy, int(env.time_limit))
    return int(np.count_nonzero(env.events[states, actions] & EVENT_LAVA))


def test(cond, ak, p, seed):
    """The test task, its episodes' facts, and the optimum as yardstick (envs.yardstick_facts)
    with the lava steps of one episode of the optimal and of the final greedy policy."""
    env = _compile(cond, "test")
    rewards, counters, events, checkpoints = run_test_task(cond, env, ak, p, seed,
                                                           with_events=True)
    extra = {**episode_facts(events), "prediction_accuracy": used_accuracy(counters),
             **yardstick_facts(cond, env, p, checkpoints)}
    at, snaps = checkpoints
    if len(at):
        extra.update(optimal_lava_steps=lava_steps(env,
                                                   alg.greedy_actions(optimal_q(env, p.gamma))),
                     final_policy_lava_steps=lava_steps(env, snaps[-1]))
    return rewards, counters, extra


def test_env(cond):
    """The test task's tables (pairs.diagnose)."""
    return _compile(cond, "test")
