"""Wireless mesh network routing (Section III-C) in the experiment protocol.

One task, no training task: the paper's network agent learns its routes and its agent-centric
predictor in the same run ("predictions used after 1000 transmissions"), and knowledge moves
between environment-centric states (node, destination) that share agent-centric features. So
``train`` only makes fresh agent-centric knowledge, and run.train_steps is 0 in Fig. 9.

The run loop (``network_kernel``) is Algorithm 1's ``choose``/``learn`` with the network's
dynamics: a hop's cost is drawn from Beta(1, beta); a message that arrives, or that has made
``max_hops`` hops (then it is dropped), is followed by a new one between a random source and a
different random destination. The abstract policy, which needs "other environment-centric
states" whose greedy actions it abstracts, is rebuilt from the current Q every
``abstract_rebuild_every`` steps.

Beyond the paper: at ``checkpoints`` evenly spaced steps the greedy policy of the current Q is
evaluated exactly with the known mean costs: its expected reward per transmission, over
messages between uniformly random distinct nodes, is (expected reward per message) / (expected
hops per message) (renewal-reward). The optimal policy of the same MDP (value iteration on the
mean rewards, gamma as the learner's) is evaluated the same way, and the run's summary holds
the gap between the two at the end.
"""
import functools
from dataclasses import dataclass, field

import numpy as np

from ... import jit
from ...core import algorithm as alg
from ...core import optimality
from ...core.algorithm import greedy_actions
from ...core.methods import ABSTRACT_POLICY, abstract_policy_learn
from ...jit import kernel
from ...learners import mlp
from ...schema import check, key
from .. import EnvFamilyConfig, new_env_knowledge
from . import env as nw

N_FEATURES = 2  # log beta, is-destination


@dataclass
class NetworkConfig:
    nodes: int = key("nodes of the mesh", lo=2)
    degree: int = key("links per node (Havel-Hakimi)", lo=1)
    seed: int = key("the network's seed (graph and link qualities)", lo=0)
    randomise: bool = key("degree- and connectivity-preserving edge swaps")
    beta_low: float = key("link quality beta, log-uniform from", lo=0, lo_open=True)
    beta_high: float = key("to", lo=0, lo_open=True)
    beta_bins: int = key("bins of beta for shared features and abstract policy", lo=1)
    arrival_reward: float = key("the reward on arrival")
    max_hops: int = key("hops after which a message is dropped", lo=1)
    abstract_rebuild_every: int = key("steps between rebuilds of the abstract policy", lo=1)
    checkpoints: int = key("evaluations of the greedy policy in a run", lo=1)


@dataclass
class NetworkEnvConfig(EnvFamilyConfig):
    """conf/env/network.yaml's keys (its values and their reasons are there)."""
    test_map: str = key("a name for the summary's env column")
    network: NetworkConfig = field(default_factory=NetworkConfig)
METRICS = {
    "greedy_reward_per_step": "expected reward per transmission of the final greedy policy",
    "optimal_reward_per_step": "the same of the optimal policy (value iteration)",
    "gap_to_optimal": "the optimal policy's less the greedy policy's",
}


def validate(cfg) -> None:
    check(cfg.env, NetworkEnvConfig, "env")
    nw.make_network(cfg.env.network)  # not graphical, disconnected, beta_low > beta_high


def task_names(env_cfg) -> tuple:
    """No files: the training network is generated, the test one named by ``test_map``."""
    return "", str(env_cfg.get("test_map", "network"))


def env_texts(cond) -> list:
    return []  # the network is all in the config, which the run's hash covers


@functools.lru_cache(maxsize=8)
def _task(net_items: tuple):
    """The network and its tables, built once per process for a configuration."""
    nc = dict(net_items)
    net = nw.make_network(nc)
    env = nw.compile_network(net, float(nc["arrival_reward"]), float(nc["beta_low"]),
                             float(nc["beta_high"]), int(nc["beta_bins"]))
    return net, env


def _items(cond) -> tuple:
    return tuple(sorted(cond["env"]["network"].items()))


def task_of(cond):
    return _task(_items(cond))


@functools.lru_cache(maxsize=8)
def _optimum(net_items: tuple, gamma: float) -> float:
    """The value-iteration policy's expected reward per transmission, once per network."""
    _, env = _task(net_items)
    return optimal_reward_per_step(env, gamma, int(dict(net_items)["max_hops"]))


def train(cond, p, seed):
    """No training task (see the module's docstring): fresh agent-centric knowledge, with the
    feed-forward predictor's initial weights drawn from the run's seed."""
    _, env = task_of(cond)
    mc = cond["mlp"]
    weights = mlp.initial_weights(N_FEATURES, mc["hidden"], seed)
    ak = alg.new_agent_knowledge(int(env.pair.max()) + 1, 0, cond["sf_q_init"], weights,
                                 mc["history"])
    return ak, {}


