"""Network routing (Section III-C): the graph, hop costs, value iteration by hand, the
feed-forward predictor, and bad networks."""
import networkx as nx
import numpy as np
import pytest

from predtransfer.core import algorithm as alg
from predtransfer.envs.network import domain
from predtransfer.envs.network import env as nw
from predtransfer.errors import InputError
from predtransfer.learners import mlp
from predtransfer.run.config import validate
from tests.helpers import make_cfg


def test_the_network_is_5_regular_connected_and_randomised():
    cfg = make_cfg(["figure=fig9"]).env.network
    g = nw.build_graph(cfg.nodes, cfg.degree, True, cfg.seed)
    assert g.number_of_nodes() == 64 and set(dict(g.degree()).values()) == {5}
    assert nx.is_connected(g)
    lattice = nw.build_graph(cfg.nodes, cfg.degree, False, cfg.seed)
    assert nx.diameter(g) < nx.diameter(lattice)  # the swaps did randomise it
    net = nw.make_network(cfg)
    assert (net.beta >= cfg.beta_low).all() and (net.beta <= cfg.beta_high).all()
    # a link has one quality, seen from both ends
    i, a = 3, 2
    j = net.neighbours[i, a]
    assert net.beta[j, list(net.neighbours[j]).index(i)] == net.beta[i, a]


@nw.kernel
def _costs(beta, n, seed):
    np.random.seed(seed)
    out = np.empty(n)
    for k in range(n):
        out[k] = nw.hop_cost(beta)
    return out


@pytest.mark.parametrize("beta", [0.1, 1.0, 7.5])
def test_hop_costs_have_mean_one_over_one_plus_beta(beta):
    x = _costs(beta, 200_000, 1)
    assert ((x >= 0) & (x <= 1)).all()
    se = x.std() / np.sqrt(len(x))
    assert abs(x.mean() - 1 / (1 + beta)) < 4 * se


def test_value_iteration_on_a_hand_made_network():
    """A 4-cycle 0-1-2-3-0 with one bad link (0-1, mean cost 0.9; the others 0.1). From 0 to 1
    the way round costs less (0.3 vs 0.9), but with gamma 0.9 the direct hop is worth more
    (9.1 vs 7.83): the discounted optimum favours short routes."""
    g = nx.cycle_graph(4)
    betas = {(0, 1): 1 / 0.9 - 1, (1, 2): 9.0, (2, 3): 9.0, (0, 3): 9.0}
    env = nw.compile_network(nw.Network(g, betas, 2), 10.0, 0.1, 10.0, 5)
    q = domain.value_iteration(env, 0.9, 1e-12)
    s = 0 * 4 + 1
    assert q[s, 0] == pytest.approx(10 - 0.9)            # neighbour 1: direct
    assert q[s, 1] == pytest.approx(-0.1 + 0.9 * (-0.1 + 0.9 * (10 - 0.1)))  # via 3, 2
    assert domain.greedy_actions(q)[s] == 0                  # the direct hop is still better here


def test_the_predictor_learns_a_known_beta_to_reward_mapping():
    weights = mlp.initial_weights(2, 10, 0)
    ak = alg.new_agent_knowledge(1, 0, 0.0, weights, 10_000)
    rng = np.random.default_rng(0)
    np.random.seed(0)
    for _ in range(20_000):
        beta = np.exp(rng.uniform(np.log(0.1), np.log(10)))
        dest = float(rng.random() < 0.2)
        x = np.array([np.log(beta), dest])
        mlp.observe(ak, x, -1 / (1 + beta) + 10 * dest, 1000, 5, 0.01)
    assert ak.mlp_count[1] == 20_000
    for beta in np.geomspace(0.1, 10, 9):
        for dest in (0.0, 1.0):
            y = mlp.predict(ak, np.array([np.log(beta), dest]))
            assert y == pytest.approx(-1 / (1 + beta) + 10 * dest, abs=0.1), (beta, dest)


@pytest.mark.parametrize("override, problem", [
    ("env.network.degree=5 env.network.nodes=5", "not graphical"),
    ("env.network.degree=3 env.network.nodes=7", "not graphical"),
    ("env.network.degree=1", "disconnected"),
    ("env.network.beta_low=0", "env.network.beta_low"),
    ("env.network.beta_low=-1", "env.network.beta_low"),
    ("env.network.beta_low=20", "beta_low <= beta_high"),
])
def test_bad_networks_are_named_with_their_problem(override, problem):
    with pytest.raises(InputError, match=problem):
        validate(make_cfg(["figure=fig9", *override.split()]))
