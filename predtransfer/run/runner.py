"""One run (train, then test), and the runs of one or more figures (condition x seed) fanned out
over a pool of workers (pool.py: loky here, or a Dask or Ray cluster) and stored.

The driver stores, the workers compute: a worker is handed a run (and the trained agent and
pilot budget it needs, when the driver has them stored) and returns it whole, its curve,
summary and any agent it trained; the driver verifies and stores it (atomic, checksummed,
under the results folder's lock). So a worker needs no shared filesystem and writes nothing.
All the runs of one command (a figure, a study's parts, a sweep's figures) are one stream over
one pool, longest first, with one progress line.

Determinism: every run's random streams come from its seed index alone (core/seeding.py) and
each kernel seeds numba's generator at the start of each task, so results are bit-identical
with any number of jobs and on any backend. Compilation: the first time a kernel is needed
(a marker in numba's cache remembers, per version and place of the code), one tiny run per
kernel compiles it on the workers, side by side (jit.py makes numba's cache safe for that),
before the runs start, so no run compiles; later commands load them from the cache.
"""
import contextlib
import glob
import hashlib
import io
import json
import os
import sys
import time
from pathlib import Path

import numpy as np
from joblib import delayed
from omegaconf import OmegaConf
from tqdm import tqdm

from .. import envs, learners
from ..core import algorithm as alg
from ..core.methods import METHODS, PREDICTION
from ..core.metrics import curve_metrics, thin_curve
from ..core.predicates import CONFIDENT, KWIK
from ..core.seeding import phase_seeds
from . import conditions, pool, store

# ----------------------------------------------------------------------------------- a run
def training_key(cond: dict, p_train, train_seed: int) -> str:
    """The name a trained agent is stored under: a hash of everything that shapes it."""
    keyed = {k: cond[k] for k in ("env_family", "q_init", "sf_q_init", "max_successors",
                                  "max_predecessors", "mlp", "train_steps")}
    keyed["env"] = conditions.hashed_env(cond)  # (the test task's name is not in it)
    keyed.update(params=conditions.hashed_params(p_train._asdict()), train_seed=train_seed,
                 version=conditions.RESULTS_VERSION,
                 method_version=conditions.METHOD_RESULTS_VERSION.get(cond["method"], 0),
                 train_text=envs.of(cond).env_texts(cond)[:1])
    return hashlib.sha1(json.dumps(keyed, sort_keys=True).encode()).hexdigest()[:16]


def run_params(cond: dict, seed: int, budget=None) -> tuple:
    """(the test's Params, the training's Params, train seed, test seed) of a run; ``budget``:
    a compute-matched control's work a step (matched_budget)."""
    p = alg.Params(**cond["params"])
    if "pilot" in cond:  # a compute-matched control: the budget its pilot measured
        p = p._replace(matched_backups=budget)
    train_seed, test_seed = phase_seeds(cond["root_seed"], seed)
    # Fig. 6 "replaces the agent-centric system" by the noisy perfect predictor in the test
    # map; the agent is trained as the prediction method is (which gives the predicate its
    # T_a counts), so its training is the very one of the Figs. 3-5 prediction runs.
    p_train = (alg.Params(**conditions.shaping_params(p._replace(oracle=False)._asdict()))
               if p.oracle
               else p)
    if p.method == METHODS["abstract_policy"]:  # its training task has no sets: reads no tau
        p_train = p_train._replace(tau=conditions.NEUTRAL[type(p.tau)])  # (core/methods.py)
    return p, p_train, train_seed, test_seed


def trained_agent(cond: dict, p_train, train_seed: int, cache_dir=None):
    """(agent-centric knowledge after the training task, facts about the training).

    The test environment plays no part. Figs. 3-6 train the same agents (same parameters,
    training map and seed) before different test maps, so with ``cache_dir`` the result is
    stored once under training_key and loaded after: the paper's protocol of one trained agent
    meeting each test map. Loading gives the very arrays training would (tested).
    """
    path = (Path(cache_dir) / f"{training_key(cond, p_train, train_seed)}.npz"
            if cache_dir is not None else None)
    plain = load_trained(path)
    if plain is not None:
        return _agent(plain)
    trained = envs.of(cond).train(cond, p_train, train_seed)
    if path is not None:
        store_trained(path, _plain_agent(trained))
    return trained


