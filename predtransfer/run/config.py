"""The config's schema (Hydra structured configs), its one check, and composing configs.

The YAML files in conf/ hold every value, each with where it comes from; the dataclasses here
declare each key once: its type and, with schema.key, its help line and the values it takes.
Hydra checks every config file and command-line override against the types; ``validate``
checks the rest (bounds, choices, keys added with ``+``), the rules that tie keys together
(RULES), the results folder, and the environment family's own ``env`` block and files (its
domain's validate): one InputError line naming the key.

Studies (experiments/NAME.yaml) are the config group ``experiment``, files on Hydra's search
path (conf/experiment links to experiments/): ``experiment=NAME`` composes a study's config
(its ``study`` block, and what it sets of the rest), named by its file (name_study).

``compose`` and ``composing`` compose configs with Hydra's compose API and turn Hydra's and
OmegaConf's errors into one InputError line naming the key (``describe``).
"""
import contextlib
import functools
import itertools
import os
import re
from dataclasses import dataclass, field, make_dataclass
from pathlib import Path
from typing import Any, Dict, List, Optional

from hydra import compose as hydra_compose
from hydra import initialize_config_dir
from hydra.core.config_store import ConfigStore
from hydra.core.global_hydra import GlobalHydra
from hydra.errors import HydraException
from omegaconf import DictConfig, OmegaConf
from omegaconf.errors import ConfigAttributeError, ConfigKeyError, OmegaConfBaseException

from .. import CONF_DIR, EXPERIMENTS_DIR, envs
from ..core.methods import PREDICTED_UPDATES
from ..core.metrics import CHECKPOINT_SPACINGS, CURVE_METRICS
from ..core.predicates import KNOWNNESS, PREDICATES
from ..errors import InputError
from ..learners import LEARNERS, PREDICTORS, PRIORS
from ..learners.model_based import PREDICTED_COUNTS
from ..schema import check, help_lines, key, need, unknown_key
from . import store
from .pool import BACKENDS, check as check_backend
from .runner import RUN_COUNTERS
from .conditions import CONTROLS, FIGURE_METHODS, PER_METHOD_KEYS, figure_methods, method_config

SCHEMA = "predtransfer_schema"
STUDY_KINDS = ("readings", "pairs", "targets", "tuning")  # one module each in predtransfer/studies/
SF_INITIALISE = ("departure", "arrival")     # method.shared_features.initialise
UNIT = {"lo": 0, "hi": 1}                        # a probability or a share
RATE = {"lo": 0, "hi": 1, "lo_open": True}       # a learning rate: (0, 1]


@dataclass
class RunConfig:
    seeds: int = key("seeds per condition", lo=1)
    root_seed: int = key("every run's random streams are spawned from it (SeedSequence)", lo=0)
    train_steps: int = key("steps in the training task (the robot: a cap on them)", lo=0)
    steps: int = key("steps in the test task", lo=1)
    jobs: int = key("workers (-1: all cores; on a cluster, run.address's: -1 all of them)",
                    lo=-1)
    backend: str = key("where the runs compute: loky (this machine), dask or ray (run/pool.py)",
                       choices=BACKENDS)
    address: Optional[str] = key("a cluster to run on: a Dask scheduler (tcp://host:8786) or a "
                                 "Ray address (auto, ray://host:10001); null: a local one",
                                 default=None)
    results_dir: str = key("where runs, figures and tables go (results/ is make figures')")
    curve_points: int = key("stored points per curve", lo=1)
    policy_checkpoints: int = key("exact evaluations of the greedy policy in a tabular test "
                                  "task (0: none)", lo=0)
    policy_spacing: str = key("the checkpoints evenly spaced, or geometrically from 1/4000 of "
                              "the run (dense where policies change)",
                              choices=CHECKPOINT_SPACINGS)
    epsilon_optimal: float = key("an epsilon-optimal policy's tolerance, as a share of the "
                                 "optimal over the random policy's reward per step", lo=0,
                                 hi=1, lo_open=True)
    bootstrap: int = key("bootstrap resamples of the figures' bands", lo=1)
    allow_large: bool = key("lift the limits on seeds, steps, map and network sizes (LIMITS)")
    min_seeds: int = key("the fewest seeds a study's verdict rests on (fewer: 'too few seeds')",
                         lo=2)
    recompute: bool = key("rerun runs already stored")
    objective: str = key("what a figure's run returns to a sweeper (Optuna): this summary "
                         "metric's mean over its runs (figure.methods=[ONE]: one method's)")
    reuse_from: List[str] = key("other results folders whose runs of this commit are copied")


