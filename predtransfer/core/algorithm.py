"""Algorithm 1 of the paper: knowledge transfer in RL by predicting actions' consequences.

    observe current states d, s
    ForEach action a in A:
        If Psi(s, d, a):
            predict <s'^, r^> = L_a(s, d, a)
            update L_e with predicted transition <s, a, s'^, r^>
    select and execute action a'
    observe new state and reward s', r
    update L_e with transition <s, a', s', r>
    train L_a using inputs <s, d, a'> and outputs <s', r>

It is written once, as two kernels: ``choose`` (everything before the action is executed) and
``learn`` (everything after). ``run_task`` drives them over a TabularEnv, where d is a function
of s; a domain whose environment steps outside numba (the robot simulator) drives the same two
kernels from Python through ``step_kernels``, observing d from its sensors.
The comparison methods plug into the same slots (methods.py), so all four methods share
one loop and one learner.

Parts:
- L_e, the environment-centric learner: Q-learning (eq. 2) or model-based RL with prioritized
  sweeping (eq. 4), one of learners.LEARNERS, over ``EnvKnowledge``, cleared at each task
  change;
- L_a, the agent-centric learner: the tabular predictor of learners/predictor.py, or the
  feed-forward network of learners/mlp.py (the network domain), over ``AgentKnowledge``, kept
  across tasks;
- Psi, the knowledge transfer predicate (predicates.py).
"""
import functools
from collections import namedtuple  # Params: scalars only, no reference counts

import numpy as np
from numba.core import types
from numba.experimental import structref
from numba.extending import overload

from .. import jit, learners
from ..jit import State, StateType, define_state, inline_kernel, kernel
from ..learners import mlp
from ..learners import predictor as pred
from ..learners.q_learning import epsilon_greedy
from . import predicates
from .methods import (ABSTRACT_POLICY, PREDICTION, SHARED_FEATURES, abstract_policy_action,
                      abstract_policy_learn, shared_features_initialise, shared_features_train)
from .outcomes import is_stochastic
from .predicates import CONFIDENT, confident_outcome, knowledge_transfer_predicate

# Flags of a TabularEnv's events table (envs/tabular.py) and of the per-step events a run
# records (run_task).
EVENT_GOAL, EVENT_LAVA, EVENT_END, EVENT_TRUNCATED = 1, 2, 4, 8

# The environment-centric learners' constants, by name (each learner's face: learners/).
LEARNERS = {name: m.ID for name, m in learners.LEARNERS.items()}
Q_LEARNING, MODEL_BASED = LEARNERS["q_learning"], LEARNERS["model_based"]
# The agent-centric predictor, a compile-time constant of the kernels: the tabular predictor,
# Fig. 6's noisy perfect predictor, or the feed-forward network (Section III-C).
PREDICT_TABLE, PREDICT_ORACLE, PREDICT_MLP = 0, 1, 2

# Counters of Algorithm 1's work, summed over a task (the invariants of Section II), and how
# many predictions named the real next state (of a TabularEnv: its next_state table).
ENV_UPDATES, PREDICATE_EVALS, PREDICTIONS, BACKUPS, STEPS, AGENT_TRAINING = range(6)
PREDICTIONS_RIGHT = 6
N_COUNTERS = 7


@structref.register
class EnvKnowledgeType(StateType):
    pass


@structref.register
class AgentKnowledgeType(StateType):
    pass


class EnvKnowledge(State):
    """Environment-centric knowledge, cleared at each task change."""

    FIELDS = (
        "Q",          # float64[nS, nA] environment-centric action values
        "T_e",        # int64[nS, nA] real experience of <s, a>
        "visits",     # int64[nS] real visits of s (departures from s)
        "arrivals",   # int64[nS] real arrivals in s (the authors' code's count of visits)
        # the confident predicate: the prediction last used for <s, a> (-1: none since the
        # last real try), checked against the next real try of <s, a>
        "pred_s",     # int64[nS, nA]
        # an on-policy learner's real transition <s, a, s'> whose update waits for the next
        # action (-1: none), and its reward (learn, release)
        "pending",    # int64[3]
        "pending_r",  # float64[1]
        # each learner's own (learners/: KNOWLEDGE), zero-size in a run of another learner
        *learners.KNOWLEDGE,
    )


