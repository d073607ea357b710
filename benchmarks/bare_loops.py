"""Bare numba loops of Algorithm 1's two hottest cases, the yardstick of ``make bench``.

The same update, the same random stream and the same tie-breaking as the general kernel
(algorithm.task_kernel): Q-learning without transfer, and Q-learning with transfer by
prediction (the novel predicate, the gamma = 0 predictor, clipped predicted states), over
plain arrays with no counters, no options and no structs. On the same task and seed they must
give the very rewards the general kernel gives (tested), so the speed ratio compares equal work.
"""
import numpy as np
from numba import njit

# the kernels' own array-level parts (no structs, no counters): the same draws, the same ties
from predtransfer.learners.q_learning import epsilon_greedy, q_update


@njit(cache=True)
def q_learning(next_state, reward, terminal, start, Q, n_steps, alpha, gamma, epsilon, seed,
               rewards):
    """Q-learning without transfer (eq. 2), random ties, epsilon-greedy."""
    np.random.seed(seed)
    s = start
    for t in range(n_steps):
        a = epsilon_greedy(Q, s, epsilon, True)
        s2 = next_state[s, a]
        r = reward[s, a]
        q_update(Q, terminal, s, a, s2, r, alpha, gamma)
        rewards[t] = r
        s = start if terminal[s2] else s2


@njit(cache=True)
def q_learning_prediction(next_state, reward, terminal, start, agent_state, coords, dims, Q,
                          T_e, T_a, delta, r_hat, n_steps, alpha, gamma, epsilon, t_a, t_e,
                          predictor_alpha, seed, rewards):
    """Q-learning with transfer by prediction: for each action, if T_a[d,a] > t_a and
    T_e[s,a] < t_e, a Q update with the predicted <s'^, r^>; then act, learn, train."""
    np.random.seed(seed)
    n_actions = Q.shape[1]
    height, width = dims[0], dims[1]
    s = start
    for t in range(n_steps):
        d = agent_state[s]
        for a in range(n_actions):
            i = d * n_actions + a
            if T_a[i] > t_a and T_e[s, a] < t_e:
                y = min(max(coords[s, 0] + int(np.rint(delta[i, 0])), 0), height - 1)
                x = min(max(coords[s, 1] + int(np.rint(delta[i, 1])), 0), width - 1)
                s_hat = y * width + x
                q_update(Q, terminal, s, a, s_hat, r_hat[i], alpha, gamma)
        a = epsilon_greedy(Q, s, epsilon, True)
        s2 = next_state[s, a]
        r = reward[s, a]
        q_update(Q, terminal, s, a, s2, r, alpha, gamma)
        T_e[s, a] += 1
        i = d * n_actions + a
        T_a[i] += 1
        for j in range(2):
            delta[i, j] += predictor_alpha * (coords[s2, j] - coords[s, j] - delta[i, j])
        r_hat[i] += predictor_alpha * (r - r_hat[i])
        rewards[t] = r
        s = start if terminal[s2] else s2


def run(env, p, ak, n_steps: int, seed: int, method: str):
    """The bare loop of ``method`` ("no_transfer" or "prediction") on a TabularEnv with the
    kernels' Params ``p``, from Q = 10 and (prediction) a copy of the agent-centric knowledge
    ``ak``; returns (rewards, Q)."""
    Q, rewards = np.full(env.next_state.shape, 10.0), np.zeros(n_steps)
    if method == "no_transfer":
        q_learning(env.next_state, env.reward, env.terminal, env.start, Q, n_steps, p.alpha,
                   p.gamma, p.epsilon, seed, rewards)
    elif method == "prediction":
        q_learning_prediction(env.next_state, env.reward, env.terminal, env.start,
                              env.agent_state, env.coords, env.dims, Q,
                              np.zeros(env.next_state.shape, np.int64), ak.T_a.copy(),
                              ak.delta.copy(), ak.r_hat.copy(), n_steps, p.alpha, p.gamma,
                              p.epsilon, p.t_a, p.t_e, p.predictor_alpha, seed, rewards)
    else:
        raise ValueError(f"no bare loop for {method!r}")
    return rewards, Q