@dataclass
class CommonLearnerConfig:
    alpha: float = key("Q-learning's rate, eq. 2", **RATE)
    gamma: float = key("the discount, every learner's", **UNIT)
    epsilon: float = key("Q-learning's exploration", **UNIT)
    q_init: float = key("the initial Q value")
    random_ties: bool = key("greedy ties broken at random (else to the first action)")


def _per_learner(name, typ, **bounds):
    """A dataclass of one key per learner (learners.LEARNERS): a value that depends on it."""
    return make_dataclass(name, [(n, typ, key(f"with {m.TITLE}", **bounds))
                                 for n, m in LEARNERS.items()])


# The learner block: the keys every learner reads, and each learner's own block (its Config).
LearnerConfig = make_dataclass(
    "LearnerConfig", [(n, m.Config, field(default_factory=m.Config))
                      for n, m in LEARNERS.items() if m.Config is not None],
    bases=(CommonLearnerConfig,))
PerLearnerCount = _per_learner("PerLearnerCount", int, lo=0)
PerLearnerShare = _per_learner("PerLearnerShare", float, **UNIT)


@dataclass
class MLPConfig:
    hidden: int = key("hidden units of the network's predictor", lo=1)
    history: int = key("transitions it is trained on (the most recent)", lo=1)
    retrain_every: int = key("steps between retrainings", lo=1)
    epochs: int = key("passes over the history per retraining", lo=1)
    rate: float = key("SGD step size", lo=0, lo_open=True)


@dataclass
class PredictionConfig:
    predicate: str = key("the knowledge transfer predicate's reading", choices=tuple(PREDICATES))
    delta: float = key("confident: the mode bound fails with probability at most delta",
                       lo=0, hi=1, lo_open=True)
    validation_epsilon: PerLearnerShare = field(default_factory=PerLearnerShare)
    knownness: str = key("confident: when a pair knows its mode (bound: the union bound | "
                         "kwik: n_known consistent outcomes, then an exact bound)",
                         choices=tuple(KNOWNNESS))
    n_known: int = key("confident, kwik: consistent outcomes after which a pair knows", lo=1)
    t_a: int = key("eq. 3's threshold on T_a[d, a]", lo=0)
    t_e: PerLearnerCount = field(default_factory=PerLearnerCount)
    predictor: str = key("the agent-centric predictor", choices=PREDICTORS)
    predictor_alpha: float = key("the gamma = 0 predictor's rate", **RATE)
    steps_counted: str = key("authors_code predicate: its first 10 steps counted from each "
                             "task's start or from the agent's creation", choices=("task", "agent"))
    visits_counted: str = key("authors_code predicate: a state's visits counted as departures "
                              "or as arrivals", choices=("departures", "arrivals"))
    rounding: str = key("a learned prediction: s + the rounded change, or s + change rounded",
                        choices=("change", "position"))
    predicted_update: str = key("model-based: what a predicted transition updates",
                                choices=PREDICTED_UPDATES)
    predicted_counts: str = key("model-based: a predicted transition counted at every visit "
                                "or once per (s, a)", choices=PREDICTED_COUNTS)
    retract: bool = key("model-based: a real try of (s, a) takes its predicted counts out "
                        "of the model")
    prior: str = key("none: a prediction is a transition | pseudo_counts: its outcome "
                     "distribution is a prior until the first real try", choices=PRIORS)
    kappa: float = key("pseudo_counts, model-based: the prior's total pseudo-count", lo=0,
                       lo_open=True)
    epsilon: Optional[float] = key("the prediction agent's exploration (null: the learner's)",
                                   **UNIT)
    mlp: MLPConfig = field(default_factory=MLPConfig)


