"""One run (train, then test), and a figure's runs (condition x seed) fanned out over the cores
with joblib and stored.

Determinism: every run's random streams come from its seed index alone (core/seeding.py) and
each kernel seeds numba's generator at the start of each task, so results are bit-identical
with any number of jobs. Compilation: one small warm-up run per compiled kernel fills numba's
on-disk cache before the runs start, so no run compiles; the first time, the joblib workers
compile the kernels side by side (jit.py makes numba's cache safe for that).
"""
import contextlib
import ctypes
import glob
import hashlib
import io
import json
import os
import signal
import sys
import threading
import time
from pathlib import Path

import numpy as np
from joblib import Parallel, delayed
from omegaconf import OmegaConf
from tqdm import tqdm

from .. import envs, learners
from ..core import algorithm as alg
from ..core.methods import PREDICTION
from ..core.metrics import curve_metrics, thin_curve
from ..core.predicates import CONFIDENT, KWIK
from ..core.seeding import phase_seeds
from . import conditions, store


# ----------------------------------------------------------------------------------- a run
def trained_agent(cond: dict, p_train, train_seed: int, cache_dir=None):
    """(agent-centric knowledge after the training task, facts about the training).

    The test environment plays no part. Figs. 3-6 train the same agents (same parameters,
    training map and seed) before different test maps, so with ``cache_dir`` the result is
    stored once under a hash of everything that shapes it and loaded after: the paper's
    protocol of one trained agent meeting each test map. Loading gives the very arrays training
    would (tested).
    """
    domain = envs.of(cond)
    keyed = {k: cond[k] for k in ("env_family", "env", "q_init", "sf_q_init", "max_successors",
                                  "max_predecessors", "mlp", "train_steps")}
    keyed.update(params=conditions.hashed_params(p_train._asdict()), train_seed=train_seed,
                 version=conditions.RESULTS_VERSION,
                 train_text=domain.env_texts(cond)[:1])
    key = hashlib.sha1(json.dumps(keyed, sort_keys=True).encode()).hexdigest()[:16]
    path = Path(cache_dir) / f"{key}.npz" if cache_dir is not None else None
    if path is not None and path.exists():
        loaded = _load_trained(path)
        if loaded is not None:
            return loaded
    ak, info = domain.train(cond, p_train, train_seed)
    if path is not None:
        path.parent.mkdir(parents=True, exist_ok=True)
        arrays = {name: getattr(ak, name) for name in alg.AgentKnowledge.FIELDS}
        arrays.update({f"info_{k}": np.asarray(v) for k, v in info.items()})
        store.atomic_write(path, lambda tmp: tmp.write_bytes(_npz_bytes(arrays)))
    return ak, info


def _load_trained(path: Path):
    """(agent-centric knowledge, info) from a cache file, or None if it is damaged (reported in
    one line and removed, so the agent is trained again). The zip's CRCs are checked as each
    array is read: a truncated or altered file cannot half-load."""
    try:
        with np.load(path) as stored:
            # made before a field existed: trained again, without a word
            stale = bool(set(alg.AgentKnowledge.FIELDS) - set(stored.files))
            if not stale:
                ak = alg.AgentKnowledge(**{f: np.array(stored[f])
                                           for f in alg.AgentKnowledge.FIELDS})
                info = {k[len("info_"):]: stored[k].item() for k in stored.files
                        if k.startswith("info_")}
        if stale:
            path.unlink(missing_ok=True)
            return None
        return ak, info
    except Exception as e:  # any failure to read it back: zipfile, numpy, a missing field
        print(f"damaged training cache {path} ({type(e).__name__}: {str(e)[:80]}): "
              "training again", file=sys.stderr)
        path.unlink(missing_ok=True)
        return None


def _npz_bytes(arrays: dict) -> bytes:
    buffer = io.BytesIO()
    np.savez(buffer, **arrays)
    return buffer.getvalue()


_BUDGETS = {}  # matched_budget's, by pilot, in this process


def matched_budget(cond: dict, cache_dir=None) -> float:
    """The work a step a compute-matched control spends (learners/: COMPUTE_MATCHED): its
    pilot's, transfer by prediction's mean over the pilot's seeds (seeds of their own, run
    before the control's scored runs: conditions.PILOT_ROOT), in the kind of work the
    learner's control matches (COMPUTE). Stored once per pilot under ``cache_dir``, as trained
    agents are (a control's seeds share it); the pilot is deterministic, so two workers that
    measure it at once write the same number."""
    pilot = cond["pilot"]
    key = f"{pilot['config_hash']}-n{pilot['n_seeds']}"
    if key in _BUDGETS:
        return _BUDGETS[key]
    path = Path(cache_dir) / "pilot" / f"{key}.json" if cache_dir is not None else None
    budget = None
    if path is not None and path.exists():
        with contextlib.suppress(ValueError, KeyError, OSError):
            budget = float(json.loads(path.read_text())["budget"])
    if budget is None:
        kind = learners.LEARNERS[cond["learner"]].COMPUTE
        per_seed = []
        for seed in range(pilot["n_seeds"]):
            summary = run_one(pilot, seed, cache_dir)[1]
            work = learners.LEARNERS[pilot["learner"]].work(
                summary["updates_per_step"], summary["predictions_per_step"],
                summary["backups_per_step"])
            per_seed.append(float(work[kind]))
        budget = float(np.mean(per_seed))
        if path is not None:
            path.parent.mkdir(parents=True, exist_ok=True)
            text = json.dumps({"budget": budget, "per_seed": per_seed, "kind": kind})
            store.atomic_write(path, lambda tmp: tmp.write_text(text))
    _BUDGETS[key] = budget
    return budget


