"""Model-based RL with prioritized sweeping (paper eq. 4; Moore & Atkeson 1993), a learner of
the package (its face: learners/__init__.py).

The model keeps, for each (s, a), up to K observed successors with their counts T[s,a,s'] and
reward sums (so R[s,a,s'] is a mean), and for each s' the list of (s, a) that led to it. Q is
computed by eq. 4:  Q[s,a] = sum_s' P(s'|s,a) (R[s,a,s'] + gamma max_a' Q[s',a']).

Two models (``learner.model_based.model``): ``counts`` (eq. 4's T: every transition is counted)
and ``latest``, the authors' "tracking" model (ModelBasedValue.cs with amnesia, lines 174-185):
each transition replaces the pair's model by itself, T[s,a,s'] = 1 and every other successor's
count 0 (kept in the lists with weight 0, as their code keeps them in its table).

Prioritized sweeping after a real transition from s: s enters the queue with infinite priority;
each iteration pops the state u of highest priority, backs up all of its actions by eq. 4 (one
"backup"), and raises each predecessor (p, b) of u to priority |dV(u)| * w, where w is
P(u|p,b) (Moore & Atkeson) or the count T[p,b,u] (the authors' code), when both |dV(u)| and
that priority exceed ``theta`` (so only priorities above theta are ever queued). It stops after
``max_backups`` backups (``learner.model_based.cap``: popped states, or Q values backed up,
the paper's "up to 200 Q values") or when the queue is empty; the rest of the queue is kept
for the next sweep. Pairs (s, a) never tried keep their initial value (optimism).

The kernels take the environment (``env``: its ``terminal`` flags) and the learner's
EnvKnowledge (``ek``) StructRefs and read their arrays where they use them: unpacking arrays
into arguments costs an atomic reference count per array per call, which halves the speed.
"""
from dataclasses import dataclass

import numpy as np

from ..jit import inline_kernel, kernel
from ..schema import key
from .q_learning import state_value

WEIGHT_PROBABILITY, WEIGHT_COUNT = 0, 1
PRIORITY_WEIGHTS = {"probability": WEIGHT_PROBABILITY, "count": WEIGHT_COUNT}
MODELS = ("counts", "latest")  # learner.model_based.model (module docstring)

# ------------------------------------------------------------------- its face (learners/)
NAME, ID = "model_based", 1
TITLE, SHORT = "model-based (prioritized sweeping)", "MB"


CAPS = ("states", "values")  # learner.model_based.cap: what max_backups counts


@dataclass
class Config:
    epsilon: float = key("the model-based learner's exploration", lo=0, hi=1)
    max_backups: int = key("prioritized sweeping's backups per transition", lo=1)
    cap: str = key("what max_backups counts: states (popped states, each backing up every "
                   "tried action) | values (Q values backed up: the paper's 'up to 200 Q "
                   "values')", choices=CAPS)
    model: str = key("counts: eq. 4's T[s,a,s'] | latest: the last transition alone",
                     choices=MODELS)
    theta: float = key("the sweep stops at priorities <= theta", lo=0)
    priority_weight: str = key("a predecessor's priority weight", choices=tuple(PRIORITY_WEIGHTS))
    max_successors: int = key("the model's capacity per (s, a)", lo=1)
    max_predecessors: int = key("the predecessor list's capacity per state", lo=1)
    matched_pilot_seeds: int = key("the compute-matched control's budget: prediction's backups "
                                   "a step, measured on this many runs of seeds of their own",
                                   lo=1)


# predicted_once / retract_predicted (method.prediction.predicted_counts / retract): how
# predicted transitions stay in the model (the predicted counts below);
# predicted_sweep: how a predicted transition updates it (method.prediction.predicted_update);
# matched_backups: the compute-matched control of its transfer by prediction (COMPUTE_MATCHED):
# the state backups a real step it spends at least, prediction's measured spending (0: off;
# set at run time from the pilot runs, spend_matched);
# prior_kappa: a prior's total pseudo-count (method.prediction.kappa; 0 without the prior)
# cap_values: max_backups counts Q values backed up, not popped states (learner.model_based.cap)
PARAMS = ("max_backups", "theta", "ps_weight", "model_latest", "predicted_sweep",
          "matched_backups", "predicted_once", "retract_predicted", "prior_kappa", "cap_values")