@dataclass
class SharedFeaturesConfig:
    alpha: float = key("the agent-centric Q-learner's rate", **RATE)
    gamma: float = key("its discount", **UNIT)
    visits: int = key("Q_env[s, :] = Q_agent[d, :] on the first visits of s", lo=0)
    initialise: str = key("when a novel s gets the agent's values: departure (as the agent "
                          "acts in s, after the update into s read its initial Q) | arrival "
                          "(as it arrives, before that update)", choices=SF_INITIALISE)
    q_init: float = key("the agent-centric Q start")


@dataclass
class AbstractPolicyConfig:
    taus: List[float] = key("the decay lengths tried (the figures show the best on the "
                            "tuning seeds)", each={"lo": 0, "lo_open": True}, min_items=1)
    tuning_share: float = key("each tau's tuning runs, on seeds apart from the scored ones, "
                              "that pick the tau shown: their number as a share of run.seeds "
                              "(0: picked on the scored runs)", lo=0, hi=1)
    q_init: float = key("the learner's Q start under this method")


@dataclass
class NoisyPredictionConfig:
    error_rates: List[float] = key("Fig. 6's rates of random predictions", each=UNIT,
                                   min_items=1)
    offsets: List[int] = key("[lowest, highest] whole-cell offset of a random s'")
    reward_low: float = key("a random r ~ U(reward_low, reward_high)")
    reward_high: float = key("its upper end")


@dataclass
class SensingPredictionConfig:
    error_rates: List[float] = key("rates of random consequences recorded in training",
                                   each=UNIT, min_items=1)


@dataclass
class MethodConfig:
    prediction: PredictionConfig = field(default_factory=PredictionConfig)
    shared_features: SharedFeaturesConfig = field(default_factory=SharedFeaturesConfig)
    abstract_policy: AbstractPolicyConfig = field(default_factory=AbstractPolicyConfig)
    noisy_prediction: NoisyPredictionConfig = field(default_factory=NoisyPredictionConfig)
    sensing_prediction: SensingPredictionConfig = field(default_factory=SensingPredictionConfig)


@dataclass
class FigureConfig:
    name: str = key("the figure's name: its runs folder and its files")
    kind: str = key("what it draws", choices=("curves", "maps", "enclosures"))
    title: str = key("its title")
    methods: List[str] = key("the transfer methods compared", choices=FIGURE_METHODS)
    controls: List[str] = key("transfer by prediction's controls, run beside the methods "
                              "(figure.controls=[] leaves them out; a learner that is itself "
                              "a control, Dyna-Q, has no compute_matched)", choices=CONTROLS,
                              default_factory=list)
    learners: List[str] = key("the environment-centric learners", choices=tuple(LEARNERS))
    predicates: Optional[List[str]] = key("readings of the predicate compared (null: "
                                          "method.prediction.predicate's)",
                                          choices=tuple(PREDICATES), default=None)
    maps: List[str] = key("the maps a maps figure draws", default_factory=list)
    x_label: str = key("the curves' x axis", default="steps in the test environment")
    x_per_step: float = key("x units per step (the robot: seconds)", lo=0, lo_open=True,
                            default=1.0)


@dataclass
class VariantConfig:
    name: str = key("paper | authors_code | tuned: whose reading of the open choices (tuned: "
                    "the paper's, each method under its own tuned values)")


