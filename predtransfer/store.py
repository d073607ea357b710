"""Results on disk: parquet, long format, one pair of files per run, written atomically.

results/runs/<figure>/<run_id>.curve.parquet    step, cumulative_reward (+ condition columns)
results/runs/<figure>/<run_id>.summary.parquet  one row: condition, metrics, provenance
results/runs/<figure>/manifest.json             the run ids of the figure's latest config
results/summary.parquet                          every manifest's summary rows
results/cache/training/<key>.npz                 trained agents, reused across figures

A run's files are written to a temporary name and renamed, so a killed run leaves no half file
and a rerun skips runs already stored (a run id is the config hash and the seed).
"""
import json
import os
import subprocess
from pathlib import Path

import pandas as pd

CONDITION_COLUMNS = ["figure", "env", "method", "learner", "variant", "config_variant"]
SUMMARY_COLUMNS = CONDITION_COLUMNS + [
    "seed", "cost_of_learning", "step_of_minimum", "zero_crossing_step", "convergence_step",
    "asymptotic_slope", "final_cumulative_reward", "updates_per_step", "predictions_per_step",
    "backups_per_step",
    # robot (Section III-B): length of training, beacon touches in training and test, and the
    # accuracy of the predictions made in the test
    "training_actions", "training_solves", "test_solves", "prediction_accuracy",
    # network (Section III-C): expected reward per transmission of the final greedy policy and
    # of the optimal one (value iteration), and the gap between them
    "greedy_reward_per_step", "optimal_reward_per_step", "gap_to_optimal",
    "wall_seconds", "config_hash", "git_commit", "run_id"]


def git_commit() -> str:
    """The checkout's commit, with -dirty if it has uncommitted changes; 'unknown' outside git."""
    root = Path(__file__).resolve().parent.parent
    try:
        head = subprocess.run(["git", "rev-parse", "HEAD"], cwd=root, capture_output=True,
                              text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"],
                               cwd=root, capture_output=True, text=True).stdout.strip()
        return head + ("-dirty" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def runs_dir(results_dir, figure) -> Path:
    return Path(results_dir) / "runs" / figure


def training_cache_dir(results_dir) -> Path:
    """Trained agent-centric knowledge, shared by the figures (experiment.trained_agent)."""
    return Path(results_dir) / "cache" / "training"


def atomic_write(path: Path, write) -> None:
    """``write(tmp_path)`` to a hidden temporary name beside ``path``, then rename it into place,
    so a killed writer leaves no half file (remove_partial_files cleans the temporary)."""
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    write(tmp)
    os.replace(tmp, path)


def _atomic_write_parquet(df: pd.DataFrame, path: Path) -> None:
    atomic_write(path, lambda tmp: df.to_parquet(tmp, index=False))


def _atomic_write_text(text: str, path: Path) -> None:
    atomic_write(path, lambda tmp: tmp.write_text(text))


def run_files(directory: Path, rid: str):
    return directory / f"{rid}.curve.parquet", directory / f"{rid}.summary.parquet"


def is_stored(directory: Path, rid: str) -> bool:
    return all(p.exists() for p in run_files(directory, rid))


def read_summary(directory: Path, rid: str) -> dict:
    return pd.read_parquet(run_files(directory, rid)[1]).iloc[0].to_dict()


def remove_partial_files(directory: Path) -> None:
    """Delete temporary files a killed writer left behind (never a finished run's files).

    Only one sweep may write into a results directory at a time."""
    for tmp in Path(directory).glob(".*.tmp"):
        tmp.unlink(missing_ok=True)


def remove_runs(directory: Path, run_ids) -> None:
    """Forget stored runs so they are recomputed (``run.recompute=true``)."""
    for rid in run_ids:
        for path in reversed(run_files(directory, rid)):  # summary first: it marks a whole run
            path.unlink(missing_ok=True)


def write_run(directory: Path, rid: str, steps, cumulative, summary: dict,
              series: dict = None) -> None:
    """``series``: {name: (steps, values)} measured at some of ``steps`` (e.g. the network's
    greedy-policy value), stored as a column of the curve, empty at the other steps."""
    directory.mkdir(parents=True, exist_ok=True)
    curve_path, summary_path = run_files(directory, rid)
    cond = {k: summary[k] for k in CONDITION_COLUMNS + ["seed"]}
    curve = pd.DataFrame({**cond, "step": steps, "cumulative_reward": cumulative})
    for name, (at, values) in (series or {}).items():
        curve[name] = pd.Series(values, index=at).reindex(curve["step"]).to_numpy()
    _atomic_write_parquet(curve, curve_path)
    row = pd.DataFrame([{k: summary.get(k) for k in SUMMARY_COLUMNS}])
    row["zero_crossing_step"] = row["zero_crossing_step"].astype("Int64")
    _atomic_write_parquet(row, summary_path)  # written last: its presence marks a whole run


def write_manifest(directory: Path, run_ids: list, config: dict) -> None:
    directory.mkdir(parents=True, exist_ok=True)
    _atomic_write_text(json.dumps({"run_ids": run_ids, "config": config}, indent=1),
                       directory / "manifest.json")


def manifest_run_ids(directory: Path) -> list:
    path = directory / "manifest.json"
    return json.loads(path.read_text())["run_ids"] if path.exists() else []


def load_summary(directory: Path) -> pd.DataFrame:
    ids = manifest_run_ids(directory)
    if not ids:
        return pd.DataFrame(columns=SUMMARY_COLUMNS)
    return pd.concat([pd.read_parquet(run_files(directory, r)[1]) for r in ids],
                     ignore_index=True)


def load_curves(directory: Path) -> pd.DataFrame:
    ids = manifest_run_ids(directory)
    return pd.concat([pd.read_parquet(run_files(directory, r)[0]) for r in ids],
                     ignore_index=True)


def figures_stored(results_dir) -> list:
    root = Path(results_dir) / "runs"
    return sorted(p.parent.name for p in root.glob("*/manifest.json"))


def write_summary(results_dir) -> pd.DataFrame:
    """results/summary.parquet: the summary rows of every figure's manifest."""
    frames = [load_summary(runs_dir(results_dir, f)) for f in figures_stored(results_dir)]
    frames = [f for f in frames if len(f)]
    df = pd.concat(frames, ignore_index=True) if frames else pd.DataFrame(columns=SUMMARY_COLUMNS)
    Path(results_dir).mkdir(parents=True, exist_ok=True)
    _atomic_write_parquet(df, Path(results_dir) / "summary.parquet")
    return df


def manifest_config(directory: Path) -> dict:
    """The resolved config the figure's latest runs were made with."""
    return json.loads((directory / "manifest.json").read_text())["config"]