def store_trained(path: Path, plain) -> None:
    """Store a trained agent, as plain arrays (_plain_agent), in trained_agent's cache."""
    store_trained_bytes(path, trained_bytes(plain))


def trained_bytes(plain) -> bytes:
    """A trained agent (_plain_agent) as the bytes of its cache file (load_trained reads it)."""
    arrays, info = plain
    return _npz_bytes({**arrays, **{f"info_{k}": np.asarray(v) for k, v in info.items()}})


def store_trained_bytes(path: Path, data: bytes) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    store.atomic_write(path, lambda tmp: tmp.write_bytes(data))


def load_trained(path):
    """A trained agent as plain arrays (_plain_agent) from a cache file; None if there is none
    or it is damaged (reported in one line and removed, so the agent is trained again). The
    zip's CRCs are checked as each array is read: a truncated or altered file cannot
    half-load."""
    if path is None or not path.exists():
        return None
    try:
        with np.load(path) as stored:
            # made before a field existed: trained again, without a word
            stale = bool(set(alg.AgentKnowledge.FIELDS) - set(stored.files))
            if not stale:
                arrays = {f: np.array(stored[f]) for f in alg.AgentKnowledge.FIELDS}
                info = {k[len("info_"):]: stored[k].item() for k in stored.files
                        if k.startswith("info_")}
        if stale:
            path.unlink(missing_ok=True)
            return None
        return arrays, info
    except Exception as e:  # any failure to read it back: zipfile, numpy, a missing field
        print(f"damaged training cache {path} ({type(e).__name__}: {str(e)[:80]}): "
              "training again", file=sys.stderr)
        path.unlink(missing_ok=True)
        return None


def _npz_bytes(arrays: dict) -> bytes:
    buffer = io.BytesIO()
    np.savez(buffer, **arrays)
    return buffer.getvalue()


def pilot_key(cond: dict) -> str:
    """The name a compute-matched control's pilot budget is stored under."""
    pilot = cond["pilot"]
    return f"{pilot['config_hash']}-n{pilot['n_seeds']}"


def pilot_work(cond: dict, summary: dict) -> float:
    """The work a step of one pilot run (its summary), in the kind of work the control
    ``cond``'s learner matches (learners/: COMPUTE)."""
    kind = learners.LEARNERS[cond["learner"]].COMPUTE
    work = learners.LEARNERS[cond["pilot"]["learner"]].work(
        summary["updates_per_step"], summary["predictions_per_step"],
        summary["backups_per_step"])
    return float(work[kind])


def _pilot_path(cond: dict, cache_dir) -> Path:
    return Path(cache_dir) / "pilot" / f"{pilot_key(cond)}.json"


def stored_budget(cond: dict, cache_dir):
    """A pilot's stored budget, or None."""
    with contextlib.suppress(ValueError, KeyError, OSError):
        return float(json.loads(_pilot_path(cond, cache_dir).read_text())["budget"])
    return None


def store_budget(cond: dict, cache_dir, per_seed: list) -> float:
    """Store a pilot's budget, the mean of its seeds' work a step; returns it."""
    budget = float(np.mean(per_seed))
    path = _pilot_path(cond, cache_dir)
    path.parent.mkdir(parents=True, exist_ok=True)
    text = json.dumps({"budget": budget, "per_seed": per_seed,
                       "kind": learners.LEARNERS[cond["learner"]].COMPUTE})
    store.atomic_write(path, lambda tmp: tmp.write_text(text))
    return budget