class AgentKnowledge(State):
    """Agent-centric knowledge, kept across task changes."""

    FIELDS = (
        # indexed by the agent-centric pair of (d, a), env.pair[d, a] (nP pairs):
        "T_a",              # int64[nP] experience of the pair
        "delta",            # float64[nP, k] predicted change of each state variable
        "r_hat",            # float64[nP] predicted reward
        "Q_agent",          # float64[nP] shared features: agent-centric action values
        "abstract_greedy",  # int64[nP] abstract policy: 1 if the pair's action was greedy before
        "scratch",          # int64[k] work space of the predictor
        "steps",            # int64[1] real steps since the agent's creation
        # the confident predicate's outcome counts (learners/predictor.py: up to OUTCOMES
        # distinct discrete outcomes per pair: the whole-cell change of each variable)
        "out_change",       # int64[nP, OUTCOMES, k]
        "out_count",        # int64[nP, OUTCOMES]
        "out_rsum",         # float64[nP, OUTCOMES] reward sums
        "out_n",            # int64[nP] distinct outcomes stored
        "val_n",            # int64[nP] used predictions checked against the next real try
        "val_err",          # int64[nP] of them wrong (another next state)
        # kept up to date where the counts change, so that a query reads two flags:
        "known",            # int64[nP] the slot of the pair's mode if it knows it, else -1
        "distrusted",       # int64[nP] 1 once its checks distrust it (predicates.distrusts)
        "contradictions",   # int64[nP] kwik known-ness: outcomes that were not the pair's mode
        # prediction as a prior (method.prediction.prior): the outcome distribution of the
        # pair queried last, as the learner reads it (learners/: prior)
        "prior_s",          # int64[OUTCOMES] each outcome's next state
        "prior_r",          # float64[OUTCOMES] its mean reward
        "prior_c",          # float64[OUTCOMES] its count
        "rew_samples",      # float64[nP, REWARD_SAMPLES] each pair's last rewards, in a ring
        "rew_n",            # int64[nP] rewards recorded (the ring's next slot: rew_n % size)
        "rew_sorted",       # float64[REWARD_SAMPLES] work space of their median
        # the feed-forward predictor (learners/mlp.py; zero-size unless it is used)
        "mlp_w1", "mlp_b1", "mlp_w2", "mlp_b2", "mlp_x", "mlp_y", "mlp_count",
    )


define_state(EnvKnowledge, EnvKnowledgeType)
define_state(AgentKnowledge, AgentKnowledgeType)

Params = namedtuple("Params", [
    "learner", "alpha", "gamma", "epsilon", "random_ties",
    *learners.PARAMS,  # each learner's own (learners/: PARAMS)
    "method", "predicate", "t_a", "t_e",
    "predictor_alpha", "sample_mean",
    "predictor_kind", "mlp_retrain_every", "mlp_epochs", "mlp_rate",
    "oracle", "error_rate", "error_low", "error_high", "error_r_low", "error_r_high",
    "quiet_from_agent", "count_arrivals", "round_position",
    "sf_alpha", "sf_gamma", "sf_visits", "sf_on_arrival", "tau",
    "conf_delta", "val_epsilon", "knownness", "n_known", "sensing_error", "prior",
])


# ------------------------------------------------------------------------------ the parts
@inline_kernel
def update_learner(env, ek, p, learner, s, a, s2, r, real, a2, counters):
    """Update L_e with one transition, real or predicted (one 'update' of Section II): the
    learner's own update (learners/), given the next action a2 (-1: none), which counts the
    state backups it does."""
    counters[ENV_UPDATES] += 1
    counters[BACKUPS] += learners.update(env, ek, p, learner, s, a, s2, r, real, a2)


def release(env, ek, p, learner, a2, counters):
    """An on-policy learner's waiting real transition (learn) updates L_e, given the next
    action a2 (-1: there is none, the episode was cut); nothing if none waits. Of a
    learner that is not on-policy, a constant of the kernel, no code at all (so its update is
    not inlined again where it could not run). A loop that cuts an episode calls it with -1
    (task_kernel's time limit, the network's dropped message)."""


