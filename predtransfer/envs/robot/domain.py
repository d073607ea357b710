"""Simulated robot navigation (Section III-B) in the experiment protocol.

The simulator steps in Python (pymunk); Algorithm 1 is the same pair of kernels as in the grid
world (algorithm.step_kernels), called once per action. Training ends when the training task
has been solved ``env.training_solves`` times (the paper: 10), or after run.train_steps actions
if it has not; the test lasts run.steps actions (3600 s / 0.5 s = 7200: one simulated hour).

Prediction accuracy (the paper: "only 74% accurate" during the test, undefined), of the
prediction <s'^, r^> for the action executed, under four definitions:
- ``prediction_accuracy`` (used): over the test steps where the knowledge transfer predicate
  held for that action, s'^ is the observed pose cell and r^ is within ``reward_tolerance`` of
  the observed reward (half the gap between the step and collision rewards);
- ``accuracy_trusted``: the same over every test step where the pair is trusted, T_a > t_a;
- ``accuracy_trusted_pose``: over the trusted steps, the pose cell alone;
- ``accuracy_trusted_near``: over the trusted steps, the pose within one cell (x, y and
  heading each within one bin).

Touching the beacon (``env.goal``): ``restart``, the paper's "relocated to the start state",
makes the start pose the transition's s' (learners and predictor see the jump); ``absorbing``
ends the trial in an absorbing state of value 0, and the predictor learns the pose cell the
robot touched the beacon from.
"""
import math
from dataclasses import dataclass, field
from typing import List

import numpy as np

from ...core import algorithm as alg
from ...core.methods import PREDICTION
from ...core.seeding import phase_seeds
from ...errors import InputError
from ...schema import check, key, need
from .. import EnvFamilyConfig
from .. import file_task_names as task_names, new_env_knowledge  # noqa: F401
from . import env as rb


@dataclass
class Rewards:
    collision: float = key("an action that drives into a wall")
    step: float = key("any other action")
    beacon: float = key("touching the beacon")


@dataclass
class States:
    nx: int = key("environment-centric x bins", lo=1)
    ny: int = key("y bins", lo=1)
    n_headings: int = key("heading bins", lo=1)
    range_bins: List[float] = key("the range sensors' bin edges, increasing (m)",
                                  each={"lo": 0, "lo_open": True})


@dataclass
class RobotEnvConfig(EnvFamilyConfig):
    """conf/env/robot.yaml's keys (its values and their sources are there)."""
    train_map: str = key("the training enclosure: a shipped name or a path")
    test_map: str = key("the test enclosure")
    rewards: Rewards = field(default_factory=Rewards)
    robot: rb.RobotSpec = field(default_factory=rb.RobotSpec)
    states: States = field(default_factory=States)
    goal: str = key("touching the beacon: the start pose as s' | an absorbing state",
                    choices=("restart", "absorbing"))
    training_solves: int = key("beacon touches that end training", lo=1)
    reward_tolerance: float = key("prediction accuracy: r^ within this of r", lo=0)


def spec_of(env_cfg) -> rb.RobotSpec:
    return rb.RobotSpec(**{k: float(v) for k, v in env_cfg["robot"].items()})


TASK_WORD = "enclosure"  # how a figure's title names a task
METRICS = {
    "training_actions": "actions the training task took",
    "training_solves": "beacon touches in training",
    "test_solves": "beacon touches in the test",
    "prediction_accuracy": "the predictions used: pose cell and reward right",
    "accuracy_trusted": "every trusted step: pose cell and reward right",
    "accuracy_trusted_pose": "every trusted step: pose cell right",
    "accuracy_trusted_near": "every trusted step: pose within one cell",
}

def validate(cfg) -> None:
    env = cfg.env
    check(env, RobotEnvConfig, "env")
    steps = env.robot.action_seconds / env.robot.dt
    need(abs(steps - round(steps)) < 1e-9, "env.robot.action_seconds",
         "must be a whole number of physics steps (env.robot.dt)")
    bins = list(env.states.range_bins)
    need(bins == sorted(bins), "env.states.range_bins",
         f"must be increasing distances > 0, got {bins}")
    spec = spec_of(env)
    for task in ("train_map", "test_map"):
        try:
            rb.Simulator(rb.load_enclosure(str(env[task]), spec.radius), spec)
        except InputError as e:
            raise InputError(f"env.{task}={e.where}", e.problem) from None


def env_texts(cond) -> list:
    return [rb.resolve_enclosure_path(cond[k]).read_text() for k in ("train_map", "test_map")]