def matched_budget(cond: dict, cache_dir=None) -> float:
    """The work a step a compute-matched control spends (learners/: COMPUTE_MATCHED): its
    pilot's, transfer by prediction's mean over the pilot's seeds (seeds of their own, run
    before the control's scored runs: conditions.PILOT_ROOT), in the kind of work the
    learner's control matches (COMPUTE). Stored once per pilot under ``cache_dir``, as trained
    agents are (a control's seeds share it). This measures it in this process; the runner
    measures pilots on its workers (_Pilots), the same numbers."""
    budget = stored_budget(cond, cache_dir) if cache_dir is not None else None
    if budget is None:
        per_seed = [pilot_work(cond, run_one(cond["pilot"], seed, cache_dir)[1])
                    for seed in range(cond["pilot"]["n_seeds"])]
        budget = (store_budget(cond, cache_dir, per_seed) if cache_dir is not None
                  else float(np.mean(per_seed)))
    return budget


def run_one(cond: dict, seed: int, cache_dir=None):
    """Train in the training environment, then learn the test one, in this process; returns
    (test rewards, summary). ``cache_dir``: where trained agents (trained_agent) and pilot
    budgets (matched_budget) are stored for reuse."""
    budget = matched_budget(cond, cache_dir) if "pilot" in cond else None
    _, p_train, train_seed, _ = run_params(cond, seed, budget)
    trained = trained_agent(cond, p_train, train_seed, cache_dir)
    return compute(cond, seed, trained, budget)[:2]


# The work a step every run's summary reports (beside core.metrics.CURVE_METRICS).
RUN_COUNTERS = ("updates_per_step", "predictions_per_step", "backups_per_step")


def compute(cond: dict, seed: int, trained=None, budget=None):
    """A run, computed: (test rewards, summary, the agent it trained, as its cache file's bytes
    (trained_bytes), if it trained one here, else None). Environment-centric knowledge is
    cleared at the task change; agent-centric knowledge is kept. ``trained``: the run's trained
    agent (ak, info) if it is known already; ``budget``: a compute-matched control's
    (matched_budget). Writes nothing."""
    t0 = time.perf_counter()
    p, p_train, train_seed, test_seed = run_params(cond, seed, budget)
    domain = envs.of(cond)
    new = None
    if trained is None:
        trained = domain.train(cond, p_train, train_seed)
        new = trained_bytes(_plain_agent(trained))  # encoded before the test learns on in ak
    ak, info = trained
    # sensing errors (the sensing_prediction method's variants) are the training task's alone
    rewards, counters, extra = domain.test(cond, ak, p._replace(sensing_error=0.0), test_seed)
    summary = {
        "env": cond["test_map"], "seed": seed,
        "updates_per_step": counters[alg.ENV_UPDATES] / max(counters[alg.STEPS], 1),
        "predictions_per_step": counters[alg.PREDICTIONS] / max(counters[alg.STEPS], 1),
        "backups_per_step": counters[alg.BACKUPS] / max(counters[alg.STEPS], 1),
        # the kwik known-ness's contradictions over the agent's life, training and test
        "contradictions": (float(ak.contradictions.sum()) if p.predicate == CONFIDENT
                           and p.knownness == KWIK else float("nan")),
        **info, **extra,
    }
    undeclared = (set(info) | set(extra)) - {"_series"} - set(domain.METRICS)
    if undeclared:
        raise ValueError(f"domain {cond['env_domain']} reports {', '.join(sorted(undeclared))} "
                         "without declaring it in its METRICS")
    if len(rewards):
        summary.update(curve_metrics(rewards))
    summary["wall_seconds"] = time.perf_counter() - t0
    return rewards, summary, new


