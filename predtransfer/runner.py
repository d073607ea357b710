"""Fan a figure's runs (condition x seed) out over the cores with joblib, and store them.

Determinism: every run's random streams come from its seed index alone (experiment.phase_seeds)
and each kernel seeds numba's generator at the start of each task, so results are bit-identical
with any number of jobs. Compilation: one small warm-up run per compiled kernel in the parent
fills numba's on-disk cache before the workers start, so no worker compiles.
"""
import sys
import time

from joblib import Parallel, delayed
from omegaconf import OmegaConf

from . import algorithm as alg
from . import experiment, store
from .methods import PREDICTION
from .metrics import thin_curve


def _run_and_store(cond: dict, seed: int, directory, cache_dir, commit: str) -> str:
    rid = experiment.run_id(cond, seed)
    if store.is_stored(directory, rid):
        return rid
    rewards, summary = experiment.run_one(cond, seed, cache_dir)
    series = summary.pop("_series", {})
    extra_steps = [at for at, _ in series.values()]
    steps, cumulative = thin_curve(rewards, cond["curve_points"], summary, extra_steps)
    summary.update({k: cond[k] for k in ("figure", "method", "learner", "variant",
                                         "config_variant", "config_hash")})
    summary.update(git_commit=commit, run_id=rid)
    store.write_run(directory, rid, steps, cumulative, summary, series)
    return rid


def _expected_cost(task) -> tuple:
    """A rough order of run times: model-based before Q-learning, noisy predictions (whose
    corrupted models keep the sweeps busy) and prediction before the rest."""
    cond, _ = task
    p = cond["params"]
    return (cond["learner"] == "model_based", p["error_rate"], p["method"] == PREDICTION,
            cond["train_steps"] + cond["steps"])


def _warm_up(conds: list) -> None:
    seen = set()
    for cond in conds:
        key = (cond["env_family"], cond["learner"], cond["params"]["method"],
               alg.kernel_predictor(alg.Params(**cond["params"])))
        if key not in seen:
            seen.add(key)
            experiment.run_one({**cond, "train_steps": 5, "steps": 5}, 0)


def _progress(label: str, done: int, total: int, done_before: int, t0: float) -> None:
    """One line, redrawn: runs done of total, elapsed, and an ETA from this session's rate."""
    elapsed = time.perf_counter() - t0
    new = done - done_before
    eta = f"{elapsed / new * (total - done):6.1f} s" if new else "     ?"
    sys.stderr.write(f"\r[{label}] {done}/{total} runs  {elapsed:6.1f} s elapsed  ETA {eta} ")
    sys.stderr.flush()


def _older_commits(directory, run_ids, commit: str) -> set:
    """The other code versions (git commits) that made some of these stored runs."""
    commits = {store.read_summary(directory, rid)["git_commit"] for rid in run_ids}
    return commits - {commit}


def run_figure(cfg) -> list:
    """Run every (condition, seed) of the figure not yet stored; returns the run ids."""
    conds = experiment.conditions(cfg)
    directory = store.runs_dir(cfg.run.results_dir, cfg.figure.name)
    cache_dir = store.training_cache_dir(cfg.run.results_dir)
    tasks = [(c, s) for c in conds for s in range(cfg.run.seeds)]
    ids = [experiment.run_id(c, s) for c, s in tasks]
    store.remove_partial_files(directory)  # left by a run killed while writing
    if cfg.run.recompute:
        store.remove_runs(directory, ids)
    stored = {rid for rid in ids if store.is_stored(directory, rid)}
    todo = [(c, s) for (c, s), rid in zip(tasks, ids) if rid not in stored]
    commit = store.git_commit()
    label = cfg.figure.name
    older = _older_commits(directory, stored, commit)
    if older:
        print(f"[{label}] note: some stored runs were made by other code versions "
              f"({', '.join(sorted(c[:12] for c in older))}); run.recompute=true reruns them")
    t0 = time.perf_counter()
    if todo:
        _warm_up([c for c, _ in todo])
        t0 = time.perf_counter()  # the ETA counts runs, not the one-off compilation
        done = done_before = len(stored)
        _progress(label, done, len(tasks), done_before, t0)
        # Longest runs first, so the two workers finish together (the order changes no result).
        todo.sort(key=_expected_cost, reverse=True)
        results = Parallel(n_jobs=cfg.run.jobs, return_as="generator_unordered")(
            delayed(_run_and_store)(c, s, directory, cache_dir, commit) for c, s in todo)
        for _ in results:
            done += 1
            _progress(label, done, len(tasks), done_before, t0)
        sys.stderr.write("\n")
    store.write_manifest(directory, ids, OmegaConf.to_container(cfg, resolve=True))
    print(f"[{label}] {len(tasks)} runs ({len(tasks) - len(todo)} already stored, "
          f"{len(todo)} run) in {time.perf_counter() - t0:.1f} s -> {directory}")
    return ids