PREDICTED_COUNTS = ("every_visit", "once")  # method.prediction.predicted_counts
# The control of transfer by prediction's computation: no transfer with prediction's backups a
# step. Its budget is measured before the scored runs, on ``matched_pilot_seeds`` runs of
# transfer by prediction on seeds of their own (run/conditions.py: pilot): the sweeps of
# prediction stop at theta long before their cap, so no fixed cap can match them.
COMPUTE_MATCHED = (NAME, {})
# What the control matches (learners/: COMPUTE): prioritized sweeping's state backups.
COMPUTE = "backups"
ON_POLICY = False  # eq. 4 backs up max_a' Q[s', a'] over its model, not the next action


def work(updates, predictions, returned) -> dict:
    """Its work a step (learners/: work): each update of L_e, real or predicted, enters the
    model; its values change by the sweeps' state backups (the update returns them), each
    backing up every tried action of one state."""
    return {"value_updates": 0 * updates, "backups": returned, "model_updates": updates}


def params(cfg) -> dict:
    mb = cfg.learner.model_based
    return dict(max_backups=int(mb.max_backups), theta=float(mb.theta),
                cap_values=mb.cap == "values",
                ps_weight=PRIORITY_WEIGHTS[mb.priority_weight],
                model_latest=mb.model == "latest",
                predicted_sweep=cfg.method.prediction.predicted_update == "sweep",
                matched_backups=0.0,
                predicted_once=cfg.method.prediction.predicted_counts == "once",
                retract_predicted=bool(cfg.method.prediction.retract),
                prior_kappa=(float(cfg.method.prediction.kappa)
                             if cfg.method.prediction.prior == "pseudo_counts" else 0.0))



# The model (successors, counts, reward sums, predecessors), the sweep's priority queue, and
# the part of each count and reward sum that predicted transitions put there (pred_count,
# pred_reward_sum: read only under predicted_once or retract_predicted, allocated with the
# model whatever the run, so no Params can make a kernel read past an array).
# The compute-matched control's account: the backups it may still spend (mb_credit), and the
# states with a tried action in the order first tried (mb_states[:mb_n_states[0]]), from which
# it draws the states it backs up once its queue is empty.
KNOWLEDGE = ("succ", "count", "reward_sum", "n_succ", "total", "preds", "n_preds",
             "heap", "pos", "prio", "size", "pred_count", "pred_reward_sum",
             "mb_credit", "mb_states", "mb_n_states")


def knowledge(n_states, n_actions, capacities, used) -> dict:
    """The model for ``capacities`` (max_successors, max_predecessors); unless used, empty
    (the queue's size counter aside)."""
    ms, k, m = ((n_states, capacities["max_successors"], capacities["max_predecessors"])
                if used else (0, 0, 0))
    return dict(
        pred_count=np.zeros((ms, n_actions, k)),
        pred_reward_sum=np.zeros((ms, n_actions, k)),
        succ=np.zeros((ms, n_actions, k), np.int64),
        count=np.zeros((ms, n_actions, k)),
        reward_sum=np.zeros((ms, n_actions, k)),
        n_succ=np.zeros((ms, n_actions), np.int64),
        total=np.zeros((ms, n_actions)),
        preds=np.zeros((ms, m), np.int64),
        n_preds=np.zeros(ms, np.int64),
        heap=np.zeros(ms, np.int64),
        pos=np.full(ms, -1, np.int64),
        prio=np.zeros(ms),
        size=np.zeros(1, np.int64),
        mb_credit=np.zeros(1),
        mb_states=np.zeros(ms, np.int64),
        mb_n_states=np.zeros(1, np.int64),
    )


# ----------------------------------------------------------------------------- priority queue
# A binary max-heap of states with a position index, so a state's priority can be raised in
# O(log n). ek.heap[i] is a state, ek.pos[s] its place in the heap (-1: not queued),
# ek.prio[s] its priority, ek.size[0] the number queued.