# ------------------------------------------------------------------ a task on a worker
def _task(cond: dict, seed: int, trained=None, budget=None, commit=None, rid=None,
          tag=None) -> dict:
    """One run on a worker, returned whole for the driver to store: its thinned curve,
    summary and series, and the agent it trained (its training cache file's bytes,
    trained_bytes), if it trained one.
    ``trained``: the run's trained agent as plain arrays, if the driver has it; ``rid`` None:
    a pilot's or a warm-up's run, whose summary alone is wanted; ``tag``: handed back."""
    t0 = time.perf_counter()
    rewards, summary, new = compute(cond, seed, None if trained is None else _agent(trained),
                                    budget)
    out = {"tag": tag, "rid": rid, "summary": summary, "new_training": new}
    if rid is not None:
        series = summary.pop("_series", {})
        extra_steps = [at for at, _ in series.values()]
        out["steps"], out["cumulative"] = thin_curve(rewards, cond["curve_points"], summary,
                                                     extra_steps)
        summary.update({k: cond[k] for k in ("figure", "method", "learner", "variant",
                                             "config_variant", "config_hash")})
        summary.update(git_commit=commit, run_id=rid)
        out["series"] = series  # the driver encodes the run's files: pandas costs 80 MB a worker
    out["seconds"] = time.perf_counter() - t0
    return out


def _plain_agent(trained):
    """A trained agent as plain arrays: (its fields' arrays, info). A StructRef proxy does not
    cross processes, and building one costs a compiled constructor the driver need not load."""
    if trained is None:
        return None
    ak, info = trained
    return {name: np.asarray(getattr(ak, name))
            for name in alg.AgentKnowledge.FIELDS}, dict(info)


def _agent(plain):
    arrays, info = plain
    return alg.AgentKnowledge(**arrays), info


# Rough speeds (steps per second on one core of this project's 2-core machine, from make bench)
# by (family, learner, kind of method): they order the runs, longest first, and weigh the
# runs left in the ETA (Progress measures each kind's real speed). They change no result.
SPEEDS = {("grid", "q_learning", "plain"): 25e6, ("grid", "q_learning", "prediction"): 10e6,
          ("grid", "model_based", "plain"): 5e6, ("grid", "model_based", "prediction"): 3e6,
          ("grid", "model_based", "noisy"): 0.2e6, ("network", "q_learning", "plain"): 5e6,
          ("network", "q_learning", "prediction"): 0.25e6}
# The robot's actions per second, and the share of its training's cap (train_steps) that its 10
# solves take: make bench's robot run, 9,784 actions in 1.15 s, 2,584 of them training of 72,000.
ROBOT_SPEED, ROBOT_TRAINING_SHARE = 8500.0, 0.04
DEFAULT_SPEED = 5e6


def cost_kind(cond: dict) -> tuple:
    """The kind of run whose speed SPEEDS states: (family, learner, plain|prediction|noisy)."""
    p = cond["params"]
    kind = ("noisy" if p["error_rate"] > 0 and cond["learner"] == "model_based" else
            "prediction" if p["method"] == PREDICTION else "plain")
    return cond["env_family"], cond["learner"], kind


def expected_seconds(cond: dict) -> float:
    """A run's rough cost in seconds (see SPEEDS)."""
    family, _, kind = cost_kind(cond)
    speed = ROBOT_SPEED if family == "robot" else SPEEDS.get(
        (family, cond["learner"], kind), SPEEDS.get((family, cond["learner"], "plain"),
                                                    DEFAULT_SPEED))
    # a noisy run's training is the one its sweep's runs share (trained_agent)
    train = (0 if kind == "noisy" else
             ROBOT_TRAINING_SHARE if family == "robot" else 1) * cond["train_steps"]
    steps = cond["steps"] + train
    return steps / speed + 0.005


def _tiny(cond: dict) -> dict:
    """A five-step run of the condition's kernels: a control's budget set, not measured (its
    pilot's runs are full-length)."""
    tiny = {k: v for k, v in cond.items() if k != "pilot"}
    if "pilot" in cond:
        tiny["params"] = {**cond["params"], "matched_backups": 1.0}
    return {**tiny, "train_steps": 5, "steps": 5}


