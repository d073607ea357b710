"""Environment families, one sub-package each: grid/, robot/, network/, minigrid/.

Each family holds its environment (``env.py``: a task compiled into a TabularEnv, or a
simulator stepped from Python), its data (maps, enclosures) and its domain module
(``domain.py``), the glue to the experiment protocol. An env config names its domain module
(``domain: predtransfer.envs.grid.domain``), imported by name (importlib, the plain form of
Hydra's ``_target_``), so a new family needs no edit here. A condition (run/conditions.py)
hands the domain its env config whole, as ``cond["env"]`` (less ``family`` and ``domain``),
and its tasks' names (``task_names``) as ``cond["train_map"]`` and ``cond["test_map"]``. Every
domain module has the same face, which the run layer calls:

- ``validate(cfg)``: check the ``env`` config and its files; raise InputError naming the key;
- ``task_names(env_cfg) -> (train, test)``: the names of the training and test environments
  (their files, or what names them), for the run's summary;
- ``env_texts(cond)``: the contents of what the run reads (maps, enclosures, layouts), hashed
  into the run id so an edited file never reuses stale results;
- ``train(cond, p, seed) -> (AgentKnowledge, info)``: the training task from fresh knowledge,
  and scalar facts about it for the run's summary (e.g. how often it was solved);
- ``test(cond, ak, p, seed) -> (rewards, counters, extra summary)``: the test task;
- ``METRICS``: {name: what it is} of the values its ``train`` and ``test`` report beyond the
  common ones; each is a column of the run's summary row (a value not declared here stops
  the run, so none is dropped unseen);

and optionally (OPTIONAL: each with what stands in where a module leaves it out):

- ``RESULTS_VERSION``: an int hashed into the family's run ids when it is not 0 (default 0);
  bumped when what the family's stored runs hold changes meaning (a new metric), so that
  they are recomputed while other families' stored runs stay valid;
- ``TASK_WORD``: how a figure's title names a task (default "task"; the grid's "map");
- ``test_env(cond)``: the test task's TabularEnv, which the pairs study's diagnosis reads (a
  pairs study refuses a domain without it before any run);
- ``stochastic(cond)``: a tuple that differs where the condition's tasks need other kernels
  (whether its training and test tasks are stochastic: their kernels draw outcomes), so the
  warm-up compiles each before the runs (default: (), every task deterministic).

Every member is checked when the module is loaded: one missing or of the wrong kind is one
line naming it, before anything runs.

A tabular family's ``test`` reads the optimum as its yardstick with ``yardstick_facts``
(its metrics: ``YARDSTICK_METRICS``).
"""
import functools
import importlib
from dataclasses import dataclass
from pathlib import Path

from ..core import algorithm, optimality
from ..core.metrics import checkpoint_steps, epsilon_optimal_step
from ..errors import InputError
from ..schema import key


@dataclass
class EnvFamilyConfig:
    """The keys every environment family's config has; each family's schema adds its own."""
    family: str = key("the environment family")
    domain: str = key("the module that runs it")


FACE = ("validate", "task_names", "env_texts", "train", "test")  # functions, and METRICS
# name -> (the test its value passes, what it must be, what stands in for it where a domain
# module leaves it out)
OPTIONAL = {
    "RESULTS_VERSION": (lambda v: type(v) is int, "an int", 0),
    "TASK_WORD": (lambda v: isinstance(v, str), "a str", "task"),
    "test_env": (callable, "a function", None),
    "stochastic": (callable, "a function", lambda cond: ()),
}


def member(domain, name: str):
    """A domain module's optional member (OPTIONAL), or what stands in for it."""
    return getattr(domain, name, OPTIONAL[name][2])


def resolve_file(name_or_path: str, shipped_dir: Path, suffix: str, what: str) -> Path:
    """A shipped file by name (``train``...) in ``shipped_dir``, or a path to the user's own."""
    shipped = shipped_dir / f"{name_or_path}{suffix}"
    if shipped.is_file():
        return shipped
    path = Path(name_or_path).expanduser()
    if not path.is_file():
        known = ", ".join(sorted(p.stem for p in shipped_dir.glob(f"*{suffix}")))
        raise InputError(str(name_or_path), f"no such {what} file (shipped: {known})")
    return path


def read_text(path: Path, where: str) -> str:
    """A map's or enclosure's text, or InputError naming ``where`` (binary, unreadable)."""
    try:
        return Path(path).read_text(encoding="utf-8")
    except UnicodeDecodeError as e:
        raise InputError(where, f"not a text file (byte {e.object[e.start]:#04x} at offset "
                                f"{e.start} is not UTF-8)") from None
    except OSError as e:
        raise InputError(where, f"cannot be read ({e.strerror or e})") from None


def new_env_knowledge(cond, n_states, n_actions, learner):
    """Fresh environment-centric knowledge sized for a task, as the condition configures it."""
    return algorithm.new_env_knowledge(n_states, n_actions, cond["q_init"], learner,
                                       cond["max_successors"], cond["max_predecessors"])


def used_accuracy(counters) -> float:
    """The share of the predictions used in a task whose s'^ was the real next state (the
    kernel's counters; NaN when none was used)."""
    n = counters[algorithm.PREDICTIONS]
    return counters[algorithm.PREDICTIONS_RIGHT] / n if n else float("nan")