@overload(release, inline="always", prefer_literal=True)
def _release(env, ek, p, learner, a2, counters):
    if isinstance(learner, types.IntegerLiteral) and not learners.on_policy(
            learner.literal_value):
        return lambda env, ek, p, learner, a2, counters: None

    def impl(env, ek, p, learner, a2, counters):
        if ek.pending[0] >= 0:
            update_learner(env, ek, p, learner, ek.pending[0], ek.pending[1], ek.pending[2],
                           ek.pending_r[0], True, a2, counters)
            ek.pending[0] = -1
    return impl


@inline_kernel
def agent_centric_predict(env, ak, p, predictor, s, d, a):
    """L_a(s, d, a) -> <s'^, r^>: the learned tabular predictor, the oracle with errors
    (Fig. 6), or the network's reward predictor (whose next state is known a priori)."""
    if predictor == PREDICT_ORACLE:
        return pred.oracle_predict(env, ak, s, a, p.error_rate, p.error_low, p.error_high,
                                   p.error_r_low, p.error_r_high)
    if predictor == PREDICT_MLP:
        return env.next_state[s, a], mlp.predict(ak, env.features[d, a])
    return pred.predict(env, ak, s, d, a, p.round_position)


@inline_kernel
def predicate_counts(ek, ak, p, s, t):
    """The visits of s before this one and the steps taken, as the authors_code predicate
    reads them: counted by departures and from the task's start (ours), or as the authors'
    code counts them (``p.count_arrivals``: by arrivals, so the start's initial placement is no
    visit and leaves -1 earlier ones; ``p.quiet_from_agent``: from the agent's creation).

    Every count is read, then one chosen: read behind a condition, numba keeps an atomic
    reference count on ``ek`` and ``ak`` around the read, at every query (the Q-learning
    prediction kernel ran 28% slower)."""
    by_arrivals, by_departures, agent_steps = ek.arrivals[s] - 1, ek.visits[s], ak.steps[0]
    visits = by_arrivals if p.count_arrivals else by_departures
    return visits, agent_steps if p.quiet_from_agent else t


@inline_kernel
def agent_centric_experience(env, ak, predictor, d, a):
    """T_a of the predicate: the pair's experience, or for the network predictor the number of
    transitions it has been trained on."""
    if predictor == PREDICT_MLP:
        return ak.mlp_count[1]
    return ak.T_a[env.pair[d, a]]


# ----------------------------------------------------------------------------- Algorithm 1
@inline_kernel
def choose(env, ek, ak, p, learner, method, predictor, confident, prior, s, d, t, counters):
    """In the observed states s and d, transfer knowledge and select the action a' to execute
    (transfer_and_select); an on-policy learner's last real transition then updates L_e with
    a' (release)."""
    a = transfer_and_select(env, ek, ak, p, learner, method, predictor, confident, prior, s,
                            d, t, counters)
    release(env, ek, p, learner, a, counters)
    return a


