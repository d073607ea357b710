"""The config's schema (Hydra structured configs) and the one way configs are composed.

The YAML files in conf/ hold every value, each with where it comes from; these dataclasses hold
only the keys and their types (every value is MISSING here, so nothing is said twice). Hydra
checks each config file and command-line override against them: a mistyped key or a value of
the wrong type stops at composition. Ranges (alpha in (0, 1], ...) are checked by
experiment.validate, one line each. ``env`` is untyped here: each environment family's domain
validates its own keys.

``compose`` composes a config from overrides and turns Hydra's and OmegaConf's errors into one
InputError line naming the key (with the keys nearest a mistyped one).
"""
import contextlib
import difflib
import itertools
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, List, Optional

from hydra.core.config_store import ConfigStore
from omegaconf import MISSING, DictConfig
from omegaconf.errors import ConfigAttributeError, ConfigKeyError

from .. import CONF_DIR
from ..errors import InputError

SCHEMA = "predtransfer_schema"


@dataclass
class RunConfig:
    seeds: int = MISSING
    root_seed: int = MISSING
    train_steps: int = MISSING
    steps: int = MISSING
    jobs: int = MISSING
    results_dir: str = MISSING
    curve_points: int = MISSING
    bootstrap: int = MISSING
    recompute: bool = MISSING
    reuse_from: List[str] = MISSING


@dataclass
class ModelBasedConfig:
    epsilon: float = MISSING
    max_backups: int = MISSING
    model: str = MISSING
    theta: float = MISSING
    priority_weight: str = MISSING
    max_successors: int = MISSING
    max_predecessors: int = MISSING


@dataclass
class LearnerConfig:
    alpha: float = MISSING
    gamma: float = MISSING
    epsilon: float = MISSING
    q_init: float = MISSING
    random_ties: bool = MISSING
    model_based: ModelBasedConfig = field(default_factory=ModelBasedConfig)


@dataclass
class ExperienceThresholds:
    q_learning: int = MISSING
    model_based: int = MISSING


@dataclass
class PerLearnerRate:
    q_learning: float = MISSING
    model_based: float = MISSING


@dataclass
class MLPConfig:
    hidden: int = MISSING
    history: int = MISSING
    retrain_every: int = MISSING
    epochs: int = MISSING
    rate: float = MISSING


@dataclass
class PredictionConfig:
    predicate: str = MISSING
    delta: float = MISSING
    validation_epsilon: PerLearnerRate = field(default_factory=PerLearnerRate)
    t_a: int = MISSING
    t_e: ExperienceThresholds = field(default_factory=ExperienceThresholds)
    predictor: str = MISSING
    predictor_alpha: float = MISSING
    predicted_update: str = MISSING
    epsilon: Optional[float] = MISSING
    mlp: MLPConfig = field(default_factory=MLPConfig)


@dataclass
class SharedFeaturesConfig:
    alpha: float = MISSING
    gamma: float = MISSING
    visits: int = MISSING
    q_init: float = MISSING


@dataclass
class AbstractPolicyConfig:
    taus: List[float] = MISSING
    q_init: float = MISSING


@dataclass
class NoisyPredictionConfig:
    error_rates: List[float] = MISSING
    offsets: List[int] = MISSING
    reward_low: float = MISSING
    reward_high: float = MISSING


@dataclass
class SensingPredictionConfig:
    error_rates: List[float] = MISSING


@dataclass
class MethodConfig:
    prediction: PredictionConfig = field(default_factory=PredictionConfig)
    shared_features: SharedFeaturesConfig = field(default_factory=SharedFeaturesConfig)
    abstract_policy: AbstractPolicyConfig = field(default_factory=AbstractPolicyConfig)
    noisy_prediction: NoisyPredictionConfig = field(default_factory=NoisyPredictionConfig)
    sensing_prediction: SensingPredictionConfig = field(default_factory=SensingPredictionConfig)


@dataclass
class FigureConfig:
    name: str = MISSING
    kind: str = MISSING
    title: str = MISSING
    methods: List[str] = MISSING
    learners: List[str] = MISSING
    # optional: the readings of the predicate a figure compares (else method.prediction's),
    # the maps a maps figure draws, and the curves' x axis
    predicates: Optional[List[str]] = None
    maps: List[str] = field(default_factory=list)
    x_label: str = "steps in the test environment"
    x_per_step: float = 1.0