@inline_kernel
def _swap(ek, i, j):
    a, b = ek.heap[i], ek.heap[j]
    ek.heap[i], ek.heap[j] = b, a
    ek.pos[b], ek.pos[a] = i, j


@inline_kernel
def _sift_up(ek, i):
    while i > 0:
        parent = (i - 1) >> 1
        if ek.prio[ek.heap[parent]] >= ek.prio[ek.heap[i]]:
            break
        _swap(ek, i, parent)
        i = parent


@inline_kernel
def _sift_down(ek, i, n):
    while True:
        left = 2 * i + 1
        if left >= n:
            return
        child = left
        if left + 1 < n and ek.prio[ek.heap[left + 1]] > ek.prio[ek.heap[left]]:
            child = left + 1
        if ek.prio[ek.heap[i]] >= ek.prio[ek.heap[child]]:
            return
        _swap(ek, i, child)
        i = child


@inline_kernel
def queue_raise(ek, s, priority):
    """Queue s with priority max(its current priority, ``priority``)."""
    if ek.pos[s] < 0:
        n = ek.size[0]
        ek.heap[n] = s
        ek.pos[s] = n
        ek.prio[s] = priority
        ek.size[0] = n + 1
        _sift_up(ek, n)
    elif priority > ek.prio[s]:
        ek.prio[s] = priority
        _sift_up(ek, ek.pos[s])


@inline_kernel
def queue_pop(ek):
    """Remove and return the state of highest priority (the queue must not be empty).

    Written without a branch (when the top was the only one, ``last`` is the top itself,
    written back into a heap now empty): numba prunes the reference counting of ``ek``
    across an inlined function only when its body has no branch around its reads; with an
    ``if n > 0`` it made two atomic increments and decrements per state popped (10% of a
    noisy model-based run)."""
    top = ek.heap[0]
    n = ek.size[0] - 1
    ek.size[0] = n
    last = ek.heap[n]
    ek.heap[0] = last
    ek.pos[last] = 0
    ek.pos[top] = -1  # after pos[last]: they are one state when n == 0
    _sift_down(ek, 0, n)
    return top


# ----------------------------------------------------------------------------------- model
@inline_kernel
def model_add(ek, s, a, s2, r, latest):
    """Record one transition <s, a, s', r> in the counts T and reward sums R; with ``latest``
    it replaces what the model held for (s, a). Returns the successor's slot."""
    return model_add_weight(ek, s, a, s2, 1.0, r, latest)


@inline_kernel
def model_add_weight(ek, s, a, s2, weight, reward_part, latest):
    """Add ``weight`` to the count T[s,a,s'] and ``reward_part`` to its reward sum (a
    transition: 1 and r; a prior's outcome: its pseudo-count and that times its reward); with
    ``latest`` it first drops what the model held for (s, a). Returns the successor's slot."""
    n_actions = ek.succ.shape[1]
    k = 0
    while k < ek.n_succ[s, a] and ek.succ[s, a, k] != s2:
        k += 1
    if k == ek.n_succ[s, a]:
        if k == ek.succ.shape[2]:
            raise ValueError("model-based learner: more successors of one (s, a) than its capacity")
        ek.succ[s, a, k] = s2
        ek.n_succ[s, a] = k + 1
        m = ek.n_preds[s2]
        if m == ek.preds.shape[1]:
            raise ValueError("model-based learner: more predecessors of one state than its capacity")
        ek.preds[s2, m] = s * n_actions + a
        ek.n_preds[s2] = m + 1
    if latest:
        for j in range(ek.n_succ[s, a]):
            ek.count[s, a, j] = 0.0
            ek.reward_sum[s, a, j] = 0.0
    ek.count[s, a, k] += weight
    ek.reward_sum[s, a, k] += reward_part
    recount(ek, s, a)
    return k


@inline_kernel
def recount(ek, s, a):
    """T[s, a] = the sum of the counts, in the successors' order (so that fractional
    pseudo-counts sum alike wherever they are summed; whole counts sum exactly in any order)."""
    total = 0.0
    for j in range(ek.n_succ[s, a]):
        total += ek.count[s, a, j]
    ek.total[s, a] = total


