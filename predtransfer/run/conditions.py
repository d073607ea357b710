"""From a composed, validated config to conditions: a figure expanded into conditions, run ids.

A condition is (figure, method, learner, variant) with all parameters resolved; a run is a
condition and a seed index. Conditions are plain dicts, so they pickle into joblib workers.
"""
import hashlib
import json
import math

from omegaconf import OmegaConf

from .. import envs
from ..core import algorithm as alg
from ..core.methods import METHODS
from ..core.predicates import KNOWNNESS, PREDICATES
from ..learners import LEARNERS

# Methods a figure may name: the four of the paper, Fig. 6's perfect-but-noisy predictor,
# prediction whose agent-centric sensing errs in training (the confident predicate study), and
# two controls: prediction learned from scratch in the test task (no training task: how much of
# prediction's gain is transfer rather than the predictor's generalisation within the task),
# and no transfer given the value updates a step that prediction may spend (compute_matched:
# how much of the gain is the knowledge rather than the extra computation).
CONTROLS = ("prediction_scratch", "compute_matched")
FIGURE_METHODS = ("no_transfer", "shared_features", "abstract_policy", "prediction",
                  "noisy_prediction", "sensing_prediction", *CONTROLS)


def figure_methods(cfg) -> list:
    """The methods a figure runs: figure.methods, then figure.controls not among them."""
    return [*cfg.figure.methods, *(c for c in cfg.figure.controls if c not in cfg.figure.methods)]


def train_steps_of(method: str, train_steps: int) -> int:
    """A condition's steps in the training task: none for prediction from scratch (its
    predictor learns in the test task alone) and for the compute-matched control (no transfer
    reads nothing its training left: its test has seeds of its own), nor for no transfer
    (its test reads no agent-centric knowledge, so a training task would change nothing it
    stores but its run time), else run.train_steps."""
    return 0 if method in CONTROLS or method == "no_transfer" else train_steps


PREDICTION_METHODS = ("prediction", "noisy_prediction", "prediction_scratch",
                      "sensing_prediction")
# Part of every run's hash: bump it when what a stored run holds changes meaning (a metric's
# definition, the curve format), so older stored runs are recomputed, not reused.
RESULTS_VERSION = 5
# A method's own version, hashed into its runs and its trained agents when it is not 0: bumped
# when a change moves that method's numbers alone (CHANGELOG.md says which and why).
METHOD_RESULTS_VERSION = {"abstract_policy": 1}


# ------------------------------------------------------------------------------ conditions
class _Plain(dict):
    """A config read as plain data, its keys as attributes: an OmegaConf attribute read costs
    about 50 us, and a figure's conditions read some 80 each (70 ms for Fig. 6's 14, per
    figure run, in the process that waits for the runs)."""

    def __getattr__(self, key):
        try:
            value = self[key]
        except KeyError:
            raise AttributeError(key) from None
        return _Plain(value) if isinstance(value, dict) else value


def conditions(cfg) -> list:
    """Every condition of the figure: learner x method x that method's variants, each under
    its own values (per_method) where it has them."""
    base = _Plain(OmegaConf.to_container(cfg, resolve=True))
    out = []
    for learner in base.figure.learners:
        for method in figure_methods(base):
            if method == "compute_matched" and LEARNERS[learner].COMPUTE_MATCHED is None:
                continue  # the learner is a control itself
            own = _plain_config(cfg, base, learner, method)
            # the control's budget is what transfer by prediction spends as it is scored
            pilot_cfg = _plain_config(cfg, base, learner, "prediction")
            for variant, params in _method_variants(own, method, learner):
                out.append(_condition(own, method, learner, variant, params, pilot_cfg))
    return out


# per_method: learner -> method -> overrides of learner.* and method.* keys that hold for that
# learner's condition of that method alone (the tuned variant: each method's own alpha,
# epsilon, initial Q). Other keys (env, run, figure) shape every condition of a figure alike:
# a comparison is paired by seed over one task and one run length.
PER_METHOD_KEYS = ("learner.", "method.")


def _plain_config(cfg, base, learner, method):
    """method_config as plain data (``base``, the figure's, where it has no values of its own)."""
    own = method_config(cfg, learner, method)
    return base if own is cfg else _Plain(OmegaConf.to_container(own, resolve=True))