def _warm_up(conds: list, label: str, stream) -> None:
    """The first time a kernel is needed (a marker per kernel in numba's cache, whose folder
    is one per version and place of the code: predtransfer/__init__.py), one tiny run of it,
    the kernels compiled on the workers side by side, so no run compiles; said when it
    happens. Otherwise nothing: the workers load the kernels from the cache as they start."""
    missing = {}
    for cond in conds:
        key = (cond["env_family"], *alg.kernel_key(alg.Params(**cond["params"])),
               *envs.member(envs.of(cond), "stochastic")(cond))
        marker = Path(os.environ.get("NUMBA_CACHE_DIR", ".")) / (
            "warm-" + hashlib.sha1(repr(key).encode()).hexdigest()[:12])
        if not marker.exists():
            missing.setdefault(marker, cond)
    if not missing:
        return
    t0 = time.perf_counter()
    print(f"[{label}] compiling {len(missing)} kernel{'s' * (len(missing) != 1)} (once per "
          "version and place of the code; up to a minute or two) ...", file=sys.stderr,
          flush=True)
    for _ in stream(delayed(_task)(_tiny(cond), 0) for cond in missing.values()):
        pass
    print(f"[{label}] kernels ready in {time.perf_counter() - t0:.0f} s", file=sys.stderr,
          flush=True)
    for marker in missing:
        with contextlib.suppress(OSError):
            marker.touch()


class Interrupted(KeyboardInterrupt):
    """Ctrl-C during a figure's runs: how many of its runs are stored (each run is stored
    whole as it ends, so a rerun resumes from them)."""

    def __init__(self, figure: str, stored: int, total: int):
        super().__init__(figure, stored, total)
        self.figure, self.stored, self.total = figure, stored, total


class Progress:
    """Runs done of total, elapsed time and an ETA from the runs measured so far in this
    command, by tqdm: a bar on a terminal; when stderr is a file or a pipe, tqdm's line (no
    carriage returns) every PLAIN_EVERY_S seconds and at the end.

    The ETA: each run left is costed at its expected seconds (expected_seconds) times what runs
    of its kind (family, learner, kind of method) have taken here against their expected
    seconds (before any of its kind ends: the median of the kinds' ratios, so one kind whose
    rough speed is far off does not set every other's), and the sum is scaled by the elapsed
    time per second of measured run (so the workers' parallelism is measured too)."""

    PLAIN_EVERY_S = 15.0
    BAR = "{desc} {bar} {n_fmt}/{total_fmt} runs [{elapsed}{postfix}]"
    LINE = "{desc} {n_fmt}/{total_fmt} runs, {elapsed} elapsed{postfix}"

    def __init__(self, label, total, done, tasks):
        """``tasks``: (kind, expected seconds) of each run to do."""
        self.label, self.total, self.done = label, total, done
        self.left, self.expected, self.measured = {}, {}, {}
        for kind, expected in tasks:
            self.left[kind] = self.left.get(kind, 0.0) + expected
        self.t0 = self.last_plain = time.perf_counter()
        self.bar = None
        if sys.stderr.isatty():
            self.bar = tqdm(total=total, initial=done, desc=f"[{label}]", unit="run",
                            file=sys.stderr, bar_format=self.BAR)
        else:
            self._plain()

    def eta(self) -> str:
        elapsed = time.perf_counter() - self.t0
        measured = sum(self.measured.values())
        if self.done >= self.total:
            return "0 s"
        if measured <= 0 or elapsed < 1.0:
            return "estimating"
        ratios = {k: self.measured[k] / e for k, e in self.expected.items() if e > 0}
        typical = float(np.median(list(ratios.values())))
        left = sum(cost * ratios.get(k, typical) for k, cost in self.left.items())
        return f"{elapsed / measured * left:,.0f} s"

    def _plain(self):
        print(tqdm.format_meter(self.done, self.total, time.perf_counter() - self.t0,
                                prefix=f"[{self.label}]", bar_format=self.LINE,
                                postfix=f"ETA {self.eta()}"), file=sys.stderr, flush=True)
        self.last_plain = time.perf_counter()

    def update(self, kind, expected: float, seconds: float):
        """One run of ``kind`` ended, expected to take ``expected`` s, measured ``seconds``."""
        self.done += 1
        self.left[kind] -= expected
        self.expected[kind] = self.expected.get(kind, 0.0) + expected
        self.measured[kind] = self.measured.get(kind, 0.0) + seconds
        if self.bar is not None:
            self.bar.set_postfix_str(f"ETA {self.eta()}", refresh=False)
            self.bar.update(1)
        elif (time.perf_counter() - self.last_plain >= self.PLAIN_EVERY_S
              or self.done == self.total):
            self._plain()

    def close(self):
        if self.bar is not None:
            self.bar.close()