class RobotTask:
    """One enclosure: the simulator, the discretisation and the tables the kernels read."""

    def __init__(self, env_cfg, name):
        self.spec = spec_of(env_cfg)
        self.enclosure = rb.load_enclosure(name, self.spec.radius)
        self.sim = rb.Simulator(self.enclosure, self.spec)
        st = env_cfg["states"]
        self.disc = rb.Discretisation(self.enclosure.bounds, int(st["nx"]), int(st["ny"]),
                                      int(st["n_headings"]),
                                      tuple(float(b) for b in st["range_bins"]))
        self.env = self.disc.tabular_env()
        # _near's tables as Python ints: read at every trusted step
        self._near_tables = (self.env.coords.tolist(), self.env.dims.tolist(),
                             self.env.wrap.tolist())
        self.rewards = {k: float(v) for k, v in env_cfg["rewards"].items()}  # read every step
        self.tolerance = float(env_cfg["reward_tolerance"])
        self.restart = env_cfg["goal"] == "restart"

    def observe(self) -> tuple:
        """(s, d) of the robot's current pose."""
        sim = self.sim
        return self.disc.state(*sim.pose), self.disc.agent_state(sim.ranges(),
                                                                 sim.beacon_in_view())

    def step(self, a) -> tuple:
        """Execute action a: (s_seen, d2, r, touched), the pose cell and agent-centric state
        the robot observes after it (before any reset to the start) and the reward."""
        collided, touched = self.sim.act(a)
        s_seen, d2 = self.observe()
        rw = self.rewards
        r = rw["beacon"] if touched else rw["collision"] if collided else rw["step"]
        return s_seen, d2, r, touched

    def run(self, ek, ak, p, n_steps, seed, stop_after_solves=0, trace=None):
        """Algorithm 1 for up to n_steps actions; returns (rewards, counters, solves, accuracy).

        ``stop_after_solves`` > 0 ends the task at that many beacon touches. ``trace``: a list
        that receives the (x, y) of every pose, with None where the robot is put back at start.
        """
        act, observe, prediction_for = alg.step_kernels_for(p)
        alg.seed_kernels(seed)
        env, sim = self.env, self.sim
        counters = np.zeros(alg.N_COUNTERS, np.int64)
        rewards = np.zeros(n_steps)
        sim.reset()
        s, d = self.observe()
        solves = 0
        tally = np.zeros(6, np.int64)  # used, used right, trusted, right, pose right, near
        measure = p.method == PREDICTION
        for t in range(n_steps):
            a = act(env, ek, ak, p, s, d, t, counters)
            fired = trusted = False
            if measure:
                fired, s_hat, r_hat = prediction_for(env, ek, ak, p, s, d, a, t)
                trusted = ak.T_a[env.pair[d, a]] > p.t_a
            s_seen, d2, r, touched = self.step(a)
            if trace is not None:
                trace.append(sim.pose[:2])
            if touched:
                sim.reset()
                if trace is not None:
                    trace.append(None)
                if self.restart:  # the transition's s' is the start pose (see module doc)
                    s_seen, d2 = self.observe()
            s2 = self.disc.terminal_state if touched and not self.restart else s_seen
            if fired or trusted:
                pose = s_hat == s_seen
                right = pose and abs(r_hat - r) <= self.tolerance
                tally += (fired, fired and right, trusted, trusted and right, trusted and pose,
                          trusted and self._near(s_hat, s_seen))
            observe(env, ek, ak, p, s, d, a, s2, s_seen, d2, r, counters)
            rewards[t] = r
            if touched:
                solves += 1
                if solves == stop_after_solves:
                    rewards = rewards[:t + 1]
                    break
                s, d = self.observe()
            else:
                s, d = s2, d2
        alg.end_task(env, ek, ak, int(p.method))
        used, used_right, trusted, right, pose, near = (int(n) for n in tally)

        def share(k, n):
            return k / n if n else math.nan
        accuracy = {"prediction_accuracy": share(used_right, used),
                    "accuracy_trusted": share(right, trusted),
                    "accuracy_trusted_pose": share(pose, trusted),
                    "accuracy_trusted_near": share(near, trusted)}
        return rewards, counters, solves, accuracy

    def _near(self, s_a, s_b) -> bool:
        """Every state variable within one bin (headings the shorter way round)."""
        coords, dims, wrap = self._near_tables
        for j, (a, b) in enumerate(zip(coords[s_a], coords[s_b])):
            diff = abs(a - b)
            if wrap[j]:
                diff = min(diff, dims[j] - diff)
            if diff > 1:
                return False
        return True

    def new_env_knowledge(self, cond, learner):
        return new_env_knowledge(cond, self.disc.n_states, len(rb.ACTION_NAMES), learner)


def train(cond, p, seed, trace=None):
    task = RobotTask(cond["env"], cond["train_map"])
    ak = alg.new_agent_knowledge(task.env.pair.size, 3, cond["sf_q_init"])
    rewards, _, solves, _ = task.run(task.new_env_knowledge(cond, p.learner), ak, p,
                                     cond["train_steps"], seed,
                                     int(cond["env"]["training_solves"]), trace)
    return ak, {"training_solves": solves, "training_actions": len(rewards)}


def test(cond, ak, p, seed, trace=None):
    task = RobotTask(cond["env"], cond["test_map"])
    rewards, counters, solves, accuracy = task.run(task.new_env_knowledge(cond, p.learner), ak,
                                                   p, cond["steps"], seed, trace=trace)
    return rewards, counters, {**accuracy, "test_solves": solves}


def _last_trial(trace) -> list:
    """The poses of the last trial that reached the beacon (from start to touch)."""
    ends = [i for i, pose in enumerate(trace) if pose is None]
    if not ends:
        return [pose for pose in trace if pose is not None]
    begin = ends[-2] + 1 if len(ends) > 1 else 0
    return trace[begin:ends[-1]]


def sample_trajectories(cond, seed=0) -> dict:
    """Fig. 7: {enclosure name: (Enclosure, Discretisation, last successful trial's (x, y))} for
    the training task and the test task of run ``seed`` of a condition."""
    p = alg.Params(**cond["params"])
    train_seed, test_seed = phase_seeds(cond["root_seed"], seed)
    train_trace, test_trace = [], []
    ak, _ = train(cond, p, train_seed, trace=train_trace)
    test(cond, ak, p, test_seed, trace=test_trace)
    out = {}
    for which, trace in (("train_map", train_trace), ("test_map", test_trace)):
        task = RobotTask(cond["env"], cond[which])
        start = task.enclosure.start[:2]
        out[cond[which]] = (task.enclosure, task.disc, [start] + _last_trial(trace))
    return out