def run_one(cond: dict, seed: int, cache_dir=None):
    """Train in the training environment, then learn the test one; returns (test rewards,
    summary).

    Environment-centric knowledge is cleared at the task change; agent-centric knowledge is
    kept. ``cache_dir``: where trained agents are stored for reuse (see trained_agent).
    """
    t0 = time.perf_counter()
    p = alg.Params(**cond["params"])
    if "pilot" in cond:  # a compute-matched control: the budget its pilot measured
        p = p._replace(matched_backups=matched_budget(cond, cache_dir))
    train_seed, test_seed = phase_seeds(cond["root_seed"], seed)
    # Fig. 6 "replaces the agent-centric system" by the noisy perfect predictor in the test
    # map; the agent is trained as the prediction method is (which gives the predicate its
    # T_a counts), so its training is the very one of the Figs. 3-5 prediction runs.
    p_train = (alg.Params(**conditions.shaping_params(p._replace(oracle=False)._asdict()))
               if p.oracle
               else p)
    ak, info = trained_agent(cond, p_train, train_seed, cache_dir)
    # sensing errors (the sensing_prediction method's variants) are the training task's alone
    domain = envs.of(cond)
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
    return rewards, summary


# A worker never outlives the process that started it (a kill -9 of the main process would
# otherwise leave its workers computing, some 300 MB each): on Linux the kernel kills it when
# its parent dies (prctl's PR_SET_PDEATHSIG); elsewhere a thread polls the parent every
# WATCH_EVERY_S (a numba kernel holds the GIL, so the thread is only as prompt as the kernel's
# return). And a worker ignores Ctrl-C: the terminal sends it to the whole process group, and
# a worker interrupted mid-task or mid-wait would print its own traceback; the main process
# stops in one line and joblib then ends the workers.
PR_SET_PDEATHSIG = 1
WATCH_EVERY_S = 1.0


def _start_worker(main_pid: int) -> None:
    """joblib's initializer of each worker process of the main process ``main_pid``."""
    if os.getpid() == main_pid:
        return  # not a worker: joblib ran the tasks in the main process
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    with contextlib.suppress(OSError, AttributeError):
        ctypes.CDLL(None, use_errno=True).prctl(PR_SET_PDEATHSIG, signal.SIGKILL)

    def watch():
        while os.getppid() == main_pid:
            time.sleep(WATCH_EVERY_S)
        os._exit(1)
    threading.Thread(target=watch, daemon=True, name="parent-watchdog").start()


def workers(jobs: int, **kwargs) -> Parallel:
    """joblib's Parallel over ``jobs`` worker processes, each started by _start_worker (the
    same initializer every time, so joblib reuses its workers from one call to the next)."""
    return Parallel(n_jobs=jobs, initializer=_start_worker, initargs=(os.getpid(),), **kwargs)


def _run_and_store(cond: dict, seed: int, directory, cache_dir, commit: str) -> tuple:
    """Run and store one run unless it is stored; (its run id, the seconds it took here)."""
    t0 = time.perf_counter()
    rid = conditions.run_id(cond, seed)
    if store.is_stored(directory, rid):
        return rid, time.perf_counter() - t0
    rewards, summary = run_one(cond, seed, cache_dir)
    series = summary.pop("_series", {})
    extra_steps = [at for at, _ in series.values()]
    steps, cumulative = thin_curve(rewards, cond["curve_points"], summary, extra_steps)
    summary.update({k: cond[k] for k in ("figure", "method", "learner", "variant",
                                         "config_variant", "config_hash")})
    summary.update(git_commit=commit, run_id=rid)
    store.write_run(directory, rid, steps, cumulative, summary, series,
                    list(envs.of(cond).METRICS))
    return rid, time.perf_counter() - t0


# Rough speeds (steps per second on one core of this project's 2-core machine, from make bench)
# by (family, learner, kind of method): they order the runs, longest first, and weigh the
# runs left in the ETA (Progress measures each kind's real speed). They change no result.
SPEEDS = {("grid", "q_learning", "plain"): 25e6, ("grid", "q_learning", "prediction"): 10e6,
          ("grid", "model_based", "plain"): 5e6, ("grid", "model_based", "prediction"): 3e6,
          ("grid", "model_based", "noisy"): 0.2e6, ("network", "q_learning", "plain"): 5e6,
          ("network", "q_learning", "prediction"): 0.25e6}
ROBOT_SPEED = 3500.0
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
    steps = cond["steps"] + (cond["train_steps"] if kind != "noisy" else 0)
    return steps / speed + 0.005