def method_config(cfg, learner: str, method: str):
    """The config a (learner, method) condition runs under: ``cfg`` with its per_method
    overrides applied (``cfg`` itself where it has none)."""
    overrides = (cfg.get("per_method") or {}).get(learner, {}).get(method)
    if not overrides:
        return cfg
    return OmegaConf.merge(cfg, OmegaConf.from_dotlist(list(overrides)))


def error_rate_label(p: float) -> str:
    """The variant label of a Fig. 6 error rate: 0.05 -> 'p=5%'."""
    return f"p={100 * p:g}%"


def error_rate_of(label: str) -> float:
    """The error rate, in percent, of a label made by error_rate_label: 'p=5%' -> 5.0."""
    return float(label[len("p="):-len("%")])


def tau_label(tau) -> str:
    return f"tau={int(tau) if float(tau).is_integer() else tau}"


# Abstract policy's tau is picked on tuning runs, never on the runs that are scored: each tau
# again on seeds of their own (tuning_seeds), spawned from the root seed + TUNING_ROOT
# (streams independent of every scored seed's); their variant is the tau's label after
# TUNING. analysis/labels.best_variants picks by them and shows the scored runs.
TUNING, TUNING_ROOT = "tuning ", 1
# A compute-matched control whose budget is measured (learners/: COMPUTE_MATCHED): its pilot,
# transfer by prediction on seeds of their own, spawned from the root seed + PILOT_ROOT,
# run before the control (runner.matched_budget) and never scored or shown (it is in no
# manifest).
PILOT_ROOT = 2


def tuning_seeds(share: float, seeds: int) -> int:
    """The tuning seeds of each tau: method.abstract_policy.tuning_share of run.seeds, rounded
    up (0.5 of 20: 10; of 2: 1)."""
    return math.ceil(share * seeds - 1e-9)


def _method_variants(cfg, method, learner):
    """(variant label, Params overrides) for each variant of a method."""
    me = cfg.method
    if method == "abstract_policy":  # each tau, and each again on the tuning seeds
        ap = me.abstract_policy
        taus = [(tau_label(tau), {"tau": float(tau), "q_init": float(ap.q_init)})
                for tau in ap.taus]
        tuning = tuning_seeds(ap.tuning_share, cfg.run.seeds)
        return taus + [(TUNING + label, {**kw, "seeds": tuning,
                                         "root_seed": int(cfg.run.root_seed) + TUNING_ROOT})
                       for label, kw in taus if tuning > 0]
    if method == "noisy_prediction":
        return [(error_rate_label(p), {"oracle": True, "error_rate": float(p)})
                for p in me.noisy_prediction.error_rates]
    if method == "sensing_prediction":
        return [(error_rate_label(p), {"sensing_error": float(p)})
                for p in me.sensing_prediction.error_rates]
    if method in ("prediction", "prediction_scratch"):  # a figure may compare predicates
        return [(name, {"predicate": PREDICATES[name]})
                for name in cfg.figure.predicates or [me.prediction.predicate]]
    return [("", {})]


# The Params that only some runs read: the rest are set to NEUTRAL (of the same type), so a
# run's id hashes only what shapes it, and a study that changes, say, the predicate reruns the
# prediction runs alone (no transfer's runs keep their id).
PREDICTION_ONLY = ("predicate", "t_a", "t_e", "predictor_alpha", "sample_mean",
                   "predictor_kind", "mlp_retrain_every", "mlp_epochs", "mlp_rate",
                   "predicted_sweep", "conf_delta", "val_epsilon", "knownness", "n_known",
                   "sensing_error",
                   "quiet_from_agent", "count_arrivals", "round_position",
                   "predicted_once", "retract_predicted", "prior", "prior_kappa")
ORACLE_ONLY = ("error_rate", "error_low", "error_high", "error_r_low", "error_r_high")
SHARED_FEATURES_ONLY = ("sf_alpha", "sf_gamma", "sf_visits", "sf_on_arrival")
NEUTRAL = {bool: False, int: 0, float: 0.0}
# Params added after results were stored: left out of a run's hash while neutral, so the runs
# that never read them keep their ids.
ADDED_LATER = ("conf_delta", "val_epsilon", "sensing_error", "planning_steps",
               "quiet_from_agent", "count_arrivals", "round_position", "matched_backups",
               "predicted_once", "retract_predicted", "prior", "prior_kappa", "knownness",
               "n_known", "sf_on_arrival", "cap_values")