@inline_kernel
def transfer_and_select(env, ek, ak, p, learner, method, predictor, confident, prior, s, d, t,
                        counters):
    """Algorithm 1 before acting: in the observed states s and d, transfer knowledge and
    select the action a' to execute.

    With ``prior`` (method.prediction.prior=pseudo_counts) a prediction is the pair's outcome
    distribution (predictor.table_prior; any other predictor's prediction as one outcome),
    which the learner takes as a prior (learners/: prior), with its point prediction: the most
    frequent outcome's state and the median of the pair's recent rewards. ``prior`` and
    ``predictor`` are constants of the kernel, so numba prunes the branches a kernel does not
    take before it types it: a kernel without priors types none of their code."""
    n_actions = ek.Q.shape[1]
    if method == PREDICTION:
        visits, steps = predicate_counts(ek, ak, p, s, t)
        for a in range(n_actions):
            counters[PREDICATE_EVALS] += 1
            k = -1  # the confident predicate's known outcome of (d, a)
            if confident:
                k = confident_outcome(ek, ak, p, s, a, env.pair[d, a])
                fire = k >= 0
            else:
                fire = knowledge_transfer_predicate(
                    p.predicate, agent_centric_experience(env, ak, predictor, d, a),
                    ek.T_e[s, a], visits, steps, p.t_a, p.t_e)
            if not fire:
                continue
            n = 0  # the prior's outcomes (ak.prior_s, prior_r, prior_c)
            if prior and predictor == PREDICT_TABLE:  # the pair's outcome distribution
                n, s_hat, r_hat = pred.table_prior(env, ak, s, env.pair[d, a])
            elif k >= 0 and predictor == PREDICT_TABLE:  # the known mode itself
                s_hat, r_hat = pred.predict_outcome(env, ak, s, env.pair[d, a], k)
            else:  # (under confident, Fig. 6's oracle: its errors drawn at query time)
                s_hat, r_hat = agent_centric_predict(env, ak, p, predictor, s, d, a)
                if prior:  # any other predictor's prediction: a prior of one outcome
                    n = pred.point_prior(ak, s_hat, r_hat)
            counters[PREDICTIONS] += 1
            if s_hat == env.next_state[s, a]:
                counters[PREDICTIONS_RIGHT] += 1
            if prior:  # taken by the learner as a prior: one update of L_e
                counters[ENV_UPDATES] += 1
                counters[BACKUPS] += learners.prior(env, ek, p, learner, s, a, ak.prior_s,
                                                    ak.prior_r, ak.prior_c, n, s_hat, r_hat)
            else:
                if confident:
                    ek.pred_s[s, a] = s_hat  # what its validation checks
                update_learner(env, ek, p, learner, s, a, s_hat, r_hat, False, -1, counters)
    elif method == SHARED_FEATURES:
        # a novel state gets the agent-centric values: at its first departures, or on arrival
        # (learn), where the state the agent is placed in, never arrived in, gets them here
        placed = ek.visits[s] + ek.arrivals[s] == 0
        if ek.visits[s] < p.sf_visits and (placed or not p.sf_on_arrival):
            shared_features_initialise(ek.Q, ak.Q_agent, env.pair, s, d)
    elif method == ABSTRACT_POLICY:
        a = abstract_policy_action(ak.abstract_greedy, env.pair, d, t, p.tau)
        if a >= 0:
            return a
    return epsilon_greedy(ek.Q, s, p.epsilon, p.random_ties)