@dataclass
class StudyConfig:
    """A study of experiments/ (its kind's module in predtransfer/studies/ says what each key
    means for it)."""
    name: str = key("the study's name (its file's)")
    kind: str = key("what it compares", choices=STUDY_KINDS)
    question: str = key("its question, one sentence")
    overrides: List[str] = key("overrides every run of it shares", default_factory=list)
    figures: Optional[List[str]] = key("readings: the paper figures it checks", default=None)
    figure: Optional[str] = key("pairs: the figure run on every pair", default=None)
    readings: Optional[Dict[str, List[str]]] = key("name -> the overrides of each reading "
                                                   "(targets: beside the predicates)",
                                                   default=None)
    only_readings: Optional[List[str]] = key("readings, pairs: run and judge these of its "
                                             "readings alone (default: every one)",
                                             default=None)
    pairs: Optional[Dict[str, List[str]]] = key("pairs: name -> the overrides of each pair",
                                                default=None)
    generate: Optional[Dict[str, Any]] = key("pairs: generated grid pairs instead",
                                             default=None)
    claims: Optional[Dict[str, Any]] = key("pairs: the claims checked pair by pair",
                                           default=None)
    dose: Optional[Dict[str, Any]] = key("pairs: a dose-response grid: a pair per line "
                                         "(name -> overrides) and dose (key=value)",
                                         default=None)
    curves: bool = key("pairs: draw each pair's curves", default=False)
    predicates: Optional[List[str]] = key("targets: the readings of the predicate compared",
                                          choices=tuple(PREDICATES), default=None)
    parts: Optional[Dict[str, Any]] = key("targets: name -> a figure run under each predicate",
                                          default=None)
    judged: Optional[List[str]] = key("targets: the readings each target is checked for",
                                      default=None)
    pairs_studies: Optional[List[str]] = key("targets: pairs studies run first",
                                             default=None)
    pairs_readings: Optional[Dict[str, Dict[str, str]]] = key(
        "targets: study -> {reading: the pairs study's name for it}", default=None)
    targets: Optional[Dict[str, Any]] = key("targets: the stated targets", default=None)
    methods: Optional[List[str]] = key("tuning: the methods tuned", choices=FIGURE_METHODS,
                                       default=None)
    space: Optional[Dict[str, Any]] = key("tuning: learner -> {key: [values]}, the grid of "
                                          "every method", default=None)
    method_space: Optional[Dict[str, Any]] = key("tuning: method -> {key: [values] | null}, "
                                                 "a method's own keys", default=None)
    budget: Optional[Dict[str, int]] = key("tuning: learner -> trials per method",
                                           default=None)
    sampler_seed: Optional[int] = key("tuning: the seed of the trials' draw", lo=0,
                                      default=None)
    objective: Optional[str] = key("tuning: the summary metric maximised (mean over pairs "
                                   "and seeds)", default=None)


@dataclass
class Config:
    run: RunConfig = field(default_factory=RunConfig)
    learner: LearnerConfig = field(default_factory=LearnerConfig)
    method: MethodConfig = field(default_factory=MethodConfig)
    figure: FigureConfig = field(default_factory=FigureConfig)
    variant: VariantConfig = field(default_factory=VariantConfig)
    env: Any = key("the environment family's keys (its domain's schema)")
    # on the command line ++per_method={...}: a plain override merges into the empty mapping,
    # which the struct config refuses new keys
    per_method: Dict[str, Dict[str, List[str]]] = key(
        "learner -> method -> learner.* / method.* overrides (key=value) for that condition "
        "alone (variant=tuned: each method's own values; on the command line ++per_method=...)",
        default_factory=dict)
    study: Optional[StudyConfig] = key("a study of experiments/ (experiment=NAME)",
                                       default=None)


ConfigStore.instance().store(name=SCHEMA, node=Config)


def register_studies(folder) -> list:
    """Each study file of another ``folder`` (NAME.yaml) as the config ``experiment=NAME``
    beside experiments/ (which is on Hydra's search path: predtransfer/__init__.py); returns
    the names. A file that is not YAML is named when its study is chosen."""
    names = []
    for path in sorted(Path(folder).glob("*.yaml")):
        try:
            node = OmegaConf.load(path)
        except Exception as e:  # YAML syntax: named when the study is chosen
            node = OmegaConf.create({"study": {"kind": f"unreadable: {e}"}})
        ConfigStore.instance().store(group="experiment", name=path.stem, node=node,
                                     package="_global_")
        names.append(path.stem)
    return names