def _older_commits(directory, run_ids, commit: str) -> set:
    """The other code versions (git commits) that made some of these stored runs."""
    commits = {row["git_commit"] for row in store.summary_records(directory, run_ids)}
    return commits - {commit}


def _copied_from_elsewhere(cfg, directory: Path, missing: list, commit: str) -> set:
    """The runs of ``missing`` copied from the runs folders of this figure in the results
    folders ``run.reuse_from`` names (store.copy_run): only runs made by this very commit of a
    clean checkout, whose same run id means the same numbers (the runs are deterministic), so
    a checkout being edited never takes another's results for its own."""
    if not missing or commit == "unknown" or commit.endswith("-dirty"):
        return set()
    here = directory.resolve()
    sources = sorted({store.runs_dir(root, cfg.figure.name).resolve()
                      for pattern in cfg.run.reuse_from for root in glob.glob(pattern)} - {here})
    sources = [d for d in sources if d.is_dir()]
    copied, by_source = set(), {}
    for rid in missing:
        for source in sources:
            if store.copy_run(source, directory, rid, commit):
                copied.add(rid)
                by_source[source] = by_source.get(source, 0) + 1
                break
    for source, n in by_source.items():
        print(f"[{cfg.figure.name}] {n} run{'s' * (n != 1)} copied from {source} (same run "
              "ids, this commit)", flush=True)
    return copied



class _Figure:
    """One figure's share of a stream of runs: its runs folder, run ids, and the runs of it
    that are stored (or copied) already."""

    def __init__(self, cfg, commit: str):
        self.cfg, self.label = cfg, cfg.figure.name
        conds = conditions.conditions(cfg)
        self.directory = store.runs_dir(cfg.run.results_dir, cfg.figure.name)
        self.cache_dir = store.training_cache_dir(cfg.run.results_dir)
        self.tasks = [(c, s) for c in conds for s in range(c["n_seeds"])]
        self.ids = [conditions.run_id(c, s) for c, s in self.tasks]
        for folder in (self.directory, *self.cache_dir.glob("**/")):  # left by a killed writer
            store.remove_partial_files(folder)
        if cfg.run.recompute:
            store.remove_runs(self.directory, self.ids)
        stored = set()
        for rid in self.ids:
            problem = store.run_problem(self.directory, rid)
            if problem is None:
                stored.add(rid)
            elif problem != "not stored":
                print(f"[{self.label}] damaged stored run, recomputing it: {problem}",
                      file=sys.stderr)
                store.remove_runs(self.directory, [rid])
        if not cfg.run.recompute:
            stored |= _copied_from_elsewhere(cfg, self.directory,
                                             [r for r in self.ids if r not in stored], commit)
        self.stored = stored
        older = _older_commits(self.directory, [r for r in self.ids if r in stored], commit)
        if older:
            print(f"[{self.label}] note: some stored runs were made by other code versions "
                  f"({', '.join(sorted(c[:12] for c in older))}); run.recompute=true reruns "
                  "them")

    def todo(self) -> list:
        return [(c, s, rid) for (c, s), rid in zip(self.tasks, self.ids)
                if rid not in self.stored]


