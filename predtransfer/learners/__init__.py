"""The environment-centric learners L_e, and the agent-centric predictors L_a.

Learners: q_learning.py (eq. 2), model_based.py (eq. 4 with prioritized sweeping) and
dyna_q.py (Q-learning planning on its own model: the compute-matched control). Each learner
module declares its face, which the rest of the package reads from LEARNERS:

- ``NAME`` (its name in configs: ``figure.learners``), ``ID`` (the compile-time constant the
  kernels are built for), ``TITLE`` and ``SHORT`` (figure and table labels);
- ``Config``: the keys of its block ``learner.NAME`` (a schema dataclass), or None;
- ``PARAMS``: the fields of Algorithm 1's Params that it alone reads (a run of another learner
  holds them neutral, so they do not enter its id), and ``params(cfg)``: their values;
- ``KNOWLEDGE``: its fields of the environment-centric knowledge beyond Q, T_e and visits, and
  ``knowledge(n_states, n_actions, capacities, used)``: their arrays (empty unless used);
- ``COMPUTE_MATCHED``: (the learner, its Params overrides) that runs no transfer with the
  work a step its transfer by prediction spends (the method ``compute_matched``), or None; a
  learner whose PARAMS has ``matched_backups`` gets that budget measured on pilot runs of
  its transfer by prediction before the scored runs (run/conditions.py: pilot);
- ``COMPUTE``: the kind of work (a key of ``work``'s) a compute-matched control must match,
  and ``work(updates, predictions, returned)``: its work a step, {value_updates, backups,
  model_updates}, from a run's counters (L_e's updates, the predictions among them, and what
  its update returned), arrays or numbers;
- the kernels ``update(env, ek, p, s, a, s2, r, real) -> backups`` (L_e updated with one
  transition, real or predicted), ``forget(ek, s, a)`` (what predicted transitions put
  into its knowledge of (s, a) dropped: the confident predicate's retraction) and
  ``prior(env, ek, p, s, a, states, rewards, counts, n, s_hat, r_hat) -> backups`` (the
  prediction as a prior: the outcome distribution ``states[:n]``, ``rewards[:n]`` seen
  ``counts[:n]`` times, and its point prediction; method.prediction.prior=pseudo_counts).

A new learner is a module here, its line in LEARNERS and its branch in the three dispatchers
below, and its block in conf/learner/tabular.yaml. In a kernel the learner is a constant of
the kernel (a literal type), and the dispatchers compile to its own update alone: no other
learner's code is typed or inlined into the kernel (tests/integration/test_kernels.py checks
it). Inlined, every learner's code would be copied into every kernel and pruned only after,
which doubled a figure's compile time; a kernel handed the learner's function instead could
not be cached on disk (numba keys a closure by a pickle of what it captures, and a compiled
function pickles differently in each process).

Predictors: predictor.py (the tabular predictors) and mlp.py (the network domain's
feed-forward network).
"""
from numba.core import types
from numba.extending import overload

from . import dyna_q, model_based, q_learning

# A learner module's face (the module docstring), each member with the test it passes and
# what it must be: checked when this package loads, so a learner missing one stops every
# command at once with one line naming it.
FACE = {
    "NAME": (lambda v: isinstance(v, str), "a str"),
    "ID": (lambda v: type(v) is int, "an int"),
    "TITLE": (lambda v: isinstance(v, str), "a str"),
    "SHORT": (lambda v: isinstance(v, str), "a str"),
    "Config": (lambda v: v is None or isinstance(v, type), "a dataclass or None"),
    "PARAMS": (lambda v: isinstance(v, tuple), "a tuple"),
    "params": (callable, "a function"),
    "KNOWLEDGE": (lambda v: isinstance(v, tuple), "a tuple"),
    "knowledge": (callable, "a function"),
    "COMPUTE_MATCHED": (lambda v: v is None or isinstance(v, tuple), "a tuple or None"),
    "COMPUTE": (lambda v: isinstance(v, str), "a str"),
    "work": (callable, "a function"),
    "update": (callable, "a kernel"),
    "forget": (callable, "a kernel"),
    "prior": (callable, "a kernel"),
}


def check_face(module) -> None:
    """TypeError, one line naming every member of FACE the learner module lacks or has of
    the wrong kind."""
    wrong = [f"{name} (must be {what})" for name, (passes, what) in FACE.items()
             if not hasattr(module, name) or not passes(getattr(module, name))]
    if wrong:
        raise TypeError(f"learner module {module.__name__}: {'; '.join(wrong)} "
                        "(see predtransfer/learners/__init__.py)")


for _module in (q_learning, model_based, dyna_q):
    check_face(_module)
LEARNERS = {m.NAME: m for m in (q_learning, model_based, dyna_q)}
if len({m.ID for m in LEARNERS.values()}) != len(LEARNERS):
    raise TypeError("learner modules share an ID: each is its kernels' constant")
_BY_ID = {m.ID: m for m in LEARNERS.values()}
_Q_LEARNING, _DYNA_Q = q_learning.ID, dyna_q.ID