def name_study(cfg, choice) -> DictConfig:
    """``cfg`` with its study named by its file (``choice``: the experiment chosen), unless
    the command line names it (study.name=...)."""
    if (cfg.get("study") is not None and choice and
            OmegaConf.select(cfg, "study.name", throw_on_missing=False) is None):
        cfg.study.name = choice
    return cfg


def chosen(overrides, group="experiment"):
    """The option of ``group`` the overrides choose (the last one), or None."""
    picks = [o.split("=", 1)[1] for o in overrides
             if o.split("=", 1)[0].lstrip("+~") == group and "=" in o]
    return picks[-1] if picks else None


# ------------------------------------------------------------------------------ the rules
def _rule(where, holds, problem):
    return where, holds, problem


def _confident(c):
    return c.method.prediction.predicate == "confident"


# Bounded work: what a command would take is estimated before anything is allocated, and beyond
# these limits it stops in one line naming the limit and run.allow_large=true, which lifts them.
# Each is far above what the paper's figures use (20 seeds, 800,000 steps, 48 x 16 cells, a
# 64-node network) and below what fails or runs for days on a 2-core, 24 GB machine.
GIB = 2 ** 30


def _physical_memory() -> int:
    """The machine's memory in bytes (8 GiB where the system does not say)."""
    try:
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (AttributeError, ValueError, OSError):
        return 8 * GIB


LIMITS = {
    # run.jobs workers at once, each WORKER_BYTES and STEP_BYTES a step of its run: within
    # this share of the machine's memory (the rest for the main process and the system)
    "memory": int(0.8 * _physical_memory()),
    # seeds x conditions x steps: at about a million agent-steps a second, some 30 hours
    "agent_steps": 10 ** 11,
    "seeds": 10_000,
    # the network's states are (source, destination) pairs: nodes^2 of them
    "network_nodes": 1_000,
}
# What a worker holds: measured, one grid run's peak 358 MB with 278 MB before any run (the
# interpreter, numpy, numba and the compiled kernels), and 25-34 bytes a step while it runs
# (rewards, curves, checkpoints): the higher ends, rounded up.
WORKER_BYTES = 400 * 2 ** 20
STEP_BYTES = 34


def _local_workers(c, lift) -> list:
    """(key, problem) for this machine's workers: no more than its cores, and their memory at
    once within LIMITS["memory"]."""
    out = []
    cores = os.cpu_count() or 1
    jobs = cores if c.run.jobs == -1 else c.run.jobs
    if jobs > cores:  # more workers than cores: each waits its turn and holds its memory
        out.append(("run.jobs", f"{jobs:,} workers on {cores} cores: at most {cores} (-1: all "
                    f"cores){lift}"))
    steps = max(c.run.steps, c.run.train_steps)
    memory = jobs * (WORKER_BYTES + STEP_BYTES * steps)
    if memory > LIMITS["memory"]:
        out.append(("run.jobs" if WORKER_BYTES * jobs > LIMITS["memory"] else "run.steps",
                    f"{jobs} worker{'s' * (jobs != 1)} of runs of {steps:,} steps would hold "
                    f"about {memory / GIB:,.1f} GiB at once, beyond the limit of "
                    f"{LIMITS['memory'] / GIB:.1f} GiB (80% of this machine's){lift}"))
    return out


