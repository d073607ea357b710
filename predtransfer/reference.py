"""A plain-Python Q-learning agent with transfer by prediction: slow and readable.

The correctness reference of the kernels (tests) and the speed baseline of ``make bench``. It
draws its random numbers from ``numpy.random.RandomState(seed).random_sample()`` in the same
order as the kernels draw from numba's generator (the same Mersenne Twister stream), so for the
same seed it must follow the very same trajectory.
"""
import numpy as np


class ReferenceQAgent:
    """Q-learning (eq. 2) with, optionally, Algorithm 1 and the 'novel' predicate."""

    def __init__(self, env, n_agent_states, alpha=0.2, gamma=0.9, epsilon=0.05, q_init=10.0,
                 prediction=False, t_a=1, t_e=1000, predictor_alpha=0.2):
        self.env = env
        self.alpha, self.gamma, self.epsilon = alpha, gamma, epsilon
        self.prediction, self.t_a, self.t_e, self.predictor_alpha = (prediction, t_a, t_e,
                                                                     predictor_alpha)
        n_states, n_actions = env.next_state.shape
        self.Q = [[q_init] * n_actions for _ in range(n_states)]
        self.T_e = [[0] * n_actions for _ in range(n_states)]
        k = len(env.dims)
        self.T_a = [[0] * n_actions for _ in range(n_agent_states)]
        self.delta = [[[0.0] * k for _ in range(n_actions)] for _ in range(n_agent_states)]
        self.r_hat = [[0.0] * n_actions for _ in range(n_agent_states)]

    def value(self, s):
        return 0.0 if self.env.terminal[s] else max(self.Q[s])

    def update(self, s, a, s2, r):
        self.Q[s][a] += self.alpha * (r + self.gamma * self.value(s2) - self.Q[s][a])

    def greedy(self, s, rng):
        best = max(self.Q[s])
        ties = [a for a, q in enumerate(self.Q[s]) if q == best]
        if len(ties) == 1:
            return ties[0]
        return ties[int(rng.random_sample() * len(ties))]

    def predict(self, s, d, a):
        env = self.env
        idx = 0
        for j, n in enumerate(env.dims):
            c = min(max(int(env.coords[s][j]) + int(np.rint(self.delta[d][a][j])), 0), int(n) - 1)
            idx = idx * int(n) + c
        return idx, self.r_hat[d][a]

    def train(self, s, d, a, s2, r):
        self.T_a[d][a] += 1
        for j in range(len(self.env.dims)):
            change = int(self.env.coords[s2][j]) - int(self.env.coords[s][j])
            self.delta[d][a][j] += self.predictor_alpha * (change - self.delta[d][a][j])
        self.r_hat[d][a] += self.predictor_alpha * (r - self.r_hat[d][a])

    def run(self, n_steps, seed):
        """Algorithm 1's loop; returns the list of rewards."""
        env, rng = self.env, np.random.RandomState(seed)
        n_actions = len(self.Q[0])
        s, rewards = int(env.start), []
        for _ in range(n_steps):
            d = int(env.agent_state[s])
            if self.prediction:
                for a in range(n_actions):
                    if self.T_a[d][a] > self.t_a and self.T_e[s][a] < self.t_e:
                        s_hat, r_hat = self.predict(s, d, a)
                        self.update(s, a, s_hat, r_hat)
            if self.epsilon > 0 and rng.random_sample() < self.epsilon:
                a = int(rng.random_sample() * n_actions)
            else:
                a = self.greedy(s, rng)
            s2, r = int(env.next_state[s][a]), float(env.reward[s][a])
            self.update(s, a, s2, r)
            self.T_e[s][a] += 1
            if self.prediction:
                self.train(s, d, a, s2, r)
            rewards.append(r)
            s = int(env.start) if env.terminal[s2] else s2
        return rewards