# method.prediction.predictor: gamma = 0 Q-learners (the paper) | per-pair sample means (the
# authors' code) | the feed-forward network (the network domain)
PREDICTORS = ("q_gamma0", "sample_mean", "mlp")
# method.prediction.prior: a prediction is a transition (the paper) | its outcome distribution
# is a prior until the first real try (each learner's ``prior``)
PRIORS = ("none", "pseudo_counts")


def update(env, ek, p, learner, s, a, s2, r, real):
    """The learner's update with <s, a, s2, r>; returns the state backups it did."""
    return _BY_ID[learner].update(env, ek, p, s, a, s2, r, real)


def forget(ek, learner, s, a):
    """The learner drops what predicted transitions put into its knowledge of (s, a)."""
    _BY_ID[learner].forget(ek, s, a)


def prior(env, ek, p, learner, s, a, states, rewards, counts, n, s_hat, r_hat):
    """The learner takes the prediction of (s, a) as a prior; returns the state backups."""
    return _BY_ID[learner].prior(env, ek, p, s, a, states, rewards, counts, n, s_hat, r_hat)


# The learner a constant: its own update. Known only at run time (a part of Algorithm 1
# called directly, as tests do): a branch over every learner.

@overload(update, inline="always", prefer_literal=True)
def _update(env, ek, p, learner, s, a, s2, r, real):
    if isinstance(learner, types.IntegerLiteral):
        own = _BY_ID[learner.literal_value].update

        def impl(env, ek, p, learner, s, a, s2, r, real):
            return own(env, ek, p, s, a, s2, r, real)
        return impl

    def branched(env, ek, p, learner, s, a, s2, r, real):
        if learner == _Q_LEARNING:
            return q_learning.update(env, ek, p, s, a, s2, r, real)
        if learner == _DYNA_Q:
            return dyna_q.update(env, ek, p, s, a, s2, r, real)
        return model_based.update(env, ek, p, s, a, s2, r, real)
    return branched


@overload(forget, inline="always", prefer_literal=True)
def _forget(ek, learner, s, a):
    if isinstance(learner, types.IntegerLiteral):
        own = _BY_ID[learner.literal_value].forget

        def impl(ek, learner, s, a):
            own(ek, s, a)
        return impl

    def branched(ek, learner, s, a):
        if learner == _Q_LEARNING:
            q_learning.forget(ek, s, a)
        elif learner == _DYNA_Q:
            dyna_q.forget(ek, s, a)
        else:
            model_based.forget(ek, s, a)
    return branched


@overload(prior, inline="always", prefer_literal=True)
def _prior(env, ek, p, learner, s, a, states, rewards, counts, n, s_hat, r_hat):
    if isinstance(learner, types.IntegerLiteral):
        own = _BY_ID[learner.literal_value].prior

        def impl(env, ek, p, learner, s, a, states, rewards, counts, n, s_hat, r_hat):
            return own(env, ek, p, s, a, states, rewards, counts, n, s_hat, r_hat)
        return impl

    def branched(env, ek, p, learner, s, a, states, rewards, counts, n, s_hat, r_hat):
        if learner == _Q_LEARNING:
            return q_learning.prior(env, ek, p, s, a, states, rewards, counts, n, s_hat, r_hat)
        if learner == _DYNA_Q:
            return dyna_q.prior(env, ek, p, s, a, states, rewards, counts, n, s_hat, r_hat)
        return model_based.prior(env, ek, p, s, a, states, rewards, counts, n, s_hat, r_hat)
    return branched


def knowledge(learner: int, n_states: int, n_actions: int, capacities: dict) -> dict:
    """Every learner's knowledge arrays, full-size for ``learner`` and empty for the rest
    (the kernels take one type of knowledge whatever the learner)."""
    arrays = {}
    for m in sorted(LEARNERS.values(), key=lambda m: m.ID == learner):  # the used one last
        arrays.update(m.knowledge(n_states, n_actions, capacities, m.ID == learner))
    return arrays


KNOWLEDGE = tuple(dict.fromkeys(f for m in LEARNERS.values() for f in m.KNOWLEDGE))
WORK = ("value_updates", "backups", "model_updates")  # each learner's work(), a step


def running(learner: str, method: str) -> str:
    """The learner that runs a condition: its own, but the compute-matched control's."""
    return LEARNERS[learner].COMPUTE_MATCHED[0] if method == "compute_matched" else learner


def work_per_step(summary):
    """A runs' summary (a DataFrame with learner, method, updates_per_step,
    predictions_per_step and backups_per_step) with each run's work a step added, as the
    learner that ran it counts it (WORK's columns, ``<kind>_per_step``)."""
    out = summary.copy()
    for kind in WORK:
        out[f"{kind}_per_step"] = float("nan")
    for (learner, method), rows in summary.groupby(["learner", "method"], sort=False):
        work = LEARNERS[running(learner, method)].work(
            rows.updates_per_step.astype(float), rows.predictions_per_step.astype(float),
            rows.backups_per_step.astype(float))
        for kind in WORK:
            out.loc[rows.index, f"{kind}_per_step"] = work[kind]
    return out
PARAMS = tuple(dict.fromkeys(f for m in LEARNERS.values() for f in m.PARAMS))