def _budget(c) -> list:
    """(key, problem) for each limit the config goes past (none with run.allow_large)."""
    if c.run.allow_large:
        return []
    out = []
    lift = "; run.allow_large=true lifts the limit"
    if c.run.seeds > LIMITS["seeds"]:
        out.append(("run.seeds", f"{c.run.seeds:,} seeds per condition is beyond the limit of "
                    f"{LIMITS['seeds']:,}{lift}"))
    if not c.run.address:  # a cluster's workers hold its cores and memory, not this machine's
        out += _local_workers(c, lift)
    runs = c.run.seeds * max(1, len(figure_methods(c))) * max(1, len(c.figure.learners))
    total = runs * (c.run.steps + c.run.train_steps)
    if total > LIMITS["agent_steps"]:
        out.append(("run.steps", f"about {runs:,} runs of {c.run.steps + c.run.train_steps:,} "
                    f"steps, {total:.1e} agent-steps in all (days of work), beyond the limit "
                    f"of {LIMITS['agent_steps']:.0e}{lift}"))
    nodes = c.env.get("network", {}).get("nodes") if c.env.get("family") == "network" else None
    if nodes is not None and nodes > LIMITS["network_nodes"]:
        out.append(("env.network.nodes", f"{nodes:,} nodes ({nodes ** 2:,} source-destination "
                    f"states) is beyond the limit of {LIMITS['network_nodes']:,}{lift}"))
    return out


# Rules that tie keys together: (key, holds(cfg), problem).
RULES = (
    _rule("run.jobs", lambda c: c.run.jobs != 0, "must be >= 1 or -1 (all cores), got 0"),
    # the optimum every run is scored against (the greedy policy's exact value, the
    # epsilon-optimal time) is a discounted one: value iteration needs a discount below 1
    _rule("learner.gamma", lambda c: c.learner.gamma < 1,
          "must be below 1: the optimum the runs are measured against is discounted (value "
          "iteration needs gamma < 1)"),
    _rule("run.results_dir", lambda c: c.run.results_dir.strip() != "",
          "must be a folder name, got ''"),
    _rule("method.prediction.predicate",
          lambda c: not (_confident(c) and c.method.prediction.predictor == "mlp"),
          "confident counts the outcomes of a tabular predictor; the network's feed-forward "
          "predictor (predictor=mlp) has none"),
    # the model-based learner's predicted transitions are kept apart from real ones only
    # while <s, a> has none: the confident predicate drops them all at the first real try
    _rule("method.prediction.t_e.model_based",
          lambda c: not (_confident(c) and c.method.prediction.t_e.model_based > 1),
          "must be at most 1 under the confident predicate (its predicted transitions are "
          "dropped at the first real try)"),
    _rule("method.prediction.prior",
          lambda c: c.method.prediction.prior == "none"
          or set(c.figure.predicates or [c.method.prediction.predicate]) <= {"novel"},
          "pseudo_counts is a prior on untried pairs, read by the novel predicate alone"),
    _rule("method.prediction.knownness",
          lambda c: c.method.prediction.knownness == "bound" or _confident(c),
          "kwik is the confident predicate's known-ness: set method.prediction.predicate="
          "confident"),
    _rule("method.noisy_prediction.offsets",
          lambda c: len(c.method.noisy_prediction.offsets) == 2
          and c.method.noisy_prediction.offsets[0] <= c.method.noisy_prediction.offsets[1],
          "must be [lowest, highest] whole-cell offsets, lowest <= highest"),
    _rule("method.noisy_prediction.reward_low",
          lambda c: c.method.noisy_prediction.reward_low <= c.method.noisy_prediction.reward_high,
          "must be <= reward_high"),
)


def validate(cfg) -> None:
    """Check every value a run will use; raise InputError naming the key. The environment's
    keys and files (maps, enclosures) are checked by its domain. A study's own config
    (experiment=NAME) is its study block and its folder: the configs it runs are each composed
    and checked as the study composes them, before any run."""
    if cfg.get("study") is not None:
        check(cfg.study, StudyConfig, "study")
        store.check_results_dir(cfg.run.results_dir)
        _check_names(cfg.run.results_dir, cfg.study.name, "study.name", {
            f"study.{group}.{name}": name for group in ("readings", "pairs")
            for name in (cfg.study.get(group) or {})})
        return
    check(cfg, Config)
    for where, holds, problem in RULES:
        need(holds(cfg), where, problem)
    _check_per_method(cfg)
    beyond = _budget(cfg)
    if beyond:
        raise InputError(*beyond[0])
    check_backend(cfg.run.backend)
    objectives = (*CURVE_METRICS, *RUN_COUNTERS, *envs.load(cfg.env).METRICS)
    need(cfg.run.objective in objectives, "run.objective",
         f"{cfg.run.objective!r} is not a metric of its runs: one of {', '.join(objectives)}")
    store.check_results_dir(cfg.run.results_dir)
    _check_names(cfg.run.results_dir, cfg.figure.name, "figure.name")
    envs.load(cfg.env).validate(cfg)


