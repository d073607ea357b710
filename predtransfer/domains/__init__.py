"""Environment families (domains) as they plug into the experiment protocol.

A domain is one module and one config: the env config's ``domain`` key names the module
(``domain: predtransfer.domains.grid``), imported by name (importlib, the plain form of
Hydra's ``_target_``), so a new domain needs no edit here. Every domain module has the same
face, which experiment.py calls:
- ``validate(cfg)``: check the ``env`` config and its files; raise InputError naming the key;
- ``task_names(env_cfg) -> (train, test)``: the names of the training and test environments
  (their files, or what names them), for the run's summary;
- ``env_texts(cond)``: the contents of what the run reads (maps, enclosures, layouts), hashed
  into the run id so an edited file never reuses stale results;
- ``train(cond, p, seed) -> (AgentKnowledge, info)``: the training task from fresh knowledge,
  and scalar facts about it for the run's summary (e.g. how often it was solved);
- ``test(cond, ak, p, seed) -> (rewards, counters, extra summary)``: the test task.
"""
import importlib

from .. import algorithm as alg
from ..errors import InputError

FACE = ("validate", "task_names", "env_texts", "train", "test")


def new_env_knowledge(cond, n_states, n_actions, learner):
    """Fresh environment-centric knowledge sized for a task, as the condition configures it."""
    return alg.new_env_knowledge(n_states, n_actions, cond["q_init"], learner,
                                 cond["max_successors"], cond["max_predecessors"])


def used_accuracy(counters) -> float:
    """The share of the predictions used in a task whose s'^ was the real next state (the
    kernel's counters; NaN when none was used)."""
    n = counters[alg.PREDICTIONS]
    return counters[alg.PREDICTIONS_RIGHT] / n if n else float("nan")


def file_task_names(env_cfg) -> tuple:
    """(train, test) of a domain whose tasks are files named by train_map and test_map."""
    return str(env_cfg.train_map), str(env_cfg.test_map)


def _import(module: str, where: str):
    try:
        domain = importlib.import_module(module)
    except ImportError as e:
        raise InputError(where, f"cannot import domain module {module!r} ({e})") from None
    missing = [name for name in FACE if not callable(getattr(domain, name, None))]
    if missing:
        raise InputError(where, f"domain module {module!r} lacks {', '.join(missing)} "
                                "(see predtransfer/domains/__init__.py)")
    return domain


def load(env_cfg):
    """The domain module an env config names (``env.domain``); InputError if it cannot. A
    config stored before the key existed (a results folder's manifest) names its family,
    whose module is predtransfer.domains.<family>."""
    module = env_cfg.get("domain") if hasattr(env_cfg, "get") else None
    if not module and env_cfg.get("family"):
        module = f"{__name__}.{env_cfg.get('family')}"
    if not module:
        raise InputError("env.domain", "missing: the module of the environment family, e.g. "
                                       "predtransfer.domains.grid")
    return _import(str(module), f"env.domain={module}")


def of(cond: dict):
    """The domain module of a condition (experiment._condition)."""
    return _import(cond["env_domain"], "env.domain")
