"""Algorithm 1 in plain Python: slow and readable, the correctness reference of the kernels.

One agent with every environment-centric learner (Q-learning, eq. 2; model-based RL with
prioritized sweeping, eq. 4; SARSA, whose update of a real transition waits for the next
action; Expected SARSA; Dyna-Q, Dyna-SARSA and Dyna-Expected-SARSA, each planning on its own
model), the four transfer methods (none, shared features, abstract policy, prediction),
every reading of the knowledge transfer predicate (novel, literal, authors_code, confident
under either known-ness), prediction as a prior (pseudo-counts), both tabular predictors (gamma = 0 Q-learners, per-pair sample means) and
Fig. 6's perfect predictor with random errors. It takes the kernels' parameters (a Params) and
counts the same work (algorithm.N_COUNTERS), written from the paper's and the config's words,
not from the kernels: plain lists and dicts, one method per part.

It draws its random numbers from ``numpy.random.RandomState(seed).random_sample()`` in the
order the method's description gives (the predictions' errors, then the abstract policy's
choice, then epsilon, then ties; in a stochastic task the action's outcome after them, and a
restart's state), which is the same Mersenne Twister stream numba's generator
gives the kernels, so for the same seed it must follow the very same trajectory, bit for bit.
The one thing it borrows is the priority queue (learners/model_based.py: a binary max-heap,
verified on its own against sorting), so both break ties between equal priorities alike.

``make bench`` times it as the plain-Python speed baseline.
"""
import math
from fractions import Fraction

import numpy as np

from predtransfer.core.algorithm import (
    AGENT_TRAINING,
    BACKUPS,
    ENV_UPDATES,
    EVENT_GOAL,
    MODEL_BASED,
    N_COUNTERS,
    PREDICATE_EVALS,
    PREDICTIONS,
    PREDICTIONS_RIGHT,
    STEPS,
    new_env_knowledge,
)
from predtransfer.core.methods import ABSTRACT_POLICY, PREDICTION, SHARED_FEATURES
from predtransfer.core.predicates import (
    AUTHORS_CODE,
    AUTHORS_CODE_QUIET_STEPS,
    CONFIDENT,
    KWIK,
    LITERAL,
    NOVEL,
)
from predtransfer.learners import (dyna_expected_sarsa, dyna_q, dyna_sarsa, expected_sarsa,
                                   q_learning, sarsa)
from predtransfer.learners.model_based import WEIGHT_PROBABILITY, queue_pop, queue_raise
from predtransfer.learners.predictor import OUTCOMES, REWARD_SAMPLES