@inline_kernel
def retract_predicted(ek, s, a):
    """Take out of the model of (s, a) what predicted transitions put there: its real
    transitions alone remain (exact where the counts are whole numbers, and for a pair whose
    counts are all predicted, as a prior's untried pair: x - x is 0)."""
    for j in range(ek.n_succ[s, a]):
        c = ek.pred_count[s, a, j]
        if c > 0.0:
            ek.count[s, a, j] -= c
            ek.reward_sum[s, a, j] -= ek.pred_reward_sum[s, a, j]
            ek.pred_count[s, a, j] = 0.0
            ek.pred_reward_sum[s, a, j] = 0.0
    recount(ek, s, a)


@inline_kernel
def clear_predicted(ek, s, a):
    """Forget which part of the model of (s, a) predictions put there (the counts stay)."""
    for j in range(ek.n_succ[s, a]):
        ek.pred_count[s, a, j] = 0.0
        ek.pred_reward_sum[s, a, j] = 0.0


@inline_kernel
def model_forget(ek, s, a):
    """Drop what the model holds for (s, a) (its successors stay listed, with weight 0, as the
    latest model leaves them): the confident predicate's retraction of predicted transitions
    at the first real try of (s, a)."""
    for j in range(ek.n_succ[s, a]):
        ek.count[s, a, j] = 0.0
        ek.reward_sum[s, a, j] = 0.0
    ek.total[s, a] = 0.0
    clear_predicted(ek, s, a)


@inline_kernel
def backup(env, ek, s, a, gamma):
    """Eq. 4 for one pair that has been tried (ek.total[s, a] > 0); successors the latest
    model has let go (count 0) weigh nothing."""
    q = 0.0
    for k in range(ek.n_succ[s, a]):
        c = ek.count[s, a, k]
        if c > 0.0:
            q += c * (ek.reward_sum[s, a, k] / c
                      + gamma * state_value(ek.Q, env.terminal, ek.succ[s, a, k]))
    ek.Q[s, a] = q / ek.total[s, a]


@kernel
def prioritized_sweep(env, ek, s, gamma, max_backups, theta, weight, cap_values=False):
    """Sweep from s (see module docstring), or with s < 0 go on with the queue as it stands;
    returns the number of state backups done. ``cap_values``: max_backups counts the Q values
    backed up, so the sweep stops within a state once it has backed up that many."""
    n_actions = ek.Q.shape[1]
    if s >= 0:
        queue_raise(ek, s, np.inf)
    n_backups = 0
    spent = 0  # in the cap's unit: popped states, or Q values
    while spent < max_backups and ek.size[0] > 0:
        u = queue_pop(ek)
        v_old = state_value(ek.Q, env.terminal, u)
        for b in range(n_actions):
            if ek.total[u, b] > 0.0 and spent < max_backups:
                backup(env, ek, u, b, gamma)
                spent += cap_values
        spent += not cap_values
        n_backups += 1
        dv = abs(state_value(ek.Q, env.terminal, u) - v_old)
        if dv <= theta:
            continue
        for i in range(ek.n_preds[u]):
            p = ek.preds[u, i] // n_actions
            b = ek.preds[u, i] % n_actions
            k = 0
            while ek.succ[p, b, k] != u:
                k += 1
            w = ek.count[p, b, k]
            if weight == WEIGHT_PROBABILITY:
                w /= ek.total[p, b]
            if dv * w > theta:
                queue_raise(ek, p, dv * w)
    return n_backups