def _check_names(results_dir, name, key, others=None) -> None:
    """The names that become folders and file stems (a figure's or a study's, ``key``; and
    ``others``, key -> name) are plain path components, and what is written under
    results_dir stays inside it, links followed (store.check_name, store.check_inside), in
    folders that can be written."""
    for k, n in {key: name, **(others or {})}.items():
        store.check_name(n, k)
    root = Path(results_dir)
    written = (root / name, store.runs_dir(root, name), root / "figures",
               store.training_cache_dir(root))
    store.check_inside(results_dir, *written)
    for folder in written:  # one that exists must take new files (the results folder: above)
        if folder.is_dir() and not os.access(folder, os.W_OK | os.X_OK):
            raise InputError(f"run.results_dir={results_dir}", f"{folder} is not writable")


def _check_per_method(cfg) -> None:
    """Each per_method entry names a learner, a method and learner.* / method.* keys that
    exist, and the config it makes passes every check a config passes."""
    for learner, methods in cfg.per_method.items():
        need(learner in LEARNERS, f"per_method.{learner}",
             f"unknown learner (known: {', '.join(LEARNERS)})")
        for method, overrides in methods.items():
            where = f"per_method.{learner}.{method}"
            need(method in FIGURE_METHODS, where,
                 f"unknown method (known: {', '.join(FIGURE_METHODS)})")
            for o in overrides:
                need("=" in o and o.startswith(PER_METHOD_KEYS), where,
                     f"{o!r}: each override is key=value of a learner.* or method.* key")
            try:
                own = method_config(cfg, learner, method)
                check(own, Config)
                for rule_key, holds, problem in RULES:
                    need(holds(own), f"{where}: {rule_key}", problem)
            except OmegaConfBaseException as e:
                raise InputError(where, _first_line(e)) from None
            except InputError as e:
                raise InputError(e.where if e.where.startswith(where) else f"{where}: {e.where}",
                                 e.problem) from None


def help_text() -> str:
    """Every key with its help line (``--help``)."""
    lines = help_lines(Config)
    width = max(len(k) for k, _ in lines)
    return "\n".join(f"  {k:<{width}}  {h}" for k, h in lines)


def group_options(config_dir=CONF_DIR) -> str:
    """Each config group of conf/ and its options, one line a group, as Hydra's own
    $APP_CONFIG_GROUPS lists them, read from the folders: Hydra's listing builds a config
    repository per group and option (80 deep copies of the config store: half a second of
    every --help)."""
    groups = sorted(d for d in Path(config_dir).iterdir() if d.is_dir())
    return "\n".join(f"{d.name}: {', '.join(sorted(f.stem for f in d.glob('*.yaml')))}"
                     for d in groups if any(d.glob("*.yaml")))


def help_page(config_dir=CONF_DIR) -> str:
    """``--help``: conf/config.yaml's hydra.help.template, its groups and keys filled in. Said
    without Hydra's help machinery, which builds a config repository per group and option
    (80 deep copies of the config store, a second of every --help) only to list the groups
    that group_options reads from the folders."""
    node = OmegaConf.load(Path(config_dir) / "config.yaml")
    return str(OmegaConf.to_container(node.hydra.help, resolve=True)["template"])


# ``--help`` (conf/config.yaml's hydra.help.template) lists the groups and the keys through
# these resolvers.
OmegaConf.register_new_resolver("predtransfer_keys", help_text, replace=True)
OmegaConf.register_new_resolver("predtransfer_groups", group_options, replace=True)