class ReferenceAgent:
    """Agent-centric knowledge (kept across tasks) and Algorithm 1 over one task at a time."""

    def __init__(self, p, n_pairs, n_state_vars, q_init=10.0, sf_q_init=10.0):
        self.p, self.q_init = p, q_init
        self.T_a = [0] * n_pairs                    # experience of each agent-centric pair
        self.delta = [[0.0] * n_state_vars for _ in range(n_pairs)]  # predicted changes
        self.r_hat = [0.0] * n_pairs                # predicted reward
        self.Q_agent = [sf_q_init] * n_pairs        # shared features' agent-centric values
        self.abstract_greedy = [0] * n_pairs        # abstract policy: greedy in earlier tasks
        # the confident predicate: each pair's distinct outcomes (whole-cell changes) in the
        # order first seen, each [count, reward sum]; at most OUTCOMES of them
        self.outcomes = [{} for _ in range(n_pairs)]
        self.recent_rewards = [[] for _ in range(n_pairs)]  # the prior's: each pair's last rewards
        # its validation: used predictions checked at the next real try, and the wrong ones
        self.val_n = [0] * n_pairs
        self.val_err = [0] * n_pairs
        self.distrusted = [False] * n_pairs  # for good, once an error took the bound past epsilon
        self.contradictions = [0] * n_pairs  # kwik: outcomes that were not the pair's mode
        self.steps = 0  # real steps since the agent was made (the authors' `steps`, never reset)

    # ------------------------------------------------------------------ one task
    def run_task(self, env, n_steps, seed):
        """Learn one task from fresh environment-centric knowledge; returns the rewards.

        An episodic task (time_limit > 0, MiniGrid) ends an episode at a terminal state or
        after time_limit steps, and pays a success (EVENT_GOAL) its reward less
        success_decay x (steps into the episode / time_limit)."""
        self._start_task(env, seed)
        rewards = []
        s = self.draw_start()
        limit, decay = int(env.time_limit), float(env.success_decay)
        k = 0  # steps into the episode
        for t in range(n_steps):
            d = self.agent_state[s]
            a = self.choose(s, d, t)
            s2, r, events = self.outcome(s, a)
            k += 1
            if limit and events & EVENT_GOAL:
                r = r - decay * (k / limit)
            self.learn(s, d, a, s2, r)
            rewards.append(r)
            if limit and k >= limit:  # cut: SARSA's waiting update has no next action
                self.release(None)
            if self.terminal[s2] or (limit and k >= limit):
                s, k = self.draw_start(), 0
            else:
                s = s2
        if self.p.method == ABSTRACT_POLICY:
            self._remember_greedy_actions()
        return rewards

    def _start_task(self, env, seed):
        self.rng = np.random.RandomState(seed)
        self.counters = [0] * N_COUNTERS  # the work of this task
        self.next_state, self.reward = env.next_state.tolist(), env.reward.tolist()
        self.agent_state, self.terminal = env.agent_state.tolist(), env.terminal.tolist()
        self.coords, self.dims = env.coords.tolist(), env.dims.tolist()
        self.wrap, self.pair = env.wrap.tolist(), env.pair.tolist()
        self.events = env.events.tolist()  # an episodic task's EVENT_* flags (else empty)
        # egocentric prediction: (x, y, heading) variables and each heading's forward vector
        self.ego, self.headings = env.ego.tolist(), env.headings.tolist()
        self.start = int(env.start)
        n_states, self.n_actions = env.next_state.shape
        # a stochastic task's outcomes: for each s and a, [(probability, s', r, events)]
        self.task_outcomes = None
        if env.succ_ptr.shape[0]:
            ptr = env.succ_ptr.tolist()
            rows = [[(float(env.succ_prob[j]), int(env.succ_state[j]),
                      float(env.succ_reward[j]), int(env.succ_events[j]))
                     for j in range(ptr[i], ptr[i + 1])] for i in range(len(ptr) - 1)]
            self.task_outcomes = [rows[s * self.n_actions:(s + 1) * self.n_actions]
                                  for s in range(n_states)]
        self.starts = ([(float(q), int(s)) for q, s in zip(env.start_prob, env.start_states)]
                       if self.task_outcomes is not None and env.start_states.shape[0]
                       else [(1.0, self.start)])
        # environment-centric knowledge, cleared at each task change
        self.Q = [[self.q_init] * self.n_actions for _ in range(n_states)]
        self.T_e = [[0] * self.n_actions for _ in range(n_states)]
        self.visits = [0] * n_states
        self.arrivals = [0] * n_states  # the authors' count: raised when the agent comes into s
        self.used_prediction = {}  # (s, a) -> the s'^ the confident predicate last used
        # the model: successors of (s, a) in the order first seen, each [count, reward sum]
        self.model = [[{} for _ in range(self.n_actions)] for _ in range(n_states)]
        # the part of it predicted transitions put there: (s, a) -> {s': [count, reward sum]}
        self.predicted = {}
        self.predecessors = [[] for _ in range(n_states)]   # (s, a) that led to s'
        self.queue = new_env_knowledge(n_states, self.n_actions, 0.0, MODEL_BASED, 1, 1)
        # Dyna-Q's model: (s, a) -> (s', r) of its latest real try, and the pairs tried, in
        # the order first tried
        self.last_outcome, self.tried = {}, []
        # the model-based compute-matched control: backups it may still spend, and the states
        # with a tried action in the order first tried
        self.credit, self.tried_states = 0.0, []
        self.waiting = None  # SARSA: the real (s, a, s', r) whose update waits for a'

    def rand(self):
        return self.rng.random_sample()

    # ------------------------------------------------- the task's outcomes
    @staticmethod
    def _pick(u, choices):
        """The first of (probability, ...) ``choices`` whose cumulative probability exceeds
        u, or the last."""
        total = 0.0
        for choice in choices[:-1]:
            total += choice[0]
            if u < total:
                return choice
        return choices[-1]

    def outcome(self, s, a):
        """(s', r, events) of acting a in s: in a stochastic task one of its outcomes, drawn
        where it has more than one."""
        if self.task_outcomes is None:
            return self.next_state[s][a], self.reward[s][a], (self.events[s][a] if self.events
                                                              else 0)
        row = self.task_outcomes[s][a]
        _, s2, r, events = row[0] if len(row) == 1 else self._pick(self.rand(), row)
        return s2, r, events

    def draw_start(self):
        """Where a (re)start places the agent: drawn where there are several starts."""
        if len(self.starts) == 1:
            return self.starts[0][1]
        return self._pick(self.rand(), self.starts)[1]

    # ------------------------------------------------- Algorithm 1: before acting
    def choose(self, s, d, t):
        """Transfer, then select a'; SARSA's waiting update then takes a' as its next action."""
        a = self.transfer_and_select(s, d, t)
        self.release(a)
        return a

    def release(self, a2):
        """SARSA's waiting real transition updates L_e with the next action a2 (None: none)."""
        if self.waiting is not None:
            s, a, s2, r = self.waiting
            self.waiting = None
            self.update(s, a, s2, r, real=True, a2=a2)

    def transfer_and_select(self, s, d, t):
        p = self.p
        if p.method == PREDICTION:
            for a in range(self.n_actions):
                self.counters[PREDICATE_EVALS] += 1
                if p.predicate == CONFIDENT:
                    known = self.known_outcome(s, d, a)
                    if known is not None:
                        if p.oracle:  # Fig. 6: the pair is known; the oracle answers
                            s_hat, r_hat = self.predict(s, d, a)
                        else:
                            s_hat = self.state_moved(s, self.to_map_frame(s, list(known[0])))
                            r_hat = known[1]
                        self.counters[PREDICTIONS] += 1
                        self.counters[PREDICTIONS_RIGHT] += s_hat == self.next_state[s][a]
                        self.used_prediction[s, a] = s_hat
                        self.update(s, a, s_hat, r_hat, real=False)
                    continue
                if self.predicate(self.T_a[self.pair[d][a]], self.T_e[s][a], s, t) and p.prior:
                    self.take_prior(s, d, a, self.prior_outcomes(s, d, a))
                elif self.predicate(self.T_a[self.pair[d][a]], self.T_e[s][a], s, t):
                    s_hat, r_hat = self.predict(s, d, a)
                    self.counters[PREDICTIONS] += 1
                    self.counters[PREDICTIONS_RIGHT] += s_hat == self.next_state[s][a]
                    self.update(s, a, s_hat, r_hat, real=False)
        elif p.method == SHARED_FEATURES:
            # a novel state starts from the agent's values: as the agent leaves it, or (on
            # arrival) as it arrives, where the start, never arrived in, gets them as it acts
            novel = self.visits[s] < p.sf_visits
            if novel and (not p.sf_on_arrival or self.visits[s] + self.arrivals[s] == 0):
                self.share_features(s, d)
        elif p.method == ABSTRACT_POLICY:
            a = self.abstract_action(d, t)
            if a is not None:
                return a
        if p.epsilon > 0 and self.rand() < p.epsilon:
            return int(self.rand() * self.n_actions)
        return self.greedy(s)

    def predicate(self, T_a, T_e, s, t):
        p = self.p
        if p.predicate == NOVEL:          # the pair is known and <s, a> is novel
            return T_a > p.t_a and T_e < p.t_e
        if p.predicate == LITERAL:        # eq. 3 as printed
            return T_a > p.t_a and T_e > p.t_e
        assert p.predicate == AUTHORS_CODE
        steps = self.steps if p.quiet_from_agent else t
        if steps < AUTHORS_CODE_QUIET_STEPS or T_a < 1:
            return False
        if p.count_arrivals:  # their test, made on arrival only: 1 <= arrivals <= t_e
            return 1 <= self.arrivals[s] <= p.t_e
        # our count of visits leaves out this one: visits + 1 <= t_e
        return self.visits[s] + 1 <= p.t_e

    def prior_outcomes(self, s, d, a):
        """Prediction as a prior: [next state, mean reward, count] of each outcome the pair has
        seen, in the order first seen; another predictor's prediction as one outcome."""
        if self.p.oracle:
            return [[*self.predict(s, d, a), 1]]
        return [[self.state_moved(s, self.to_map_frame(s, list(change))), r_sum / m, m]
                for change, (m, r_sum) in self.outcomes[self.pair[d][a]].items()]

    def take_prior(self, s, d, a, outcomes):
        """The prior enters L_e: Q-learning's one update with its most frequent outcome's state
        and the lower median of the pair's last REWARD_SAMPLES rewards; the model-based learner's
        model of (s, a) holds the outcomes as pseudo-counts summing to kappa, instead of the
        prior before (the latest model: instead of everything)."""
        p = self.p
        s_hat = max(outcomes, key=lambda o: o[2])[0]  # the first of equal counts
        if p.oracle:  # a prediction without samples: its own reward
            r_hat = outcomes[0][1]
        else:
            window = sorted(self.recent_rewards[self.pair[d][a]])
            r_hat = window[(len(window) - 1) // 2]
        counted = sum(o[2] for o in outcomes)
        self.counters[PREDICTIONS] += 1
        self.counters[PREDICTIONS_RIGHT] += s_hat == self.next_state[s][a]
        if p.learner != MODEL_BASED:
            self.update(s, a, s_hat, r_hat, real=False)
            return
        self.counters[ENV_UPDATES] += 1
        model = self.model[s][a]
        if p.model_latest:
            for outcome in model.values():
                outcome[0] = outcome[1] = 0.0
        for s2, (count, reward_sum) in self.predicted.pop((s, a), {}).items():
            if not p.model_latest:
                model[s2][0] -= count
                model[s2][1] -= reward_sum
        for s2, r, count in outcomes:
            w = p.prior_kappa * count / counted
            if s2 not in model:
                model[s2] = [0.0, 0.0]
                self.predecessors[s2].append((s, a))
            model[s2][0] += w
            model[s2][1] += w * r
            part = self.predicted.setdefault((s, a), {}).setdefault(s2, [0.0, 0.0])
            part[0] += w
            part[1] += w * r
        if p.predicted_sweep:
            self.counters[BACKUPS] += self.sweep(s)
        else:
            self.backup(s, a)

    def known_outcome(self, s, d, a):
        """The confident predicate: (change, mean reward) of the pair's most frequent outcome
        (the first seen on ties) if m/n - sqrt(ln(2N/delta)/(2n)) > 1/2 over the N pairs and
        <s, a> is novel, else None."""
        i = self.pair[d][a]
        n, outcomes = self.T_a[i], self.outcomes[i]
        if not outcomes or self.T_e[s][a] >= self.p.t_e:
            return None
        change, (m, r_sum) = max(outcomes.items(), key=lambda kv: kv[1][0])  # first of ties
        if self.p.knownness == KWIK:  # n_known consistent outcomes; after a contradiction,
            # the Clopper-Pearson interval of the mode's share above 1/2
            sure = (n >= self.p.n_known if self.contradictions[i] == 0
                    else self.majority_shown(m, n))
        else:
            margin = math.sqrt(math.log(2 * len(self.T_a) / self.p.conf_delta) / (2 * n))
            sure = m / n - margin > 0.5
        if not sure or self.distrusted[i]:
            return None
        return change, r_sum / m

    def majority_shown(self, m, n):
        """P(X >= m) < delta / 2 for X ~ Bin(n, 1/2), in exact fractions: the lower end of
        the Clopper-Pearson (1 - delta) interval of m / n lies above one half."""
        tail = Fraction(sum(math.comb(n, j) for j in range(m, n + 1)), 2 ** n)
        return n > 0 and tail < Fraction(self.p.conf_delta) / 2

    def wilson_lower(self, i):
        """The 95% Wilson score interval's lower end of pair i's validation error rate."""
        n, e = self.val_n[i], self.val_err[i]
        if n == 0:
            return 0.0
        z = 1.959963984540054
        phat = e / n
        centre = phat + z * z / (2 * n)
        half = z * math.sqrt(phat * (1 - phat) / n + z * z / (4 * n * n))
        return (centre - half) / (1 + z * z / n)

    def predict(self, s, d, a):
        """<s'^, r^>: the learned change of each state variable (rounded) and reward, or the
        true transition with random errors (Fig. 6)."""
        p = self.p
        if p.oracle:
            if p.error_rate > 0 and self.rand() < p.error_rate:
                return self.random_consequence(s)
            return self.next_state[s][a], self.reward[s][a]
        i = self.pair[d][a]
        if p.round_position and not self.ego:  # their Math.Round(delta + s), half to even
            change = [round(c + x) - c for c, x in zip(self.coords[s], self.delta[i])]
        else:
            change = self.to_map_frame(s, [round(x) for x in self.delta[i]])
        return self.state_moved(s, change), self.r_hat[i]

    def random_consequence(self, s):
        """A random <s', r> from s: each variable moved by a uniform whole offset in the
        errors' range, r uniform in theirs (Fig. 6's errors; sensing errors)."""
        p = self.p
        offsets = list(range(p.error_low, p.error_high + 1))
        change = [offsets[int(self.rand() * len(offsets))] for _ in self.dims]
        return self.state_moved(s, change), p.error_r_low + (p.error_r_high - p.error_r_low) * self.rand()

    def to_map_frame(self, s, change):
        """With egocentric prediction, the (forward, sideways) move as the map's (dx, dy)."""
        if self.ego:
            xv, yv, hv = self.ego
            forward, right = self.frame(s)
            along, side = change[xv], change[yv]
            change[xv] = along * forward[0] + side * right[0]
            change[yv] = along * forward[1] + side * right[1]
        return change

    def frame(self, s):
        """The agent's forward and right-hand unit vectors in s (the map's y grows down, so
        right of (fx, fy) is (-fy, fx))."""
        fx, fy = self.headings[self.coords[s][self.ego[2]]]
        return (fx, fy), (-fy, fx)

    def state_moved(self, s, change):
        """The state whose variables are s's plus ``change``, clipped to the space (or wrapped
        round, for a heading)."""
        index = 0
        for c, dc, n, wrap in zip(self.coords[s], change, self.dims, self.wrap):
            c = (c + dc) % n if wrap else min(max(c + dc, 0), n - 1)
            index = index * n + c
        return index

    def abstract_action(self, d, t):
        """With probability (tau - t) / tau, an action whose pair was greedy before, uniformly
        (None: the learner chooses)."""
        tau = self.p.tau
        if t >= tau:
            return None
        known = [a for a in range(self.n_actions) if self.abstract_greedy[self.pair[d][a]]]
        if not known or self.rand() >= (tau - t) / tau:
            return None
        return known[int(self.rand() * len(known))]

    def greedy(self, s):
        best = max(self.Q[s])
        ties = [a for a, q in enumerate(self.Q[s]) if q == best]
        if len(ties) == 1 or not self.p.random_ties:
            return ties[0]
        return ties[int(self.rand() * len(ties))]

    # -------------------------------------------------- Algorithm 1: after acting
    def learn(self, s, d, a, s2, r):
        p = self.p
        if p.predicate == CONFIDENT and p.method == PREDICTION and (s, a) in self.used_prediction:
            # a real try checks the prediction last used for (s, a), and the model-based
            # learner (which predicts only before the first real try) forgets what
            # predictions told it of (s, a)
            i = self.pair[d][a]
            self.val_n[i] += 1
            if self.used_prediction.pop((s, a)) != s2:
                self.val_err[i] += 1
                if p.knownness == KWIK:  # distrusted unless its right checks show a majority
                        self.distrusted[i] |= not self.majority_shown(self.val_n[i] - self.val_err[i],
                                                                  self.val_n[i])
                else:
                    self.distrusted[i] |= self.wilson_lower(i) > p.val_epsilon
            if p.learner == MODEL_BASED:
                for outcome in self.model[s][a].values():
                    outcome[0] = outcome[1] = 0.0
                self.predicted.pop((s, a), None)
        if p.method == SHARED_FEATURES and p.sf_on_arrival and self.arrivals[s2] < p.sf_visits:
            self.share_features(s2, self.agent_state[s2])
        if p.learner in (sarsa.ID, dyna_sarsa.ID) and not self.terminal[s2]:
            self.waiting = (s, a, s2, r)  # its update needs the action taken next in s2
        else:
            self.update(s, a, s2, r, real=True)
        self.T_e[s][a] += 1
        self.visits[s] += 1
        self.arrivals[s2] += 1
        self.steps += 1
        self.counters[STEPS] += 1
        if p.method == PREDICTION:
            self.counters[AGENT_TRAINING] += 1
            if p.sensing_error > 0 and self.rand() < p.sensing_error:
                self.train_predictor(s, d, a, *self.random_consequence(s))  # mis-sensed
            else:
                self.train_predictor(s, d, a, s2, r)
        elif p.method == SHARED_FEATURES:
            self.counters[AGENT_TRAINING] += 1
            self.train_shared_features(d, a, s2, r)

    def train_predictor(self, s, d, a, s2, r):
        i = self.pair[d][a]
        self.T_a[i] += 1
        rate = 1.0 / self.T_a[i] if self.p.sample_mean else self.p.predictor_alpha
        changes = []
        for j, n in enumerate(self.dims):
            change = self.coords[s2][j] - self.coords[s][j]
            if self.wrap[j]:  # the shorter way round
                change = (change + n // 2) % n - n // 2
            changes.append(change)
        if self.ego:  # the map's (dx, dy) as the agent's (forward, sideways) move
            xv, yv, _ = self.ego
            forward, right = self.frame(s)
            move = (changes[xv], changes[yv])
            changes[xv] = move[0] * forward[0] + move[1] * forward[1]
            changes[yv] = move[0] * right[0] + move[1] * right[1]
        for j, change in enumerate(changes):
            self.delta[i][j] += rate * (change - self.delta[i][j])
        self.r_hat[i] += rate * (r - self.r_hat[i])
        key = tuple(changes)
        if self.p.predicate != CONFIDENT and not self.p.prior:  # only they count outcomes
            return
        if self.p.prior:
            self.recent_rewards[i] = (self.recent_rewards[i] + [r])[-REWARD_SAMPLES:]
        outcomes = self.outcomes[i]
        if self.p.predicate == CONFIDENT and self.p.knownness == KWIK and outcomes:
            mode = max(outcomes, key=lambda k: outcomes[k][0])  # the first of ties
            # another outcome, or one with no room left to count it, contradicts the mode
            self.contradictions[i] += key != mode
        if key in outcomes:
            outcomes[key][0] += 1
            outcomes[key][1] += r
        elif len(outcomes) < OUTCOMES:
            outcomes[key] = [1, r]

    def share_features(self, s, d):
        for a in range(self.n_actions):
            self.Q[s][a] = self.Q_agent[self.pair[d][a]]

    def train_shared_features(self, d, a, s2, r):
        p = self.p
        if self.terminal[s2]:
            target = r
        else:
            d2 = self.agent_state[s2]
            target = r + p.sf_gamma * max(self.Q_agent[self.pair[d2][b]]
                                          for b in range(self.n_actions))
        i = self.pair[d][a]
        self.Q_agent[i] += p.sf_alpha * (target - self.Q_agent[i])

    def _remember_greedy_actions(self):
        for s, q in enumerate(self.Q):
            if self.visits[s] and not self.terminal[s]:
                for a in range(self.n_actions):
                    if q[a] == max(q):
                        self.abstract_greedy[self.pair[self.agent_state[s]][a]] = 1

    # ------------------------------------------------ the environment-centric learner
    def value(self, s):
        return 0.0 if self.terminal[s] else max(self.Q[s])

    def expected_value(self, s):
        """E[Q[s, A]] under the epsilon-greedy policy: (1 - eps) max + eps mean (0 terminal)."""
        if self.terminal[s]:
            return 0.0
        eps = self.p.epsilon
        return (1.0 - eps) * max(self.Q[s]) + eps * (sum(self.Q[s]) / self.n_actions)

    def update(self, s, a, s2, r, real, a2=None):
        """One update of L_e with a real or predicted transition (a2: SARSA's next action)."""
        p = self.p
        self.counters[ENV_UPDATES] += 1
        if p.learner != MODEL_BASED:
            if p.learner in (q_learning.ID, dyna_q.ID):           # eq. 2: max_a' Q[s', a']
                target = self.value(s2)
            elif p.learner in (sarsa.ID, dyna_sarsa.ID) and a2 is not None \
                    and not self.terminal[s2]:                   # SARSA: Q[s', a']
                target = self.Q[s2][a2]
            else:                        # Expected SARSA, and SARSA without a next action
                assert p.learner in (expected_sarsa.ID, dyna_expected_sarsa.ID, sarsa.ID,
                                     dyna_sarsa.ID), f"no reference update of learner {p.learner}"
                target = self.expected_value(s2)
            self.Q[s][a] += p.alpha * (r + p.gamma * target - self.Q[s][a])
            if p.learner in (dyna_q.ID, dyna_sarsa.ID, dyna_expected_sarsa.ID) and real:
                self.plan(s, a, s2, r)
            return
        outcomes = self.model[s][a]
        if p.matched_backups > 0 and real and not any(self.model[s]):
            self.tried_states.append(s)
        keep = p.predicted_once or p.retract_predicted  # the predicted counts, apart
        if keep and p.model_latest:  # every earlier count goes, the predicted ones too
            self.predicted.pop((s, a), None)
        elif (p.predicted_once and not real) or (p.retract_predicted and real):
            # the predicted counts come out: before a new prediction (once), or at a real try
            for s_hat, (count, reward_sum) in self.predicted.pop((s, a), {}).items():
                outcomes[s_hat][0] -= count
                outcomes[s_hat][1] -= reward_sum
        if s2 not in outcomes:
            outcomes[s2] = [0.0, 0.0]
            self.predecessors[s2].append((s, a))
        if p.model_latest:  # the tracking model: this transition alone, the others weigh 0
            for outcome in outcomes.values():
                outcome[0] = outcome[1] = 0.0
        outcomes[s2][0] += 1.0
        outcomes[s2][1] += r
        if keep and not real:
            part = self.predicted.setdefault((s, a), {}).setdefault(s2, [0.0, 0.0])
            part[0] += 1.0
            part[1] += r
        if real or p.predicted_sweep:
            n = self.sweep(s)
            if p.matched_backups > 0 and real:
                n += self.spend_matched(n)
            self.counters[BACKUPS] += n
        else:
            self.backup(s, a)

    def spend_matched(self, spent):
        """The compute-matched control: matched_backups more in the account, less the sweep's;
        each whole backup in it spent on the queue's top state, or while the queue is empty
        on a state drawn uniformly among those tried, backed up as a sweep backs up."""
        self.credit += self.p.matched_backups - spent
        extra = 0
        while self.credit >= 1.0:
            if self.queue.size[0] == 0:
                queue_raise(self.queue, self.tried_states[int(self.rand() * len(
                    self.tried_states))], math.inf)
            extra += self.sweep(None, 1)
            self.credit -= 1.0
        return extra

    def plan(self, s, a, s2, r):
        """Dyna: the real transition remembered, then updates with remembered transitions of
        pairs drawn uniformly among those tried, as many as asked or one per action: Dyna-Q's
        Q-learning updates, the others' Expected SARSA updates (no next action)."""
        if (s, a) not in self.last_outcome:
            self.tried.append((s, a))
        self.last_outcome[(s, a)] = (s2, r)
        n = self.p.planning_steps or self.n_actions
        for _ in range(n):
            u, b = self.tried[int(self.rand() * len(self.tried))]
            u2, ru = self.last_outcome[(u, b)]
            target = self.value(u2) if self.p.learner == dyna_q.ID else self.expected_value(u2)
            self.Q[u][b] += self.p.alpha * (ru + self.p.gamma * target - self.Q[u][b])
        self.counters[BACKUPS] += n

    def backup(self, s, a):
        """Eq. 4: Q[s,a] = sum_s' P(s'|s,a) (R(s,a,s') + gamma V(s'))."""
        outcomes = self.model[s][a]
        total = sum(c for c, _ in outcomes.values())
        q = 0.0
        for s2, (count, reward_sum) in outcomes.items():
            if count:
                q += count * (reward_sum / count + self.p.gamma * self.value(s2))
        self.Q[s][a] = q / total

    def sweep(self, s, budget=None):
        """Prioritized sweeping from s (Moore & Atkeson 1993), or with s None the queue as it
        stands, up to ``budget`` (max_backups) backups; returns the state backups."""
        p, queue = self.p, self.queue
        if s is not None:
            queue_raise(queue, s, math.inf)
        n = 0
        # the cap counts popped states, or (cap_values, the regular sweep's alone) Q values
        values = p.cap_values and budget is None
        budget = p.max_backups if budget is None else budget
        spent = 0
        while spent < budget and queue.size[0] > 0:
            u = queue_pop(queue)
            before = self.value(u)
            for b in range(self.n_actions):
                if self.model[u][b] and spent < budget:
                    self.backup(u, b)
                    spent += values
            spent += not values
            n += 1
            change = abs(self.value(u) - before)
            if change <= p.theta:
                continue
            for (pred, b) in self.predecessors[u]:
                weight = self.model[pred][b][u][0]
                if p.ps_weight == WEIGHT_PROBABILITY:
                    weight /= sum(c for c, _ in self.model[pred][b].values())
                if change * weight > p.theta:
                    queue_raise(queue, pred, change * weight)
        return n