@inline_kernel
def learn(env, ek, ak, p, learner, method, predictor, confident, sensing, prior, union, s, d, a,
          s2, s2_seen, d2, r, counters):
    """Update L_e with the real transition <s, a, s2, r> and train the agent-centric system.

    ``s2_seen`` is the state the agent observed after acting, what L_a learns to predict: s2
    itself, except where touching a goal ends the trial in an absorbing state (the robot),
    where it is the pose the robot touched it from. ``d2``: the agent-centric state after.
    ``union``: the confident predicate's predicates.union_log, a constant of the task.

    The confident predicate: at each real try of <s, a> that follows a used prediction for
    it, the last prediction used is checked against the real outcome (its pair's validation
    counts): Q-learning keeps predicting until t_e real tries, so each of its predictions
    gets its check; an error after which the checks distrust the pair (predicates.distrusts)
    does so for good (it predicts no more, so it is checked no more). The learner then
    drops what predictions put into its knowledge of the pair (learners.forget: the
    model-based learner, which predicts only before the first real try, validate() holding
    its t_e at 1, drops them from its model).

    An on-policy learner's update of the transition (learners/: ON_POLICY) waits for the next
    action: the next ``choose`` gives it, after the predictions made in s2; where an episode
    is cut by the time limit, ``release`` gives -1 (no next action); into a terminal state it
    runs here (a terminal state is worth 0 whatever follows). Everything else here runs at
    once, in Algorithm 1's order. The task's last transition, whose next action is never
    chosen, waits for good (our choice: so the Q a run stopped after step t ends with is
    the Q its greedy policy at t is taken from, run_task's checkpoints; a learner that is not
    on-policy has the update of every transition).
    """
    if confident and method == PREDICTION and ek.pred_s[s, a] >= 0:
        i = env.pair[d, a]
        ak.val_n[i] += 1
        if ek.pred_s[s, a] != s2_seen:
            ak.val_err[i] += 1
            if predicates.distrusts(p, ak.val_n[i], ak.val_err[i]):
                ak.distrusted[i] = 1
        ek.pred_s[s, a] = -1
        learners.forget(ek, learner, s, a)
    if method == SHARED_FEATURES and p.sf_on_arrival and ek.arrivals[s2] < p.sf_visits:
        shared_features_initialise(ek.Q, ak.Q_agent, env.pair, s2, d2)  # before it is read
    if learners.on_policy(learner) and not env.terminal[s2]:  # it waits for the next action
        ek.pending[0], ek.pending[1], ek.pending[2] = s, a, s2
        ek.pending_r[0] = r
    else:
        update_learner(env, ek, p, learner, s, a, s2, r, True, -1, counters)
    ek.T_e[s, a] += 1
    ek.visits[s] += 1
    ek.arrivals[s2] += 1
    ak.steps[0] += 1
    counters[STEPS] += 1
    if method == PREDICTION:
        counters[AGENT_TRAINING] += 1
        if predictor == PREDICT_MLP:
            mlp.observe(ak, env.features[d, a], r, p.mlp_retrain_every, p.mlp_epochs, p.mlp_rate)
        else:
            s2_rec, r_rec = s2_seen, r  # the consequence the agent-centric system records
            if sensing and np.random.random() < p.sensing_error:  # (sensing: it is > 0)
                s2_rec, r_rec = pred.random_consequence(env, ak, s, p.error_low, p.error_high,
                                                        p.error_r_low, p.error_r_high)
            i = env.pair[d, a]
            kwik = confident and p.knownness == predicates.KWIK
            before = pred.mode_outcome(ak, i) if kwik else -1  # the mode until now
            slot = pred.train(env, ak, s, d, a, s2_rec, r_rec, p.predictor_alpha,
                              p.sample_mean, confident)
            if prior:  # it reads the outcome counts too, and the recent rewards
                pred.record_outcome(ak, i, r_rec)
                pred.record_reward(ak, i, r_rec)
            if confident:  # the outcome counts changed: does the pair know its mode now?
                predicates.update_known(ak, p, i, before, slot, union)
    elif method == SHARED_FEATURES:
        counters[AGENT_TRAINING] += 1
        shared_features_train(ak.Q_agent, env.pair, env.terminal, d, a, s2, d2, r, p.sf_alpha,
                              p.sf_gamma)


# A greedy policy stored as each state's action (run_task's checkpoints): 4 bytes a state where
# a copy of Q takes 8 an action.
POLICY_DTYPE = np.int32


@kernel
def greedy_actions_into(Q, out):
    """out[s]: each state's first greedy action (the first of tied maxima, as np.argmax does);
    reads Q, draws nothing."""
    for s in range(Q.shape[0]):
        best = 0
        for a in range(1, Q.shape[1]):
            if Q[s, a] > Q[s, best]:
                best = a
        out[s] = best


@kernel
def greedy_actions(Q):
    """The greedy policy of Q (greedy_actions_into), as an array of POLICY_DTYPE."""
    out = np.zeros(Q.shape[0], POLICY_DTYPE)
    greedy_actions_into(Q, out)
    return out


@kernel
def seed_kernels(seed):
    """Seed numba's generator (the one the kernels draw from) at a task's start."""
    np.random.seed(seed)


@kernel
def end_task(env, ek, ak, method):
    """Task change: the abstract policy adds this task's greedy actions to its sets."""
    if method == ABSTRACT_POLICY:
        abstract_policy_learn(ak.abstract_greedy, env.pair, ek.Q, ek.visits, env.terminal,
                              env.agent_state)


# ------------------------------------------------------------------- the task's outcomes
@inline_kernel
def draw_outcome(env, s, a):
    """The outcome of (s, a) in a stochastic task (envs/tabular.py), drawn from the run's
    stream: the first j whose cumulative probability exceeds one uniform draw (made only
    where (s, a) has more than one outcome)."""
    i = s * env.next_state.shape[1] + a
    lo, hi = env.succ_ptr[i], env.succ_ptr[i + 1]
    if hi - lo > 1:
        u = np.random.random()
        acc = 0.0
        for j in range(lo, hi - 1):
            acc += env.succ_prob[j]
            if u < acc:
                return j
    return hi - 1


