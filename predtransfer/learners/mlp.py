"""A feed-forward network with one hidden layer as the agent-centric learner L_a (Section III-C:
the network routing example, where it predicts a hop's reward from the link's features).

tanh hidden units, a linear output, squared error, plain stochastic gradient descent over the
history of the most recent transitions (a ring buffer in AgentKnowledge), in a random order
drawn from numba's generator (so runs stay deterministic). Each retraining continues from the
current weights, as MATLAB's ``train`` does with an existing network. A numba kernel, not
scikit-learn: the network is retrained every 1000 steps inside the run loop, and a
scikit-learn fit from Python each time would cost more than the whole run.

Fields of AgentKnowledge used: mlp_w1[f, H], mlp_b1[H], mlp_w2[H], mlp_b2[1], mlp_x[history, f],
mlp_y[history], mlp_count = [transitions seen, transitions the weights were last trained on].
"""
import numpy as np

from ..jit import inline_kernel, kernel


@inline_kernel
def predict(ak, x):
    """The network's output for the feature vector x."""
    w1, b1, w2 = ak.mlp_w1, ak.mlp_b1, ak.mlp_w2
    y = ak.mlp_b2[0]
    for h in range(b1.shape[0]):
        z = b1[h]
        for j in range(x.shape[0]):
            z += x[j] * w1[j, h]
        y += w2[h] * np.tanh(z)
    return y


@kernel
def fit(ak, n, epochs, rate):
    """``epochs`` passes of per-sample gradient descent over the first n buffered samples."""
    w1, b1, w2, b2 = ak.mlp_w1, ak.mlp_b1, ak.mlp_w2, ak.mlp_b2
    X, Y = ak.mlp_x, ak.mlp_y
    H = b1.shape[0]
    hidden = np.empty(H)
    order = np.arange(n)
    for _ in range(epochs):
        for i in range(n - 1, 0, -1):  # Fisher-Yates shuffle
            j = int(np.random.random() * (i + 1))
            order[i], order[j] = order[j], order[i]
        for k in range(n):
            x = X[order[k]]
            y = b2[0]
            for h in range(H):
                z = b1[h]
                for j in range(x.shape[0]):
                    z += x[j] * w1[j, h]
                hidden[h] = np.tanh(z)
                y += w2[h] * hidden[h]
            err = y - Y[order[k]]
            b2[0] -= rate * err
            for h in range(H):
                g = err * w2[h] * (1.0 - hidden[h] * hidden[h])
                w2[h] -= rate * err * hidden[h]
                b1[h] -= rate * g
                for j in range(x.shape[0]):
                    w1[j, h] -= rate * g * x[j]


@inline_kernel
def observe(ak, x, r, retrain_every, epochs, rate):
    """Record a transition's features and reward; retrain every ``retrain_every`` of them on
    the buffer's (the most recent) ones."""
    history = ak.mlp_y.shape[0]
    i = ak.mlp_count[0] % history
    for j in range(x.shape[0]):
        ak.mlp_x[i, j] = x[j]
    ak.mlp_y[i] = r
    ak.mlp_count[0] += 1
    if ak.mlp_count[0] % retrain_every == 0:
        n = min(ak.mlp_count[0], history)
        fit(ak, n, epochs, rate)
        ak.mlp_count[1] = ak.mlp_count[0]


def initial_weights(n_features: int, hidden: int, seed: int) -> dict:
    """Small random weights (Glorot-uniform), from the run's seed."""
    rng = np.random.default_rng(seed)
    limit = np.sqrt(6.0 / max(n_features + hidden, 1))
    return {"mlp_w1": rng.uniform(-limit, limit, (n_features, hidden)),
            "mlp_b1": np.zeros(hidden),
            "mlp_w2": rng.uniform(-limit, limit, hidden),
            "mlp_b2": np.zeros(1)}