def hashed_params(params: dict) -> dict:
    return {k: v for k, v in params.items()
            if k not in ADDED_LATER or v != NEUTRAL[type(v)]}


def shaping_params(params: dict) -> dict:
    """``params`` with every value its run never reads set to NEUTRAL."""
    unread = set()
    if params["method"] != METHODS["prediction"]:
        unread.update(PREDICTION_ONLY)
    if not params["oracle"] and params["sensing_error"] == 0.0:  # (sensing errors are drawn
        unread.update(ORACLE_ONLY)                                # as the oracle's errors are)
    for learner in LEARNERS.values():  # each learner's own, in another's runs
        if params["learner"] != learner.ID:
            unread.update(learner.PARAMS)
    if params["method"] != METHODS["shared_features"]:
        unread.update(SHARED_FEATURES_ONLY)
    if params["method"] != METHODS["abstract_policy"]:
        unread.add("tau")
    if not params["prior"]:
        unread.add("prior_kappa")
    if params["predicate"] != PREDICATES["confident"]:
        unread.update(("conf_delta", "val_epsilon", "knownness", "n_known"))
    elif params["knownness"] == KNOWNNESS["kwik"]:
        unread.add("val_epsilon")  # its validation is an exact test (core/predicates.py)
    else:
        unread.add("n_known")
    if params["predicate"] != PREDICATES["authors_code"]:  # how only that reading counts
        unread.update(("quiet_from_agent", "count_arrivals"))
    return {k: NEUTRAL[type(v)] if k in unread else v for k, v in params.items()}


def compute_matched(learner: str) -> tuple:
    """The compute-matched control of ``learner``'s transfer by prediction: (the learner that
    runs it, its Params overrides), no transfer under the budget its learner declares
    (learners/: COMPUTE_MATCHED)."""
    runs, overrides = LEARNERS[learner].COMPUTE_MATCHED
    return runs, dict(overrides)


