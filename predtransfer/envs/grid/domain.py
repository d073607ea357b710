"""Grid world navigation (Section III-A) in the experiment protocol: tables, one kernel call
per task."""
import functools
from dataclasses import dataclass, field

from ...core import algorithm as alg
from ...errors import InputError
from ...schema import check, key
from .. import YARDSTICK_METRICS, EnvFamilyConfig, run_test_task, yardstick_facts
from .. import file_task_names as task_names, new_env_knowledge, used_accuracy  # noqa: F401
from . import env as grid


@dataclass
class Rewards:
    open: float = key("moving onto an open cell")
    wall: float = key("moving into a wall (no move)")
    lava: float = key("moving into lava")
    goal: float = key("moving into the goal")


@dataclass
class GridEnvConfig(EnvFamilyConfig):
    """conf/env/grid.yaml's keys (its values and their sources are there)."""
    train_map: str = key("the training map: a shipped name or a path")
    test_map: str = key("the test map: a shipped name or a path")
    rewards: Rewards = field(default_factory=Rewards)
    goal: str = key("the goal move's transition", choices=grid.GOAL_TRANSITIONS)
    train_actions: str = key("the training task's actions: as in the test, or each one's "
                             "effect mirrored (up-down, left-right)",
                             choices=tuple(grid.ACTION_EFFECTS))


TASK_WORD = "map"  # how a figure's title names a task
METRICS = {"prediction_accuracy": "share of the predictions used whose s'^ was the real next state",
           **YARDSTICK_METRICS}


def validate(cfg) -> None:
    check(cfg.env, GridEnvConfig, "env")
    most = None if cfg.run.allow_large else grid.MAX_MAP_CELLS
    for name in ("train_map", "test_map"):
        try:
            grid.load_map(str(cfg.env[name]), most)
        except InputError as e:
            raise InputError(f"env.{name}={e.where}", e.problem) from None
    for name in cfg.figure.maps:
        grid.load_map(str(name), most)


def env_texts(cond) -> list:
    return [grid.resolve_map_path(cond[k]).read_text() for k in ("train_map", "test_map")]


def _compile(cond, name, actions="same"):
    text = grid.read_text(grid.resolve_map_path(name), name)  # the key: an edited map compiles again
    return _compiled(name, text, tuple(sorted(cond["env"]["rewards"].items())),
                     cond["env"]["goal"], actions)


@functools.lru_cache(maxsize=64)
def _compiled(name, text, rewards, goal, actions):
    """A worker parses and compiles each map once, not twice per run (that takes longer than a
    Q-learning run's kernel); the grid kernels never write an env's tables."""
    env = grid.compile_grid(grid.parse_map(text, str(name), max_cells=None),  # validated
                            dict(rewards), goal)
    return grid.with_action_effects(env, grid.ACTION_EFFECTS[actions])


def train(cond, p, seed):
    """The training task; returns (agent-centric knowledge, facts about the training)."""
    env = _compile(cond, cond["train_map"], cond["env"].get("train_actions", "same"))
    ak = alg.new_agent_knowledge(env.pair.size, len(env.dims), cond["sf_q_init"])
    ek = new_env_knowledge(cond, env.next_state.shape[0], env.next_state.shape[1], p.learner)
    alg.run_task(env, ek, ak, p, cond["train_steps"], seed)
    return ak, {}


def test(cond, ak, p, seed):
    """The test task, and the optimum as yardstick (envs.yardstick_facts)."""
    env = _compile(cond, cond["test_map"])
    rewards, counters, checkpoints = run_test_task(cond, env, ak, p, seed)
    return rewards, counters, {"prediction_accuracy": used_accuracy(counters),
                               **yardstick_facts(cond, env, p, checkpoints)}


def test_env(cond):
    """The test task's tables (pairs.diagnose)."""
    return _compile(cond, cond["test_map"])
