"""The environment-centric learners L_e, and the agent-centric predictors L_a.

Learners: q_learning.py (eq. 2), model_based.py (eq. 4 with prioritized sweeping), sarsa.py
(on-policy: its update is given the next action), expected_sarsa.py, and the compute-matched
controls dyna_q.py, dyna_sarsa.py and dyna_expected_sarsa.py (each planning on its own model
with its learner's update). Each learner module declares its face (FACE below, checked when
this package loads), which the rest of the package reads from LEARNERS:

- ``NAME`` (its name in configs: ``figure.learners``), ``ID`` (the compile-time constant the
  kernels are built for), ``TITLE`` and ``SHORT`` (figure and table labels);
- ``Config``: the keys of its block ``learner.NAME`` (a schema dataclass), or None;
- ``PARAMS``: the fields of Algorithm 1's Params that it alone reads (a run of another learner
  holds them neutral, so they do not enter its id), and ``params(cfg)``: their values;
- ``KNOWLEDGE``: its fields of the environment-centric knowledge beyond Q, T_e and visits, and
  ``knowledge(n_states, n_actions, capacities, used)``: their arrays (empty unless used);
- ``COMPUTE_MATCHED``: (the learner, its Params overrides) that runs no transfer with the
  work a step its transfer by prediction spends (the method ``compute_matched``), or None (it
  is a control itself: a figure runs no compute_matched condition of it); a learner whose
  PARAMS has ``matched_backups`` gets that budget measured on pilot runs of its transfer by
  prediction before the scored runs (run/conditions.py: pilot);
- ``COMPUTE``: the kind of work (a key of ``work``'s) a compute-matched control must match,
  and ``work(updates, predictions, returned)``: its work a step, {value_updates, backups,
  model_updates}, from a run's counters (L_e's updates, the predictions among them, and what
  its update returned), arrays or numbers;
- ``ON_POLICY``: True if its update of a real transition reads the next action a2, which
  Algorithm 1 then gives it (core/algorithm.py: the update waits until a2 is chosen);
- the kernels ``update(env, ek, p, s, a, s2, r, real, a2) -> backups`` (L_e updated with one
  transition, real or predicted; a2 the action taken next in s2, or -1 where there is none to
  give: a predicted transition, a real one of a learner that is not ON_POLICY, into a
  terminal state, or of an episode cut short), ``forget(ek, s, a)`` (what
  predicted transitions put into its knowledge of (s, a) dropped: the confident predicate's
  retraction) and ``prior(env, ek, p, s, a, states, rewards, counts, n, s_hat, r_hat) ->
  backups`` (the prediction as a prior: the outcome distribution ``states[:n]``,
  ``rewards[:n]`` seen ``counts[:n]`` times, and its point prediction;
  method.prediction.prior=pseudo_counts).

A new learner is a module here and its line in _MODULES (and its block in
conf/learner/tabular.yaml if it has a Config): the dispatchers below and the tests'
per-learner cases are built from LEARNERS. In a kernel the learner is a constant of the
kernel (a literal type), and the dispatchers compile to its own update alone: no other
learner's code is typed or inlined into the kernel (tests/integration/test_kernels.py checks
it); a part of Algorithm 1 called directly with a learner (as tests do) is compiled for that
learner as a constant (numba.literally). Inlined, every learner's code would be copied into
every kernel and pruned only after, which doubled a figure's compile time; a kernel handed
the learner's function instead could not be cached on disk (numba keys a closure by a pickle of what it captures, and a compiled
function pickles differently in each process).

Predictors: predictor.py (the tabular predictors) and mlp.py (the network domain's
feed-forward network).
"""
from numba import literally
from numba.core import types
from numba.extending import overload

from . import (dyna_expected_sarsa, dyna_q, dyna_sarsa, expected_sarsa, model_based,
               q_learning, sarsa)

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
    "ON_POLICY": (lambda v: type(v) is bool, "a bool"),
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


_MODULES = (q_learning, model_based, dyna_q, sarsa, expected_sarsa, dyna_sarsa,
            dyna_expected_sarsa)
for _module in _MODULES:
    check_face(_module)
LEARNERS = {m.NAME: m for m in _MODULES}
if sorted(m.ID for m in _MODULES) != list(range(len(_MODULES))):
    raise TypeError("learner modules' IDs must be 0, 1, ...: each is its kernels' constant")
_BY_ID = {m.ID: m for m in _MODULES}

# method.prediction.predictor: gamma = 0 Q-learners (the paper) | per-pair sample means (the
# authors' code) | the feed-forward network (the network domain)
PREDICTORS = ("q_gamma0", "sample_mean", "mlp")
# method.prediction.prior: a prediction is a transition (the paper) | its outcome distribution
# is a prior until the first real try (each learner's ``prior``)
PRIORS = ("none", "pseudo_counts")


def update(env, ek, p, learner, s, a, s2, r, real, a2):
    """The learner's update with <s, a, s2, r> (a2: the next action, or -1); returns the state
    backups it did."""
    return _BY_ID[learner].update(env, ek, p, s, a, s2, r, real, a2)


def forget(ek, learner, s, a):
    """The learner drops what predicted transitions put into its knowledge of (s, a)."""
    _BY_ID[learner].forget(ek, s, a)


def prior(env, ek, p, learner, s, a, states, rewards, counts, n, s_hat, r_hat):
    """The learner takes the prediction of (s, a) as a prior; returns the state backups."""
    return _BY_ID[learner].prior(env, ek, p, s, a, states, rewards, counts, n, s_hat, r_hat)


def on_policy(learner):
    """Whether the learner's real update reads the next action (its ON_POLICY)."""
    return _BY_ID[learner].ON_POLICY


@overload(update, inline="always", prefer_literal=True)
def _update(env, ek, p, learner, s, a, s2, r, real, a2):
    if isinstance(learner, types.IntegerLiteral):
        own = _BY_ID[learner.literal_value].update

        def impl(env, ek, p, learner, s, a, s2, r, real, a2):
            return own(env, ek, p, s, a, s2, r, real, a2)
        return impl
    return lambda env, ek, p, learner, s, a, s2, r, real, a2: literally(learner)


@overload(forget, inline="always", prefer_literal=True)
def _forget(ek, learner, s, a):
    if isinstance(learner, types.IntegerLiteral):
        own = _BY_ID[learner.literal_value].forget

        def impl(ek, learner, s, a):
            own(ek, s, a)
        return impl
    return lambda ek, learner, s, a: literally(learner)


@overload(prior, inline="always", prefer_literal=True)
def _prior(env, ek, p, learner, s, a, states, rewards, counts, n, s_hat, r_hat):
    if isinstance(learner, types.IntegerLiteral):
        own = _BY_ID[learner.literal_value].prior

        def impl(env, ek, p, learner, s, a, states, rewards, counts, n, s_hat, r_hat):
            return own(env, ek, p, s, a, states, rewards, counts, n, s_hat, r_hat)
        return impl
    return (lambda env, ek, p, learner, s, a, states, rewards, counts, n, s_hat, r_hat:
            literally(learner))


@overload(on_policy, inline="always", prefer_literal=True)
def _on_policy(learner):
    if isinstance(learner, types.IntegerLiteral):
        own = _BY_ID[learner.literal_value].ON_POLICY
        return lambda learner: own
    return lambda learner: literally(learner)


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