def _tiny(cond: dict) -> dict:
    """A five-step run of the condition's kernels: a control's budget set, not measured (its
    pilot's runs are full-length)."""
    tiny = {k: v for k, v in cond.items() if k != "pilot"}
    if "pilot" in cond:
        tiny["params"] = {**cond["params"], "matched_backups": 1.0}
    return {**tiny, "train_steps": 5, "steps": 5}


def _warm_up(conds: list, label: str, jobs: int) -> None:
    """One tiny run per compiled kernel before the runs start, so no run compiles; says so
    when it will compile (the first run of this version of the code: a marker in numba's
    cache remembers). Compiling, the joblib workers share the kernels out (jit.py makes
    numba's cache safe for that); else the kernels load here, from the cache."""
    seen = {}
    for cond in conds:
        key = (cond["env_family"], *alg.kernel_key(alg.Params(**cond["params"])))
        seen.setdefault(key, cond)
    marker = Path(os.environ.get("NUMBA_CACHE_DIR", ".")) / (
        "warm-" + hashlib.sha1(repr(sorted(seen)).encode()).hexdigest()[:12])
    t0 = time.perf_counter()
    if not marker.exists():
        print(f"[{label}] compiling {len(seen)} kernel{'s' * (len(seen) != 1)} (once per "
              "version of the code; "
              "up to a minute or two) ...", file=sys.stderr, flush=True)
    tiny = [_tiny(cond) for cond in seen.values()]
    if not marker.exists() and jobs != 1 and len(tiny) > 1:
        workers(jobs)(delayed(run_one)(cond, 0) for cond in tiny)
    else:
        for cond in tiny:
            run_one(cond, 0)
    if not marker.exists():
        print(f"[{label}] kernels ready in {time.perf_counter() - t0:.0f} s", file=sys.stderr,
              flush=True)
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
    seconds (before any of its kind ends: all the runs' ratio), and the sum is scaled by the
    elapsed time per second of measured run (so the workers' parallelism is measured too)."""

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
        overall = measured / sum(self.expected.values())
        left = sum(cost * (self.measured[k] / self.expected[k] if self.expected.get(k)
                           else overall) for k, cost in self.left.items())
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


def run_figure(cfg) -> list:
    """Run every (condition, seed) of the figure not yet stored; returns the run ids."""
    conds = conditions.conditions(cfg)
    directory = store.runs_dir(cfg.run.results_dir, cfg.figure.name)
    cache_dir = store.training_cache_dir(cfg.run.results_dir)
    tasks = [(c, s) for c in conds for s in range(c["n_seeds"])]
    ids = [conditions.run_id(c, s) for c, s in tasks]
    for folder in (directory, *cache_dir.glob("**/")):  # left by a run killed while writing
        store.remove_partial_files(folder)
    if cfg.run.recompute:
        store.remove_runs(directory, ids)
    stored = set()
    for rid in ids:
        problem = store.run_problem(directory, rid)
        if problem is None:
            stored.add(rid)
        elif problem != "not stored":
            print(f"[{cfg.figure.name}] damaged stored run, recomputing it: {problem}",
                  file=sys.stderr)
            store.remove_runs(directory, [rid])
    commit = store.git_commit()
    label = cfg.figure.name
    if not cfg.run.recompute:
        stored |= _copied_from_elsewhere(cfg, directory, [r for r in ids if r not in stored],
                                         commit)
    todo = [(c, s) for (c, s), rid in zip(tasks, ids) if rid not in stored]
    older = _older_commits(directory, [rid for rid in ids if rid in stored], commit)
    if older:
        print(f"[{label}] note: some stored runs were made by other code versions "
              f"({', '.join(sorted(c[:12] for c in older))}); run.recompute=true reruns them")
    t0 = time.perf_counter()
    if todo:
        _warm_up([c for c, _ in todo], label, cfg.run.jobs)
        t0 = time.perf_counter()  # the ETA counts runs, not the one-off compilation
        # Longest runs first, so the two workers finish together (the order changes no result).
        todo.sort(key=lambda task: expected_seconds(task[0]), reverse=True)
        cost = {conditions.run_id(c, s): (cost_kind(c), expected_seconds(c)) for c, s in todo}
        progress = Progress(label, len(tasks), len(stored), list(cost.values()))
        results = workers(cfg.run.jobs, return_as="generator_unordered")(
            delayed(_run_and_store)(c, s, directory, cache_dir, commit)
            for c, s in todo)
        finished = 0
        try:
            for rid, seconds in results:
                progress.update(*cost[rid], seconds)
                finished += 1
        except KeyboardInterrupt:
            raise Interrupted(label, len(tasks) - len(todo) + finished, len(tasks)) from None
        progress.close()
    store.write_manifest(directory, ids, OmegaConf.to_container(cfg, resolve=True))
    print(f"[{label}] {len(tasks)} runs ({len(tasks) - len(todo)} already stored, "
          f"{len(todo)} run) in {time.perf_counter() - t0:.1f} s -> {directory}")
    return ids