def _training_path(cond: dict, seed: int, cache_dir, budget) -> Path:
    _, p_train, train_seed, _ = run_params(cond, seed, budget)
    return Path(cache_dir) / f"{training_key(cond, p_train, train_seed)}.npz"


def _calls(tasks, budgets: dict, commit: str, paths: dict):
    """joblib's delayed call of each task (tag, cond, seed, cache_dir, rid), made as joblib
    dispatches it, so a trained agent stored by an earlier run is handed over loaded (the
    worker does not train it again); ``paths``: each tag's training cache file, filled here."""
    for tag, cond, seed, cache_dir, rid in tasks:
        budget = budgets.get((str(cache_dir), pilot_key(cond))) if "pilot" in cond else None
        paths[tag] = path = _training_path(cond, seed, cache_dir, budget)
        trained = load_trained(path)
        yield delayed(_task)(cond, seed, trained, budget, commit, rid, tag)


def _keep_training(out: dict, paths: dict) -> None:
    """Store the agent a worker trained, unless it is stored already."""
    if out["new_training"] is not None:
        path = paths.pop(out["tag"])
        if not path.exists():
            store_trained_bytes(path, out["new_training"])


class _Pilots:
    """The budgets of the compute-matched controls among a stream's runs (matched_budget):
    those stored already, and the pilot runs of the others, which go first in the stream.
    A control whose budget is not known yet is held back while the runs that need no budget
    keep the workers busy (ordered), so the pilots are no barrier; the budget is stored as
    its pilot's last run ends (add). {(cache folder, pilot key): budget or None} in
    ``budgets``."""

    def __init__(self, todo: list):
        self.budgets, self.missing = {}, {}
        for cond, _, _, fig in todo:
            if "pilot" in cond:
                key = (str(fig.cache_dir), pilot_key(cond))
                if key not in self.budgets:
                    self.budgets[key] = stored_budget(cond, fig.cache_dir)
                    if self.budgets[key] is None:
                        self.missing[key] = (cond, fig.cache_dir)
        self.work = {key: [] for key in self.missing}
        self.tasks = [((key, seed), cond["pilot"], seed, cache_dir, None)
                      for key, (cond, cache_dir) in self.missing.items()
                      for seed in range(cond["pilot"]["n_seeds"])]

    @staticmethod
    def _key(task):
        """The budget a task needs (its key in ``budgets``), or None."""
        _, cond, _, cache_dir, _ = task
        return (str(cache_dir), pilot_key(cond)) if "pilot" in cond else None

    def add(self, out: dict) -> None:
        """One pilot run ended (its tag: (key, seed)); once all its seeds have, the budget."""
        key, seed = out["tag"]
        cond, cache_dir = self.missing[key]
        self.work[key].append((seed, pilot_work(cond, out["summary"])))
        if len(self.work[key]) == cond["pilot"]["n_seeds"]:
            self.budgets[key] = store_budget(cond, cache_dir,
                                             [w for _, w in sorted(self.work[key])])

    def results(self, stream, tasks: list, commit: str, paths: dict):
        """The results of ``tasks`` (the pilots' first) through ``stream``, as they end: one
        stream, and a second for the controls whose pilots ended after every other task had
        gone to a worker."""
        held = []
        yield from stream(_calls(self.ordered(tasks, held), self.budgets, commit, paths))
        if held:
            yield from stream(_calls(held, self.budgets, commit, paths))

    def ordered(self, tasks: list, held: list):
        """``tasks`` in their order, but each control whose budget is not known yet held
        back until it is; those still held when every other task has gone are left in
        ``held``, for a stream of their own once the pilots have ended. (joblib draws the
        tasks from this generator in its callback thread, as runs end, while the driver's
        thread sets the budgets: it never waits for one, which would stop the stream.)"""
        waiting = {}  # budget key -> its controls held back, in their order
        for task in tasks:
            yield from self._released(waiting)
            key = self._key(task)
            if key is None or self.budgets[key] is not None:
                yield task
            else:
                waiting.setdefault(key, []).append(task)
        yield from self._released(waiting)
        held.extend(task for key in waiting for task in waiting[key])

    def _released(self, waiting: dict) -> list:
        """The held controls whose budget is known now, taken out of ``waiting``."""
        return [task for key in [k for k in waiting if self.budgets[k] is not None]
                for task in waiting.pop(key)]


