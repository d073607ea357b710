"""Grid world navigation (Section III-A) in the experiment protocol: tables, one kernel call
per task."""
import functools
from dataclasses import dataclass, field

from ...core import algorithm as alg
from ...core import optimality
from ...core.metrics import checkpoint_steps, epsilon_optimal_step
from ...errors import InputError
from ...schema import check, key
from .. import EnvFamilyConfig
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


TASK_WORD = "map"  # how a figure's title names a task
METRICS = {
    "prediction_accuracy": "share of the predictions used whose s'^ was the real next state",
    "optimal_reward_per_step": "reward per step of the optimal policy (value iteration, the "
                               "run's gamma) from the start",
    "final_policy_gap": "that less the final greedy policy's (0: as good as optimal)",
    "epsilon_optimal_step": "the first checkpoint from which the greedy policy stays "
                            "epsilon-optimal; the run's length + 1 if it is not at the end "
                            "(censored: 'never' sorts last)",
    "ends_epsilon_optimal": "1 if the final greedy policy is epsilon-optimal, else 0",
    "epsilon_tolerance": "epsilon: run.epsilon_optimal x (the optimal reward per step - the "
                         "random policy's)",
}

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


def _compile(cond, name):
    text = grid.read_text(grid.resolve_map_path(name), name)  # the key: an edited map compiles again
    return _compiled(name, text, tuple(sorted(cond["env"]["rewards"].items())),
                     cond["env"]["goal"])


@functools.lru_cache(maxsize=64)
def _compiled(name, text, rewards, goal):
    """A worker parses and compiles each map once, not twice per run (that takes longer than a
    Q-learning run's kernel); the grid kernels never write an env's tables."""
    return grid.compile_grid(grid.parse_map(text, str(name), max_cells=None),  # validated
                             dict(rewards), goal)


def train(cond, p, seed):
    """The training task; returns (agent-centric knowledge, facts about the training)."""
    env = _compile(cond, cond["train_map"])
    ak = alg.new_agent_knowledge(env.pair.size, len(env.dims), cond["sf_q_init"])
    ek = new_env_knowledge(cond, env.next_state.shape[0], env.next_state.shape[1], p.learner)
    alg.run_task(env, ek, ak, p, cond["train_steps"], seed)
    return ak, {}


@functools.lru_cache(maxsize=64)
def _yardstick(env, gamma):
    """(the optimal policy's reward per step, the random policy's), once per compiled task."""
    q_star = optimality.value_iteration(env.next_state, env.reward, env.terminal, gamma,
                                        optimality.TOL)
    return optimality.gain(env, q_star), optimality.random_policy_gain(env)


def test(cond, ak, p, seed):
    """The test task, and the optimum as yardstick: at run.policy_checkpoints evenly spaced
    steps, the reward per step of the greedy policy of Q against the optimal policy's
    (optimality.py; ties to the first action, which makes the policy's gain exact: with ties
    at random it is a Markov chain's), as a curve, its final value and the time to an
    epsilon-optimal policy."""
    env = _compile(cond, cond["test_map"])
    ek = new_env_knowledge(cond, env.next_state.shape[0], env.next_state.shape[1], p.learner)
    at = checkpoint_steps(cond["steps"], cond["policy_checkpoints"])
    rewards, counters, snaps = alg.run_task(env, ek, ak, p, cond["steps"], seed, snapshot_at=at)
    extra = {"prediction_accuracy": used_accuracy(counters)}
    if len(at):
        best, random = _yardstick(env, float(p.gamma))
        gaps = best - optimality.gains(env, snaps)
        epsilon = cond["epsilon_optimal"] * (best - random)
        step = epsilon_optimal_step(at, gaps, epsilon)
        extra.update(optimal_reward_per_step=best, final_policy_gap=float(gaps[-1]),
                     epsilon_tolerance=float(epsilon),
                     epsilon_optimal_step=cond["steps"] + 1 if step is None else step,
                     ends_epsilon_optimal=float(step is not None),
                     _series={"policy_gap": (at, gaps)})
    return rewards, counters, extra


def test_env(cond):
    """The test task's tables (pairs.diagnose)."""
    return _compile(cond, cond["test_map"])