@inline_kernel
def draw_start(env):
    """A stochastic task's (re)start: drawn as draw_outcome draws, where it has more than one
    start state; else its start."""
    n = env.start_states.shape[0]
    if n > 1:
        u = np.random.random()
        acc = 0.0
        for j in range(n - 1):
            acc += env.start_prob[j]
            if u < acc:
                return env.start_states[j]
    return env.start_states[n - 1] if n > 0 else env.start


@inline_kernel
def outcome_state(env, stochastic, j, s, a):
    """The next state of the step: outcome j's in a stochastic task, else the table's."""
    if stochastic:
        return env.succ_state[j]
    return env.next_state[s, a]


@inline_kernel
def outcome_reward(env, stochastic, j, s, a):
    """The step's reward (as outcome_state)."""
    if stochastic:
        return env.succ_reward[j]
    return env.reward[s, a]


@inline_kernel
def outcome_events(env, stochastic, j, s, a):
    """The step's EVENT_* flags (as outcome_state; read in an episodic task only)."""
    if stochastic:
        return env.succ_events[j]
    return env.events[s, a]


def task_kernel(learner, method, predictor, confident, sensing, prior, stochastic=False):
    """Algorithm 1's loop over one task: _task_kernel, one per combination however the
    arguments are passed."""
    return _task_kernel(learner, method, predictor, confident, sensing, prior, bool(stochastic))


@functools.lru_cache(maxsize=None)
def _task_kernel(learner, method, predictor, confident, sensing, prior, stochastic):
    """Algorithm 1's loop over one task (a TabularEnv), compiled for one combination of parts.

    ``learner``, ``method``, ``predictor``, ``confident`` (the predicate is the confident
    one), ``sensing`` (sensing errors are drawn), ``prior`` (predictions are priors:
    kernel_key) and ``stochastic`` (the task's outcomes are drawn: envs/tabular.py) are
    closure constants, so
    each combination gets machine code with the other parts' branches folded away: code left
    in a branch that is never taken slows the loop several times over. numba caches each
    closure on disk by its constants.
    """

    @kernel
    def run_task_kernel(env, ek, ak, p, n_steps, seed, rewards, counters, events, snap_at,
                        snaps):
        np.random.seed(seed)
        s = draw_start(env) if stochastic else env.start
        k = np.int64(0)  # steps into the episode (an episodic task ends one at env.time_limit)
        c = np.int64(0)  # the next greedy policy to take (after step snap_at[c])
        episodic = env.time_limit > 0
        union = predicates.union_log(ak.T_a.shape[0], p.conf_delta) if confident else 0.0
        for t in range(n_steps):
            d = env.agent_state[s]
            a = choose(env, ek, ak, p, learner, method, predictor, confident, prior, s, d, t,
                       counters)
            j = draw_outcome(env, s, a) if stochastic else np.int64(0)
            s2 = outcome_state(env, stochastic, j, s, a)
            r = outcome_reward(env, stochastic, j, s, a)
            k += 1
            if episodic and outcome_events(env, stochastic, j, s, a) & EVENT_GOAL:
                r = r - env.success_decay * (k / env.time_limit)  # MiniGrid's own expression
            learn(env, ek, ak, p, learner, method, predictor, confident, sensing, prior, union, s,
                  d, a, s2, s2, env.agent_state[s2], r, counters)
            rewards[t] = r
            truncated = k == env.time_limit  # never when time_limit is 0
            if episodic and events.shape[0] > 0:
                events[t] = outcome_events(env, stochastic, j, s, a) | (
                    EVENT_END if env.terminal[s2] or truncated else 0) | (
                    EVENT_TRUNCATED if truncated else 0)
            if truncated:  # an on-policy learner's last update of the episode: no a' in s2
                release(env, ek, p, learner, np.int64(-1), counters)
            if env.terminal[s2] or truncated:
                s = draw_start(env) if stochastic else env.start
                k = 0
            else:
                s = s2
            while c < snap_at.shape[0] and snap_at[c] == t + 1:  # reads Q, draws nothing
                greedy_actions_into(ek.Q, snaps[c])
                c += 1
        end_task(env, ek, ak, method)

    return run_task_kernel


