"""Gymnasium tasks (env.py) in the experiment protocol: each task compiled into tables, run by
Algorithm 1's kernel (a stochastic task's kernels draw its outcomes), with Gymnasium's
episodes (termination, truncation at the time limit, a start drawn from its initial
distribution) and the optimum as yardstick."""
import functools
import json
import typing
from dataclasses import dataclass, field

from ...core import algorithm as alg
from ...core import optimality
from ...core.outcomes import is_stochastic
from ...schema import check, key, need
from .. import (YARDSTICK_METRICS, EnvFamilyConfig, new_env_knowledge, run_test_task,
                used_accuracy, yardstick_facts)
from . import env as gt

BASELINES = ("auto", "none", "random")


@dataclass
class Task:
    id: str = key("the Gymnasium id (Discrete spaces; its model enumerable: env.py)")
    kwargs: typing.Dict[str, typing.Any] = key("gymnasium.make's keyword arguments",
                                               default_factory=dict)
    map_size: int = key("FrozenLake: > 0 draws the map by Gymnasium's generate_random_map "
                        "of this size (0: the id's own map)", lo=0, default=0)
    map_seed: int = key("the map's seed", lo=0, default=0)
    map_p: float = key("the map's share of frozen tiles", lo=0, hi=1, lo_open=True,
                       default=0.8)


@dataclass
class GymTabularEnvConfig(EnvFamilyConfig):
    """conf/env/gym_tabular.yaml's keys (its values and their reasons are there)."""
    train: Task = field(default_factory=Task)
    test: Task = field(default_factory=Task)
    reading: str = key("the agent-centric reading of the state: frozen_lake | cliff_walking "
                       "| taxi (readings.py) or module:function")
    time_limit: typing.Optional[int] = key("an episode's steps (null: the id's "
                                           "max_episode_steps; 0: none)", lo=0)
    baseline: str = key("what the test's curve is drawn against: none | random (less the "
                        "random policy's reward a step) | auto (random where no reward is "
                        "negative)", choices=BASELINES)
    model: typing.Optional[str] = key("module:function(unwrapped env) -> (P, initial "
                                      "distribution); null: toy_text's P")


TASK_WORD = "task"
METRICS = {
    "prediction_accuracy": "share of the predictions used whose s'^ was the real (a stochastic "
                           "task: the likeliest) next state",
    **YARDSTICK_METRICS,
    "baseline_reward_per_step": "subtracted from each test step's reward in the stored curve "
                                "(env.baseline)",
}


def _compile(cond, which):
    e = cond["env"]
    return _compiled(json.dumps(_plain(e[which]), sort_keys=True), e["reading"],
                     e["time_limit"], e["model"], which)


@functools.lru_cache(maxsize=32)
def _compiled(task_json, reading, time_limit, hook, which):
    """A worker compiles each task once (the kernels never write an env's tables); the task
    as JSON text, so that its kwargs mapping can key the cache."""
    return gt.compile_task(json.loads(task_json), reading, time_limit, hook, f"env.{which}")


def validate(cfg) -> None:
    check(cfg.env, GymTabularEnvConfig, "env")
    for which in ("train", "test"):
        need(str(cfg.env[which].id) != "", f"env.{which}.id", "must be a Gymnasium id, e.g. "
                                                               "FrozenLake-v1")
        task = _plain(cfg.env[which])
        gt.compile_task(task, str(cfg.env.reading), cfg.env.time_limit, cfg.env.model,
                        f"env.{which}")


def _plain(node) -> dict:
    """A task's config node (or a condition's plain dict of it) as plain data."""
    return {k: (dict(v) if hasattr(v, "items") else v) for k, v in node.items()}


def task_names(env_cfg) -> tuple:
    return gt.describe(_plain(env_cfg.train)), gt.describe(_plain(env_cfg.test))


def env_texts(cond) -> list:
    return [gt.task_text(cond["env"][which]) for which in ("train", "test")]


def stochastic(cond) -> tuple:
    return tuple(is_stochastic(_compile(cond, which)) for which in ("train", "test"))


def _run(cond, p, env, ak, steps, seed):
    ek = new_env_knowledge(cond, env.next_state.shape[0], env.next_state.shape[1], p.learner)
    return alg.run_task(env, ek, ak, p, steps, seed)


def train(cond, p, seed):
    env = _compile(cond, "train")
    ak = alg.new_agent_knowledge(env.pair.size, len(env.dims), cond["sf_q_init"])
    _run(cond, p, env, ak, cond["train_steps"], seed)
    return ak, {}


def baseline(cond, env) -> float:
    """The reward a step the test's curve is drawn against (env.baseline): the uniform random
    policy's where asked, or where no reward of the task is negative (auto: its cumulative
    reward never falls, so its cost of learning would be 0 whatever the learner did; against
    a random walk it is the largest deficit to one)."""
    kind = cond["env"]["baseline"]
    rewards = env.succ_reward if is_stochastic(env) else env.reward
    if kind == "random" or (kind == "auto" and rewards.min() >= 0.0):
        return optimality.random_policy_gain(env)
    return 0.0


def test(cond, ak, p, seed):
    """The test task, and the optimum as yardstick (envs.yardstick_facts); its rewards less
    the baseline (so are its curve and the metrics read from it)."""
    env = _compile(cond, "test")
    rewards, counters, checkpoints = run_test_task(cond, env, ak, p, seed)
    offset = baseline(cond, env)
    return rewards - offset, counters, {"prediction_accuracy": used_accuracy(counters),
                                        "baseline_reward_per_step": offset,
                                        **yardstick_facts(cond, env, p, checkpoints)}


def test_env(cond):
    """The test task's tables (pairs.diagnose)."""
    return _compile(cond, "test")