@dataclass
class VariantConfig:
    name: str = MISSING


@dataclass
class Config:
    run: RunConfig = field(default_factory=RunConfig)
    learner: LearnerConfig = field(default_factory=LearnerConfig)
    method: MethodConfig = field(default_factory=MethodConfig)
    figure: FigureConfig = field(default_factory=FigureConfig)
    variant: VariantConfig = field(default_factory=VariantConfig)
    env: Any = MISSING


ConfigStore.instance().store(name=SCHEMA, node=Config)


# ------------------------------------------------------------------------- composition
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


def describe(error: Exception, default_keys) -> InputError:
    """One InputError line for a Hydra or OmegaConf composition error; ``default_keys()``
    lists the keys a mistyped one is compared with."""
    cause = error.__cause__ or error
    message = _first_line(error)
    missing = re.search(r"Could not override '([^']+)'", message)
    if missing and isinstance(cause, (ConfigKeyError, ConfigAttributeError)):  # no such key
        key = missing.group(1)
        close = difflib.get_close_matches(key, default_keys(), n=3, cutoff=0.6)
        hint = f" (did you mean {', '.join(close)}?)" if close else ""
        return InputError("command line", f"Could not override '{key}': no such key{hint}; "
                          f"+{key}=... would add it")
    full_key = getattr(cause, "full_key", None)
    if full_key:  # a value of the wrong type, in a file or on the command line
        return InputError(str(full_key), _first_line(cause))
    return InputError("command line", message)


def _structural(override, groups) -> bool:
    """Whether Hydra's compose must see ``override`` (a config group's choice, a hydra key, an
    addition, deletion or sweep), rather than a value set on the composed config."""
    return (override.is_hydra_override() or override.is_sweep_override()
            or override.is_delete() or override.is_add() or override.is_force_add()
            or override.package is not None or override.key_or_group.split("/")[0] in groups)


@contextlib.contextmanager
def composer(config_dir=CONF_DIR, config_name="config"):
    """A function composing the config of a list of overrides (many, under one Hydra
    initialisation); a bad key, value or file raises one InputError line.

    Hydra composes a config in two steps: the config groups' choices (figure=, env=, ...)
    make a config, then every other override sets a value on it, in order, in struct mode
    (ConfigLoaderImpl._apply_overrides_to_config). The first step reads and merges the YAML
    files and took 0.2 s a config (a study composes dozens, differing only in values), so it
    is done once per set of choices here and copied; the second is Hydra's own function.
    tests/test_study.py checks the configs equal Hydra's compose, errors included."""
    import copy

    from hydra import compose as hydra_compose, initialize_config_dir
    from hydra._internal.config_loader_impl import ConfigLoaderImpl
    from hydra.core.override_parser.overrides_parser import OverridesParser
    from hydra.errors import HydraException
    from omegaconf.errors import OmegaConfBaseException

    groups = {p.name for p in Path(config_dir).iterdir() if p.is_dir()}
    parser = OverridesParser.create()
    composed = {}  # the choices' overrides -> their config

    def one(overrides):
        try:
            parsed = parser.parse_overrides(list(overrides))
            choices = tuple(o.input_line for o in parsed if _structural(o, groups))
            if choices not in composed:
                composed[choices] = hydra_compose(config_name=config_name,
                                                  overrides=list(choices))
            cfg = copy.deepcopy(composed[choices])
            ConfigLoaderImpl._apply_overrides_to_config(
                [o for o in parsed if not _structural(o, groups)], cfg)
            return cfg
        except (HydraException, OmegaConfBaseException) as e:
            raise describe(e, lambda: _all_keys(hydra_compose(config_name=config_name))
                           ) from None
    try:
        with initialize_config_dir(config_dir=str(Path(config_dir).resolve()),
                                   version_base="1.3"):
            yield one
    except (HydraException, OmegaConfBaseException) as e:
        raise InputError("command line", _first_line(e)) from None


def compose(overrides, config_dir=CONF_DIR, config_name="config") -> DictConfig:
    """The config of ``overrides`` (see composer)."""
    with composer(config_dir, config_name) as one:
        return one(overrides)