@functools.lru_cache(maxsize=None)
def step_kernels(learner, method, confident, sensing, prior):
    """Algorithm 1 one step at a time, for an environment that steps outside numba.

    Returns (act, observe, prediction_for):
    - ``act(env, ek, ak, p, s, d, t, counters) -> a'``: choose (records d as the agent-centric
      state last seen in s, which the abstract policy reads at the task's end);
    - ``observe(env, ek, ak, p, s, d, a, s2, s2_seen, d2, r, counters)``: learn;
    - ``prediction_for(env, ek, ak, p, s, d, a, t) -> (fired, s'^, r^)``: whether the predicate
      held for a, as ``choose`` evaluated it, and the prediction it then used, for measuring
      accuracy (it draws no random numbers and changes nothing).
    Constants are folded as in ``task_kernel``.
    """

    @kernel
    def act(env, ek, ak, p, s, d, t, counters):
        env.agent_state[s] = d
        return choose(env, ek, ak, p, learner, method, PREDICT_TABLE, confident, prior, s, d, t,
                      counters)

    @kernel
    def observe(env, ek, ak, p, s, d, a, s2, s2_seen, d2, r, counters):
        union = predicates.union_log(ak.T_a.shape[0], p.conf_delta) if confident else 0.0
        learn(env, ek, ak, p, learner, method, PREDICT_TABLE, confident, sensing, prior, union,
              s, d, a, s2, s2_seen, d2, r, counters)

    @kernel
    def prediction_for(env, ek, ak, p, s, d, a, t):
        if confident:
            k = confident_outcome(ek, ak, p, s, a, env.pair[d, a])
            if k < 0:
                return False, -1, 0.0
            s_hat, r_hat = pred.predict_outcome(env, ak, s, env.pair[d, a], k)
            return True, s_hat, r_hat
        visits, steps = predicate_counts(ek, ak, p, s, t)
        fired = knowledge_transfer_predicate(
            p.predicate, agent_centric_experience(env, ak, PREDICT_TABLE, d, a), ek.T_e[s, a],
            visits, steps, p.t_a, p.t_e)
        if prior:  # the prior's point prediction (the work spaces alone change)
            _, s_hat, r_hat = pred.table_prior(env, ak, s, env.pair[d, a])
        else:
            s_hat, r_hat = pred.predict(env, ak, s, d, a, p.round_position)
        return fired, s_hat, r_hat

    return act, observe, prediction_for


# ------------------------------------------------------------------------------ Python face
def new_env_knowledge(n_states, n_actions, q_init, learner, max_successors=16,
                      max_predecessors=64):
    """Fresh environment-centric knowledge (cleared at each task change) for ``learner``."""
    capacities = {"max_successors": max_successors, "max_predecessors": max_predecessors}
    return EnvKnowledge(
        Q=np.full((n_states, n_actions), float(q_init)),
        T_e=np.zeros((n_states, n_actions), np.int64),
        visits=np.zeros(n_states, np.int64),
        arrivals=np.zeros(n_states, np.int64),
        pred_s=np.full((n_states, n_actions), -1, np.int64),
        pending=np.full(3, -1, np.int64),
        pending_r=np.zeros(1),
        **learners.knowledge(learner, n_states, n_actions, capacities),
    )