@inline_kernel
def update(env, ek, p, s, a, s2, r, real, a2):
    """The transition enters the model (counts, or the latest transition alone) as if it had
    happened (Section II); a real one then starts a prioritized sweep, and so does a predicted
    one with ``p.predicted_sweep`` (the same update, as the authors' code does), else it backs
    up Q[s, a] alone. Returns the state backups done.

    Predicted counts (ek.pred_count): with ``p.predicted_once`` a predicted transition first
    takes out the ones before it, so the model holds one predicted count per (s, a), not one
    per visit; with ``p.retract_predicted`` a real try of (s, a) takes them all out, so real
    experience alone stays (t_e = 1: predictions stop at the first real try, the one that
    retracts them). The latest model keeps no count of an earlier transition, predicted or
    not."""
    keep = p.predicted_once or p.retract_predicted
    if p.matched_backups > 0.0 and real:
        list_state(ek, s)
    if keep and p.model_latest:  # the latest model drops every count, the predicted ones too
        clear_predicted(ek, s, a)
    elif (p.predicted_once and not real) or (p.retract_predicted and real):
        retract_predicted(ek, s, a)
    k = model_add(ek, s, a, s2, r, p.model_latest)
    if keep and not real:
        ek.pred_count[s, a, k] += 1.0
        ek.pred_reward_sum[s, a, k] += r
    n = refresh(env, ek, p, s, a, real or p.predicted_sweep)
    if p.matched_backups > 0.0 and real:
        n += spend_matched(env, ek, p, n)
    return n


@inline_kernel
def refresh(env, ek, p, s, a, sweep):
    """Q after the model of (s, a) changed: a prioritized sweep from s, or Q[s, a] alone
    backed up; returns the state backups done."""
    if sweep:
        return prioritized_sweep(env, ek, s, p.gamma, p.max_backups, p.theta, p.ps_weight,
                                 p.cap_values)
    backup(env, ek, s, a, p.gamma)
    return 0


@inline_kernel
def list_state(ek, s):
    """The compute-matched control: s among the states with a tried action, if it is new."""
    for b in range(ek.n_succ.shape[1]):
        if ek.n_succ[s, b] > 0:
            return
    ek.mb_states[ek.mb_n_states[0]] = s
    ek.mb_n_states[0] += 1


@inline_kernel
def spend_matched(env, ek, p, spent):
    """The compute-matched control after a real step whose sweep did ``spent`` backups: its
    account gains ``p.matched_backups`` less that, and it spends each whole backup left, one
    at a time: the state on top of its queue while the queue holds one, else a state drawn
    uniformly among those with a tried action (one ``np.random.random()`` a draw), backed up
    as a sweep backs up (its predecessors queued when its value moved by more than theta).
    So over a run it does at least matched_backups backups a step on average, at a constant
    rate (an earlier sweep that spent more is paid back first). Returns the backups done."""
    ek.mb_credit[0] += p.matched_backups - spent
    extra = 0
    while ek.mb_credit[0] >= 1.0:
        if ek.size[0] == 0:
            u = ek.mb_states[int(np.random.random() * ek.mb_n_states[0])]
            queue_raise(ek, u, np.inf)
        extra += prioritized_sweep(env, ek, -1, p.gamma, 1, p.theta, p.ps_weight)
        ek.mb_credit[0] -= 1.0
    return extra


@inline_kernel
def prior(env, ek, p, s, a, states, rewards, counts, n, s_hat, r_hat):
    """Prediction as a prior (method.prediction.prior=pseudo_counts): the predicted outcome
    distribution, outcome k (state states[k], mean reward rewards[k]) seen counts[k] of
    sum(counts) times, enters the model of (s, a) as pseudo-counts of total strength kappa
    (p.prior_kappa), kappa counts[k] / sum(counts) each, in place of the prior set before; the
    latest model drops everything else first, as it does for a transition. Eq. 4 then reads
    it as it reads counts, so with kappa < 1 the first real transition (count 1) outweighs the
    whole prior. Updated as a predicted transition is (a sweep, or Q[s, a] alone), returns the
    state backups done. (s_hat, r_hat), the point prediction, is Q-learning's."""
    if p.model_latest:
        model_forget(ek, s, a)
    else:
        retract_predicted(ek, s, a)
    counted = 0.0
    for k in range(n):
        counted += counts[k]
    for k in range(n):
        w = p.prior_kappa * counts[k] / counted
        part = w * rewards[k]
        j = model_add_weight(ek, s, a, states[k], w, part, False)
        ek.pred_count[s, a, j] += w
        ek.pred_reward_sum[s, a, j] += part
    return refresh(env, ek, p, s, a, p.predicted_sweep)


@inline_kernel
def forget(ek, s, a):
    model_forget(ek, s, a)