def test(cond, ak, p, seed):
    net, env = task_of(cond)
    nc = cond["env"]["network"]
    n_states, n_actions = env.next_state.shape
    ek = new_env_knowledge(cond, n_states, n_actions, p.learner)
    steps = cond["steps"]
    checkpoints = np.unique(np.linspace(0, steps, int(nc["checkpoints"]) + 1).round()
                            ).astype(np.int64)
    greedy = np.zeros(len(checkpoints))
    rewards = np.zeros(steps)
    counters = np.zeros(alg.N_COUNTERS, np.int64)
    run = network_kernel(int(p.learner), int(p.method), alg.kernel_predictor(p), bool(p.prior))
    jit.call(run, env, net.beta, float(nc["arrival_reward"]), ek, ak, p, np.int64(steps),
             np.int64(seed), np.int64(nc["max_hops"]), np.int64(nc["abstract_rebuild_every"]),
             checkpoints, greedy, rewards, counters)
    optimal = _optimum(_items(cond), float(p.gamma))
    extra = {"optimal_reward_per_step": optimal,
             "greedy_reward_per_step": float(greedy[-1]),
             "gap_to_optimal": optimal - float(greedy[-1]),
             "_series": {"greedy_reward_per_step": (checkpoints, greedy)}}
    return rewards, counters, extra


# --------------------------------------------------------------------------------- kernels
@kernel
def new_message(n):
    """A uniformly random (source, destination) pair of distinct nodes, as a state."""
    dest = int(np.random.random() * n)
    src = int(np.random.random() * (n - 1))
    if src >= dest:
        src += 1
    return src * n + dest


@kernel
def reward_per_step(env, policy, max_hops):
    """Expected reward per transmission of a deterministic routing policy, messages between
    uniformly random distinct nodes, each dropped after max_hops hops (renewal-reward)."""
    n_states = env.next_state.shape[0]
    total_reward = 0.0
    total_hops = 0.0
    for s0 in range(n_states):
        if env.terminal[s0]:
            continue
        s = s0
        for _ in range(max_hops):
            a = policy[s]
            total_reward += env.reward[s, a]
            total_hops += 1.0
            s = env.next_state[s, a]
            if env.terminal[s]:
                break
    return total_reward / total_hops


def value_iteration(env, gamma, tol):
    """Q* of the routing MDP with the mean rewards (deterministic next states)."""
    return optimality.value_iteration(env.next_state, env.reward, env.terminal, gamma, tol)


def optimal_reward_per_step(env, gamma, max_hops) -> float:
    return float(reward_per_step(env, greedy_actions(value_iteration(env, gamma, 1e-10)),
                                 max_hops))


@functools.lru_cache(maxsize=None)
def network_kernel(learner, method, predictor, prior=False):
    """The network's run loop around Algorithm 1's choose and learn (constants folded as in
    algorithm.task_kernel; no confident predicate, no sensing errors)."""

    @kernel
    def run(env, beta, arrival, ek, ak, p, n_steps, seed, max_hops, rebuild_every, checkpoints,
            greedy, rewards, counters):
        np.random.seed(seed)
        n_states = env.next_state.shape[0]
        n = int(np.sqrt(n_states) + 0.5)
        s = new_message(n)
        hops = 0
        c = 0
        for t in range(n_steps):
            while c < checkpoints.shape[0] and checkpoints[c] == t:
                greedy[c] = reward_per_step(env, greedy_actions(ek.Q), max_hops)
                c += 1
            if method == ABSTRACT_POLICY and t > 0 and t % rebuild_every == 0:
                ak.abstract_greedy[:] = 0
                abstract_policy_learn(ak.abstract_greedy, env.pair, ek.Q, ek.visits,
                                      env.terminal, env.agent_state)
            d = s  # the agent-centric features are a function of s (envs/network.py)
            a = alg.choose(env, ek, ak, p, learner, method, predictor, False, prior, s, d, t,
                           counters)
            s2 = env.next_state[s, a]
            r = -nw.hop_cost(beta[s // n, a])
            if env.terminal[s2]:
                r += arrival
            alg.learn(env, ek, ak, p, learner, method, predictor, False, False, prior, 0.0, s, d,
                      a, s2, s2, s2, r, counters)
            rewards[t] = r
            hops += 1
            if hops >= max_hops:  # the message dropped: an on-policy learner's update of
                alg.release(env, ek, p, learner, np.int64(-1), counters)  # it has no a'
            if env.terminal[s2] or hops >= max_hops:
                s = new_message(n)
                hops = 0
            else:
                s = s2
        while c < checkpoints.shape[0]:
            greedy[c] = reward_per_step(env, greedy_actions(ek.Q), max_hops)
            c += 1

    return run