YARDSTICK_METRICS = {
    "optimal_reward_per_step": "reward per step of the optimal policy (value iteration, the "
                               "run's gamma) from the start",
    "final_policy_gap": "that less the final greedy policy's (0: as good as optimal)",
    "epsilon_optimal_step": "the first checkpoint from which the greedy policy stays "
                            "epsilon-optimal; the run's length + 1 if it is not at the end "
                            "(censored: 'never' sorts last)",
    "ends_epsilon_optimal": "1 if the final greedy policy is epsilon-optimal, else 0",
    "epsilon_tolerance": "epsilon: run.epsilon_optimal x (the optimal reward per step - the "
                         "random policy's)",
}


def run_test_task(cond, env, ak, p, seed, with_events=False):
    """The test task from fresh environment-centric knowledge, with the greedy policy of Q at
    each of run.policy_checkpoints steps, spaced as run.policy_spacing says: (rewards,
    counters[, events], (the checkpoints, the policies [checkpoint, state]))."""
    ek = new_env_knowledge(cond, env.next_state.shape[0], env.next_state.shape[1], p.learner)
    at = checkpoint_steps(cond["steps"], cond["policy_checkpoints"],
                          cond.get("policy_spacing", "even"))
    *out, snaps = algorithm.run_task(env, ek, ak, p, cond["steps"], seed,
                                     with_events=with_events, snapshot_at=at)
    return (*out, (at, snaps))


def optimal_q(env, gamma):
    """Q* of a compiled task under gamma, once per task (_yardstick)."""
    return _yardstick(env, float(gamma))[0]


@functools.lru_cache(maxsize=64)
def _yardstick(env, gamma):
    """(Q*, the optimal policy's reward per step, the random policy's), once per compiled
    task (a worker's compiled tasks are cached, so the same object comes back)."""
    q_star = optimality.optimal_q(env, gamma)
    return q_star, optimality.gain(env, q_star), optimality.random_policy_gain(env)


def yardstick_facts(cond, env, p, checkpoints) -> dict:
    """The optimum as yardstick (YARDSTICK_METRICS): at each checkpoint the reward per step
    of the greedy policy of Q against the optimal policy's (optimality.py; ties to the first
    action, which makes the policy's gain exact: with ties at random it is a Markov chain's),
    as a curve (``_series`` policy_gap), its final value and the time to an epsilon-optimal
    policy. Nothing without checkpoints (run.policy_checkpoints=0)."""
    at, snaps = checkpoints
    if not len(at):
        return {}
    _, best, random = _yardstick(env, float(p.gamma))
    gaps = best - optimality.gains(env, snaps)
    epsilon = cond["epsilon_optimal"] * (best - random)
    step = epsilon_optimal_step(at, gaps, epsilon)
    return {"optimal_reward_per_step": best, "final_policy_gap": float(gaps[-1]),
            "epsilon_tolerance": float(epsilon),
            "epsilon_optimal_step": cond["steps"] + 1 if step is None else step,
            "ends_epsilon_optimal": float(step is not None),
            "_series": {"policy_gap": (at, gaps)}}


def file_task_names(env_cfg) -> tuple:
    """(train, test) of a domain whose tasks are files named by train_map and test_map."""
    return str(env_cfg.train_map), str(env_cfg.test_map)


def _import(module: str, where: str):
    try:
        domain = importlib.import_module(module)
    except ImportError as e:
        raise InputError(where, f"cannot import domain module {module!r} ({e})") from None
    missing = [name for name in FACE if not callable(getattr(domain, name, None))]
    if not isinstance(getattr(domain, "METRICS", None), dict):
        missing.append("METRICS")
    if missing:
        raise InputError(where, f"domain module {module!r} lacks {', '.join(missing)} "
                                "(see predtransfer/envs/__init__.py)")
    for name, (passes, what, _) in OPTIONAL.items():
        if hasattr(domain, name) and not passes(getattr(domain, name)):
            raise InputError(where, f"domain module {module!r}: {name} must be {what}, got "
                                    f"{getattr(domain, name)!r} (see predtransfer/envs/__init__.py)")
    return domain


# Domain modules by the names configs stored by earlier versions gave them (a results
# folder's manifest keeps its config): predtransfer.domains.<family>.
_FORMER = "predtransfer.domains."


def module_name(env_cfg) -> str:
    """The domain module an env config names: ``env.domain``, or for a config that names
    only its family (or a module by its former name), predtransfer.envs.<family>.domain."""
    module = env_cfg.get("domain") if hasattr(env_cfg, "get") else None
    family = env_cfg.get("family") if hasattr(env_cfg, "get") else None
    if module and str(module).startswith(_FORMER):
        family, module = str(module)[len(_FORMER):], None
    if not module and family:
        module = f"{__name__}.{family}.domain"
    if not module:
        raise InputError("env.domain", "missing: the module of the environment family, e.g. "
                                       "predtransfer.envs.grid.domain")
    return str(module)


def load(env_cfg):
    """The domain module an env config names (module_name); InputError if it cannot."""
    module = module_name(env_cfg)
    return _import(module, f"env.domain={module}")


def of(cond: dict):
    """The domain module of a condition (run/conditions.py)."""
    return _import(cond["env_domain"], "env.domain")