# ------------------------------------------------------------------------------ composing
def _all_keys(node, prefix="") -> list:
    keys = []
    for k in node.keys():
        full = f"{prefix}{k}"
        keys.append(full)
        child = node._get_node(k)
        if isinstance(child, DictConfig):
            keys += _all_keys(child, f"{full}.")
    return keys


def _first_line(error: Exception) -> str:
    """Hydra's multi-line message as one line (with the available options, if it lists any)."""
    lines = [ln.strip() for ln in str(error).splitlines() if ln.strip()]
    head = lines[0] if lines else type(error).__name__
    if "Available options" in str(error):
        i = next(k for k, ln in enumerate(lines) if ln.startswith("Available options"))
        options = list(itertools.takewhile(lambda ln: not ln.startswith("Config search path"),
                                           lines[i + 1:]))
        head += f" (available: {', '.join(options)})"
    return head


def describe(error: Exception, keys=None) -> InputError:
    """One InputError line for a Hydra or OmegaConf composition error; ``keys`` lists the keys
    a mistyped one is compared with (default: the schema's)."""
    cause = error.__cause__ or error
    message = _first_line(error)
    missing = re.search(r"Could not override '([^']+)'", message)
    if missing and isinstance(cause, (ConfigKeyError, ConfigAttributeError)):  # no such key
        name = missing.group(1)
        known = keys if keys is not None else [k for k, _ in help_lines(Config)]
        if name in known:  # a mapping the override merges into, which refuses new keys
            return InputError(name, f"a mapping: set it whole with ++{name}={{...}}")
        free = [k for k in known if name.startswith(f"{k}.")]  # inside a block of free keys
        if free:  # (the env block, whose keys its domain declares and checks)
            return InputError(name, f"no such key in {free[0]} as composed: to add it, write "
                                    f"+{name}=VALUE (python -m predtransfer --cfg job shows "
                                    "the keys there)")
        return unknown_key(name, name, known)
    full_key = getattr(cause, "full_key", None)
    if full_key:  # a value of the wrong type, in a file or on the command line
        problem = _first_line(cause)
        if "is not a ListConfig" in problem:  # one value where a list is wanted
            value = getattr(cause, "value", None)
            shown = "..." if value is None or isinstance(value, (list, dict)) else value
            problem = f"a list: write {full_key}=[{shown}] (got one value)"
        return InputError(str(full_key), problem)
    if "LexerNoViableAlt" in message or "mismatched input" in message \
            or "no viable alternative" in message:
        return InputError("command line", f"{message} (a value with spaces or other special "
                          "characters must be quoted, e.g. 'run.results_dir=\"my runs\"')")
    if re.match(r"Error parsing override '[^'=]*'$", message):  # a word without key=: a space
        return InputError("command line", f"{message}: an override is key=value, so a value "
                          "with spaces must be quoted, e.g. 'run.results_dir=\"my runs\"'")
    return InputError("command line", message)


def _compose(config_name, overrides):
    try:
        return name_study(hydra_compose(config_name=config_name, overrides=list(overrides)),
                          chosen(overrides))
    except (HydraException, OmegaConfBaseException) as e:
        raise describe(e) from None


@contextlib.contextmanager
def composing(config_dir=CONF_DIR, config_name="config"):
    """A function composing the config of a list of overrides with Hydra's compose API:
    within the running application (a study under the command line's @hydra.main), or
    within an initialisation of its own (tests, tools). A bad key, value or file raises one
    InputError line."""
    if GlobalHydra.instance().is_initialized():
        yield functools.partial(_compose, config_name)
        return
    try:
        with initialize_config_dir(config_dir=str(Path(config_dir).resolve()),
                                   version_base="1.3"):
            yield functools.partial(_compose, config_name)
    except (HydraException, OmegaConfBaseException) as e:
        raise InputError("command line", _first_line(e)) from None


def compose(overrides=(), config_dir=CONF_DIR, config_name="config") -> DictConfig:
    """The config of ``overrides`` (see composing)."""
    with composing(config_dir, config_name) as one:
        return one(overrides)