def new_agent_knowledge(n_pairs, n_state_vars, sf_q_init, mlp_weights=None, history=0):
    """Fresh agent-centric knowledge (kept across task changes) over ``n_pairs`` agent-centric
    pairs; ``mlp_weights`` (learners/mlp.initial_weights) and ``history`` for the network
    predictor."""
    if mlp_weights is None:
        mlp_weights = mlp.initial_weights(0, 0, 0)
    n_features = mlp_weights["mlp_w1"].shape[0]
    return AgentKnowledge(
        T_a=np.zeros(n_pairs, np.int64),
        delta=np.zeros((n_pairs, n_state_vars)),
        r_hat=np.zeros(n_pairs),
        Q_agent=np.full(n_pairs, float(sf_q_init)),
        abstract_greedy=np.zeros(n_pairs, np.int64),
        scratch=np.zeros(n_state_vars, np.int64),
        steps=np.zeros(1, np.int64),
        out_change=np.zeros((n_pairs, pred.OUTCOMES, n_state_vars), np.int64),
        out_count=np.zeros((n_pairs, pred.OUTCOMES), np.int64),
        out_rsum=np.zeros((n_pairs, pred.OUTCOMES)),
        out_n=np.zeros(n_pairs, np.int64),
        val_n=np.zeros(n_pairs, np.int64),
        val_err=np.zeros(n_pairs, np.int64),
        known=np.full(n_pairs, -1, np.int64),
        distrusted=np.zeros(n_pairs, np.int64),
        contradictions=np.zeros(n_pairs, np.int64),
        prior_s=np.zeros(pred.OUTCOMES, np.int64),
        prior_r=np.zeros(pred.OUTCOMES),
        prior_c=np.zeros(pred.OUTCOMES),
        rew_samples=np.zeros((n_pairs, pred.REWARD_SAMPLES)),
        rew_n=np.zeros(n_pairs, np.int64),
        rew_sorted=np.zeros(pred.REWARD_SAMPLES),
        **mlp_weights,
        mlp_x=np.zeros((history, n_features)),
        mlp_y=np.zeros(history),
        mlp_count=np.zeros(2, np.int64),
    )


def kernel_predictor(p) -> int:
    """The predictor constant the kernels are compiled for, from a run's Params."""
    return PREDICT_ORACLE if p.oracle else int(p.predictor_kind)


def kernel_key(p) -> tuple:
    """task_kernel's constants for a run's Params: (learner, method, predictor, confident,
    sensing, prior)."""
    return (int(p.learner), int(p.method), kernel_predictor(p), bool(p.predicate == CONFIDENT),
            bool(p.sensing_error > 0.0), bool(p.prior))


def step_kernels_for(p):
    """step_kernels for a run's Params, each compiled by one process at a time
    (jit.first_call_shared)."""
    learner, method, _, confident, sensing, prior = kernel_key(p)
    return tuple(map(jit.first_call_shared, step_kernels(learner, method, confident, sensing,
                                                         prior)))


def run_task(env, ek, ak, p, n_steps, seed, with_events=False, snapshot_at=None):
    """Run one task; returns (rewards per step, counters), and with ``with_events`` the
    per-step flags of an episodic task (envs/tabular.py EVENT_*) after them. With
    ``snapshot_at`` (increasing step counts in [1, n_steps]), the greedy policy of Q after each
    of those steps comes last, as an array [checkpoint, state] of actions (greedy_actions: what
    the greedy policy's exact value during learning needs, optimality.py); taking it changes
    nothing in the run. Validates what the kernel trusts."""
    if n_steps < 0:
        raise ValueError(f"n_steps must be >= 0, got {n_steps}")
    if not 0 <= seed < 2 ** 32:
        raise ValueError(f"seed must be in [0, 2**32), got {seed}")
    if ek.Q.shape != env.next_state.shape:
        raise ValueError("environment-centric knowledge does not match the environment")
    if is_stochastic(env) and (env.succ_ptr.shape[0] != env.next_state.size + 1
                               or env.succ_ptr[-1] != env.succ_state.shape[0]
                               or np.any(np.diff(env.succ_ptr) < 1)):
        raise ValueError("a stochastic task's outcome rows do not cover each (s, a) once")
    snap_at = np.asarray([] if snapshot_at is None else snapshot_at, np.int64)
    if len(snap_at) and (snap_at[0] < 1 or snap_at[-1] > n_steps or np.any(np.diff(snap_at) <= 0)):
        raise ValueError(f"snapshot_at must increase within [1, {n_steps}]")
    rewards = np.zeros(n_steps)
    counters = np.zeros(N_COUNTERS, np.int64)
    events = np.zeros(n_steps if with_events else 0, np.int8)
    snaps = np.zeros((len(snap_at), ek.Q.shape[0]), POLICY_DTYPE)
    jit.call(task_kernel(*kernel_key(p), is_stochastic(env)), env, ek, ak, p, np.int64(n_steps),
             np.int64(seed), rewards, counters, events, snap_at, snaps)
    out = (rewards, counters, events) if with_events else (rewards, counters)
    return (*out, snaps) if snapshot_at is not None else out
