"""Transmission routing in a wireless mesh network (paper Section III-C).

Nodes joined by wireless links; each link has a quality beta, and a hop over it costs a draw
from Beta(1, beta) (mean 1 / (1 + beta)). A message hops from node to node until it reaches its
destination (reward -cost + 10 on the last hop, -cost on the others); then a new message starts
between a random source and destination.

Environment-centric state s = (current node, destination), index node * n + destination;
states with node == destination are terminal (absorbing, value 0). Action a = send to the a-th
neighbour (neighbours sorted by node number). Agent-centric state: the neighbours' beta values
and whether each is the destination; as the betas are fixed, it is a function of s, so d = s,
and the agent-centric features of the pair (d, a) are (beta, is-destination) of link a
(``features``). Tabular agent-centric learners (shared features, abstract policy) see each link
as one agent-centric pair: (beta in one of ``beta_bins`` bins, is-destination) (``pair``).
"""
import math

import networkx as nx
import numpy as np

from ...errors import InputError
from ...jit import kernel
from ..tabular import TabularEnv


def build_graph(nodes: int, degree: int, randomise: bool, seed: int, where="env.network"):
    """The network: Havel-Hakimi's graph of ``nodes`` nodes of degree ``degree``, then (if
    ``randomise``) 10 x |E| connectivity- and degree-preserving double-edge swaps."""
    sequence = [degree] * nodes
    if not nx.is_graphical(sequence):
        raise InputError(f"{where}.degree", f"no simple graph has {nodes} nodes of degree "
                                            f"{degree} (the degree sequence is not graphical)")
    graph = nx.havel_hakimi_graph(sequence)
    if not nx.is_connected(graph):
        raise InputError(where, f"the Havel-Hakimi graph of {nodes} nodes of degree {degree} is "
                                f"disconnected ({nx.number_connected_components(graph)} parts): "
                                "some messages could never arrive")
    if randomise:
        edges = graph.number_of_edges()
        try:
            nx.connected_double_edge_swap(graph, nswap=10 * edges, seed=seed)
        except nx.NetworkXError as e:  # too few nodes or edges to swap (networkx's reason)
            raise InputError(f"{where}.randomise", f"{nodes} nodes of degree {degree} cannot "
                             f"be randomised ({str(e).rstrip('.')}); randomise=false keeps "
                             "the Havel-Hakimi graph") from None
    return graph


def link_betas(graph, low: float, high: float, seed: int) -> dict:
    """Each link's quality beta, log-uniform on [low, high] (one value per undirected link)."""
    rng = np.random.default_rng(seed)
    edges = sorted(tuple(sorted(e)) for e in graph.edges())
    values = np.exp(rng.uniform(math.log(low), math.log(high), len(edges)))
    return {e: float(v) for e, v in zip(edges, values)}


class Network:
    """The network as arrays: neighbours[i, a] and beta[i, a] of node i's a-th link."""

    def __init__(self, graph, betas: dict, degree: int):
        n = graph.number_of_nodes()
        self.n_nodes, self.degree = n, degree
        self.neighbours = np.zeros((n, degree), np.int64)
        self.beta = np.zeros((n, degree))
        for i in range(n):
            for a, j in enumerate(sorted(graph.neighbors(i))):
                self.neighbours[i, a] = j
                self.beta[i, a] = betas[tuple(sorted((i, j)))]

    def mean_cost(self) -> np.ndarray:
        return 1.0 / (1.0 + self.beta)


def make_network(cfg_net) -> Network:
    """The network a config (or plain mapping) describes (validated: graphical, connected,
    beta > 0)."""
    low, high = float(cfg_net["beta_low"]), float(cfg_net["beta_high"])
    if not 0 < low <= high:
        raise InputError("env.network.beta_low", f"link qualities must be 0 < beta_low <= "
                                                 f"beta_high, got {low:g}, {high:g}")
    graph = build_graph(int(cfg_net["nodes"]), int(cfg_net["degree"]), bool(cfg_net["randomise"]),
                        int(cfg_net["seed"]))
    return Network(graph, link_betas(graph, low, high, int(cfg_net["seed"])),
                   int(cfg_net["degree"]))


def compile_network(net: Network, arrival_reward: float, beta_low: float, beta_high: float,
                    beta_bins: int) -> TabularEnv:
    """The tables Algorithm 1's kernels read. ``reward`` holds each hop's expected reward
    (-1 / (1 + beta), + arrival_reward into the destination): the value iteration baseline and
    the tests use it; the run loop draws the cost itself."""
    n = net.n_nodes
    node = np.repeat(np.arange(n), n)           # s = node * n + destination
    dest = np.tile(np.arange(n), n)
    nxt = net.neighbours[node]                  # [nS, k]
    next_state = nxt * n + dest[:, None]
    arrive = nxt == dest[:, None]
    reward = -net.mean_cost()[node] + arrival_reward * arrive
    beta = net.beta[node]
    edges = np.linspace(math.log(beta_low), math.log(beta_high), beta_bins + 1)[1:-1]
    bins = np.searchsorted(edges, np.log(beta), side="right")
    features = np.stack([np.log(beta), arrive.astype(float)], axis=2)
    return TabularEnv(next_state=next_state.astype(np.int64), reward=reward,
                      agent_state=np.arange(n * n, dtype=np.int64), terminal=node == dest,
                      start=np.int64(1), coords=np.zeros((n * n, 0), np.int64),
                      dims=np.zeros(0, np.int64), wrap=np.zeros(0, np.bool_),
                      pair=(bins * 2 + arrive).astype(np.int64), features=features)


@kernel
def hop_cost(beta):
    """A draw from Beta(1, beta) by inversion: 1 - U ** (1 / beta)."""
    return 1.0 - np.random.random() ** (1.0 / beta)