def run_figure(cfg) -> list:
    """Run every (condition, seed) of the figure not yet stored; returns the run ids."""
    return run_figures([cfg])[0]


def run_figures(cfgs: list, label: str = None) -> list:
    """Run every (condition, seed) of these figures' configs not yet stored, as one stream of
    runs over one pool of workers (the first config's run.jobs, run.backend, run.address),
    longest first across the figures, with one progress line; a run two of them share is run
    once. Writes each figure's manifest; returns each one's run ids."""
    if not cfgs:
        return []
    commit = store.git_commit()
    figures = [_Figure(cfg, commit) for cfg in cfgs]
    label = label or ", ".join(dict.fromkeys(f.label for f in figures))
    todo, total = {}, {}  # (runs folder, run id) -> the task; -> whether it is stored
    for fig in figures:
        for rid in fig.ids:
            total[fig.directory, rid] = rid in fig.stored
        for cond, seed, rid in fig.todo():
            todo.setdefault((fig.directory, rid), (cond, seed, rid, fig))
    done = sum(total.values())
    t0 = time.perf_counter()
    if todo:
        run = cfgs[0].run
        with pool.pool(run.jobs, run.backend, run.address) as stream:
            _warm_up([c for c, _, _, _ in todo.values()], label, stream)
            # Longest runs first, so the workers finish together (the order changes no result);
            # the pilots of the controls' budgets before them all.
            ordered = sorted(todo.values(), key=lambda t: expected_seconds(t[0]), reverse=True)
            pilots = _Pilots(ordered)
            if pilots.tasks:
                print(f"[{label}] measuring {len(pilots.missing)} compute-matched budget"
                      f"{'s' * (len(pilots.missing) != 1)}: {len(pilots.tasks)} pilot runs, "
                      "counted among the runs below", flush=True)
            tasks = pilots.tasks + [((str(fig.directory), rid), c, s, fig.cache_dir, rid)
                                    for c, s, rid, fig in ordered]
            cost = {tag: (cost_kind(c), expected_seconds(c)) for tag, c, *_ in tasks}
            t0 = time.perf_counter()  # the ETA counts runs, not the one-off compilation
            progress = Progress(label, len(total) + len(pilots.tasks), done,
                                [cost[tag] for tag, *_ in tasks])
            paths, directories = {}, {str(fig.directory): fig.directory for fig in figures}
            try:
                for out in pilots.results(stream, tasks, commit, paths):
                    _keep_training(out, paths)
                    if out["rid"] is None:
                        pilots.add(out)
                    else:
                        directory = directories[out["tag"][0]]
                        store.write_run(directory, out["rid"], out["steps"], out["cumulative"],
                                        out["summary"], out["series"],
                                        list(envs.of(todo[directory, out["rid"]][0]).METRICS))
                        done += 1
                    progress.update(*cost[out["tag"]], out["seconds"])
            except KeyboardInterrupt:
                raise Interrupted(label, done, len(total)) from None
            progress.close()
    for fig in figures:
        store.write_manifest(fig.directory, fig.ids,
                             OmegaConf.to_container(fig.cfg, resolve=True))
    where = figures[0].directory if len(figures) == 1 else f"{len(figures)} figures"
    print(f"[{label}] {len(total)} runs ({len(total) - len(todo)} already stored, "
          f"{len(todo)} run) in {time.perf_counter() - t0:.1f} s -> {where}")
    return [fig.ids for fig in figures]