def _condition(cfg, method, learner, variant, overrides, pilot_cfg=None) -> dict:
    lr, mb, me = cfg.learner, cfg.learner.model_based, cfg.method
    epsilon = lr.get(learner, {}).get("epsilon", lr.epsilon)  # the learner's own, if it has one
    if method in PREDICTION_METHODS and me.prediction.epsilon is not None:
        epsilon = me.prediction.epsilon  # the prediction agent's own (authors' code: greedy)
    prior = me.prediction.prior == "pseudo_counts"
    runs = learner  # the learner that runs the condition: its own, but for compute_matched
    pilot = None
    if method == "compute_matched":
        runs, matched = compute_matched(learner)
        overrides = {**overrides, **matched}
        if "matched_backups" in LEARNERS[runs].PARAMS:  # its budget measured: the pilot's
            predicate = (cfg.figure.predicates or [me.prediction.predicate])[0]
            pilot = _condition(pilot_cfg or cfg, "prediction", learner, predicate, {
                "predicate": PREDICATES[predicate], "seeds": int(mb.matched_pilot_seeds),
                "root_seed": int(cfg.run.root_seed) + PILOT_ROOT})
    params = dict(
        learner=LEARNERS[runs].ID,
        alpha=float(lr.alpha), gamma=float(lr.gamma),
        epsilon=float(epsilon),
        random_ties=bool(lr.random_ties),
        **{k: v for m in LEARNERS.values() for k, v in m.params(cfg).items()},
        method=METHODS["prediction" if method in PREDICTION_METHODS else
                       "no_transfer" if method == "compute_matched" else method],
        predicate=PREDICATES[me.prediction.predicate],
        t_a=int(me.prediction.t_a),
        # a prior stands until the first real try of <s, a> (method.prediction.prior)
        t_e=1 if prior else int(me.prediction.t_e[learner]),
        prior=prior,
        predictor_alpha=float(me.prediction.predictor_alpha),
        sample_mean=me.prediction.predictor == "sample_mean",
        quiet_from_agent=me.prediction.steps_counted == "agent",
        count_arrivals=me.prediction.visits_counted == "arrivals",
        round_position=me.prediction.rounding == "position",
        predictor_kind=alg.PREDICT_MLP if me.prediction.predictor == "mlp" else alg.PREDICT_TABLE,
        mlp_retrain_every=int(me.prediction.mlp.retrain_every),
        mlp_epochs=int(me.prediction.mlp.epochs), mlp_rate=float(me.prediction.mlp.rate),
        oracle=False, error_rate=0.0,
        error_low=int(me.noisy_prediction.offsets[0]),
        error_high=int(me.noisy_prediction.offsets[1]),
        error_r_low=float(me.noisy_prediction.reward_low),
        error_r_high=float(me.noisy_prediction.reward_high),
        sf_alpha=float(me.shared_features.alpha), sf_gamma=float(me.shared_features.gamma),
        sf_visits=int(me.shared_features.visits),
        sf_on_arrival=me.shared_features.initialise == "arrival", tau=1.0,
        conf_delta=float(me.prediction.delta),
        val_epsilon=float(me.prediction.validation_epsilon[learner]),
        knownness=KNOWNNESS[me.prediction.knownness], n_known=int(me.prediction.n_known),
        sensing_error=0.0,  # the sensing_prediction method's variants set it
    )
    q_init = float(overrides.pop("q_init", lr.q_init))
    n_seeds = int(overrides.pop("seeds", cfg.run.seeds))
    root_seed = int(overrides.pop("root_seed", cfg.run.root_seed))
    params.update(overrides)
    params = shaping_params(params)
    domain = envs.load(cfg.env)
    train_name, test_name = domain.task_names(cfg.env)
    cond = {
        "figure": cfg.figure.name,
        "env_family": cfg.env.family,
        "env_domain": str(cfg.env.domain),  # the module that runs it (code: not hashed)
        # the training and test environments' names: their files, or what names them
        "train_map": train_name, "test_map": test_name,
        # the env config as the domain reads it, whole but for its family and module (plain
        # data)
        "env": {k: v for k, v in cfg.env.items() if k not in ("family", "domain")},
        "method": method, "learner": learner, "variant": variant,
        "config_variant": cfg.variant.name,
        "params": params, "q_init": q_init, "sf_q_init": float(me.shared_features.q_init),
        # the model-based learner's capacities (new_env_knowledge), in every condition's hash
        "max_successors": int(mb.max_successors), "max_predecessors": int(mb.max_predecessors),
        "mlp": {k: int(me.prediction.mlp[k]) for k in ("hidden", "history")},
        "train_steps": train_steps_of(method, int(cfg.run.train_steps)),
        "steps": int(cfg.run.steps),
        "root_seed": root_seed, "n_seeds": n_seeds,
        "curve_points": int(cfg.run.curve_points),
        "policy_checkpoints": int(cfg.run.policy_checkpoints),
        "policy_spacing": str(cfg.run.policy_spacing),
        "epsilon_optimal": float(cfg.run.epsilon_optimal),
    }
    if pilot is not None:
        cond["pilot"] = pilot
    # The hash covers everything that shapes a run's numbers, including the maps' contents,
    # so a changed value or an edited map never reuses stale results (a control's budget:
    # its pilot's condition and seeds).
    hashed = {k: v for k, v in cond.items() if k not in ("n_seeds", "env_domain", "pilot")}
    if pilot is not None:
        hashed["pilot"] = [pilot["config_hash"], pilot["n_seeds"]]
    hashed["env"] = hashed_env(cond)
    hashed["params"] = hashed_params(cond["params"])
    hashed["results_version"] = RESULTS_VERSION
    hashed["env_texts"] = domain.env_texts(cond)
    if METHOD_RESULTS_VERSION.get(method, 0):
        hashed["method_results_version"] = METHOD_RESULTS_VERSION[method]
    if envs.member(domain, "RESULTS_VERSION"):  # the family's own (envs/__init__.py)
        hashed["family_results_version"] = domain.RESULTS_VERSION
    cond["config_hash"] = hashlib.sha1(json.dumps(hashed, sort_keys=True).encode()).hexdigest()[:12]
    return cond


# Env keys the condition carries as its tasks' names (train_map, test_map: what the domain's
# task_names gives), hashed there and not again in the env block: a trained agent's name
# leaves the test task out, and every stored run keeps its id.
TASK_NAME_KEYS = ("train_map", "test_map")


def hashed_env(cond: dict) -> dict:
    """The env block as run ids and trained agents' names hash it: without TASK_NAME_KEYS."""
    return {k: v for k, v in cond["env"].items() if k not in TASK_NAME_KEYS}


def run_id(cond: dict, seed: int) -> str:
    return f"{cond['config_hash']}-s{seed:03d}"
