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

from . import experiment, store
from .metrics import thin_curve


def _run_and_store(cond: dict, seed: int, directory, cache_dir, commit: str) -> str:
    rid = experiment.run_id(cond, seed)
    if store.is_stored(directory, rid):
        return rid
    rewards, summary = experiment.run_one(cond, seed, cache_dir)
    steps, cumulative = thin_curve(rewards, cond["curve_points"])
    summary.update({k: cond[k] for k in ("figure", "method", "learner", "variant",
                                         "config_variant", "config_hash")})
    summary.update(git_commit=commit, run_id=rid)
    store.write_run(directory, rid, steps, cumulative, summary)
    return rid


def _warm_up(conds: list) -> None:
    seen = set()
    for cond in conds:
        key = (cond["learner"], cond["params"]["method"], cond["params"]["oracle"])
        if key not in seen:
            seen.add(key)
            experiment.run_one({**cond, "train_steps": 5, "steps": 5}, 0)


def _progress(label: str, done: int, total: int, t0: float) -> None:
    elapsed = time.perf_counter() - t0
    eta = elapsed / done * (total - done) if done else float("nan")
    sys.stderr.write(f"\r[{label}] {done}/{total} runs  {elapsed:6.1f} s elapsed  "
                     f"ETA {eta:6.1f} s ")
    sys.stderr.flush()


def run_figure(cfg) -> list:
    """Run every (condition, seed) of the figure not yet stored; returns the run ids."""
    conds = experiment.conditions(cfg)
    directory = store.runs_dir(cfg.run.results_dir, cfg.figure.name)
    cache_dir = store.training_cache_dir(cfg.run.results_dir)
    tasks = [(c, s) for c in conds for s in range(cfg.run.seeds)]
    ids = [experiment.run_id(c, s) for c, s in tasks]
    todo = [(c, s) for (c, s), rid in zip(tasks, ids) if not store.is_stored(directory, rid)]
    commit = store.git_commit()
    label = cfg.figure.name
    t0 = time.perf_counter()
    if todo:
        _warm_up([c for c, _ in todo])
        t0 = time.perf_counter()  # the ETA counts runs, not the one-off compilation
        done = len(tasks) - len(todo)
        _progress(label, done, len(tasks), t0)
        results = Parallel(n_jobs=cfg.run.jobs, return_as="generator_unordered")(
            delayed(_run_and_store)(c, s, directory, cache_dir, commit) for c, s in todo)
        for _ in results:
            done += 1
            _progress(label, done, len(tasks), t0)
        sys.stderr.write("\n")
    store.write_manifest(directory, ids, OmegaConf.to_container(cfg, resolve=True))
    print(f"[{label}] {len(tasks)} runs ({len(tasks) - len(todo)} already stored, "
          f"{len(todo)} run) in {time.perf_counter() - t0:.1f} s -> {directory}")
    return ids
