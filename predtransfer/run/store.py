"""Results on disk: parquet, long format, one pair of files per run, written atomically.

results/runs/<figure>/<run_id>.curve.parquet    step, cumulative_reward (+ condition columns)
results/runs/<figure>/<run_id>.summary.parquet  one row: condition, metrics, provenance
results/runs/<figure>/<run_id>.sha256           size and SHA-256 of both, written last
results/runs/<figure>/manifest.json             the run ids of the figure's latest config
results/summary.parquet                          every manifest's summary rows
results/cache/training/<key>.npz                 trained agents, reused across figures
results/.lock                                    held by the one process writing here

A run's files are written to a temporary name and renamed, so a killed run leaves no half file;
its checksum file, written last, marks it whole, and a rerun skips runs stored whole (a run id
is the config hash and the seed). A run whose files do not match their checksums (truncated,
overwritten, edited) is reported in one line and recomputed.
"""
from __future__ import annotations  # pd.DataFrame in signatures, pandas imported on use

import contextlib
import fcntl
import hashlib
import io
import json
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

# pandas and pyarrow are imported by the functions that read or write tables (_tables), so a
# command that only checks its input, or prints --help, starts without them.

from ..errors import InputError
from .conditions import train_steps_of

CONDITION_COLUMNS = ["figure", "env", "method", "learner", "variant", "config_variant"]
# Every run's summary row: its condition, the curve's metrics (core/metrics.py), Algorithm 1's
# work per step, then what its domain measures (each domain's METRICS: envs/__init__.py), then
# provenance.
COMMON_METRICS = [
    "seed", "cost_of_learning", "step_of_minimum", "zero_crossing_step", "convergence_step",
    "asymptotic_slope", "final_cumulative_reward", "updates_per_step", "predictions_per_step",
    "backups_per_step", "contradictions"]
PROVENANCE = ["wall_seconds", "config_hash", "git_commit", "run_id"]



def _tables(*names):
    """pandas (pd), pyarrow (pa) and pyarrow.parquet (pq), imported on first use."""
    import pandas
    import pyarrow
    import pyarrow.parquet
    modules = {"pd": pandas, "pa": pyarrow, "pq": pyarrow.parquet}
    return modules[names[0]] if len(names) == 1 else tuple(modules[n] for n in names)

def summary_columns(domain_metrics=()) -> list:
    """The columns of a run's summary row, with its domain's metrics."""
    return CONDITION_COLUMNS + COMMON_METRICS + list(domain_metrics) + PROVENANCE

CHECKOUT = Path(__file__).resolve().parent.parent.parent
# The committed showcase: figures, tables and reference curves of the full runs. Only the
# commands whose job it is (make figures, make plots, make claims, make reference) write it;
# they say so by setting this variable.
SHOWCASE = CHECKOUT / "results"
SHOWCASE_ENV = "PREDTRANSFER_WRITE_SHOWCASE"


def git_commit(root=CHECKOUT) -> str:
    """The checkout's commit, with -dirty if it has uncommitted changes to anything but
    results/ (which the pipeline itself writes); 'unknown' outside git."""
    try:
        head = subprocess.run(["git", "rev-parse", "HEAD"], cwd=root, capture_output=True,
                              text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no", "--",
                                ".", ":(exclude)results"],
                               cwd=root, capture_output=True, text=True).stdout.strip()
        return head + ("-dirty" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


# The make targets whose job is to write the committed showcase (Makefile: they export
# SHOWCASE_ENV); every other command refuses it.
SHOWCASE_TARGETS = ("figures", "experiments", "plots", "claims", "reference", "bench")


def is_showcase(results_dir) -> bool:
    """Whether results_dir is (or lies inside) the committed showcase of a git checkout."""
    if not (CHECKOUT / ".git").exists():
        return False  # an installed package: no showcase to protect
    target = Path(results_dir).expanduser().resolve()
    return target == SHOWCASE or SHOWCASE in target.parents


def check_results_dir(results_dir, key="run.results_dir") -> None:
    """Raise InputError (one line, before any work) unless results_dir can be written: not the
    committed showcase (unless this command's job is to write it), not the root, the home folder
    or the repository's root, not a file, writable."""
    if is_showcase(results_dir) and os.environ.get(SHOWCASE_ENV) != "1":
        raise InputError(f"{key}={results_dir}", "holds the committed showcase of the full "
                         f"runs, which only make {', '.join(SHOWCASE_TARGETS)} write; use "
                         "another folder (the default is work/)")
    path = Path(results_dir).expanduser()
    resolved = path.resolve()
    for shared, what in ((Path(resolved.anchor), "the file system's root"),
                         (Path.home().resolve(), "the home folder"),
                         (CHECKOUT, "the repository's root")):
        if resolved == shared:
            raise InputError(f"{key}={results_dir}", f"is {what}, where runs/, figures/ and "
                             "summary.parquet would mix with everything else: give a folder "
                             "of its own (the default is work/)")
    existing = next((p for p in (path, *path.parents) if p.exists()), None)
    if existing is not None and not existing.is_dir():
        raise InputError(f"{key}={results_dir}", f"{existing} is a file, not a folder")
    if existing is not None and not os.access(existing, os.W_OK | os.X_OK):
        raise InputError(f"{key}={results_dir}", f"{existing} is not writable")


def name_problem(name) -> str | None:
    """Why ``name`` (a figure's, study's, reading's or pair's name, which becomes a folder or
    a file stem) is not one plain path component, or None: it could otherwise climb out of
    its folder (..), replace it (an absolute path) or reach into another (a separator)."""
    name = str(name)
    if name.strip() in ("", ".", ".."):
        return f"must be a plain name (one folder or file name), got {name!r}"
    bad = next((c for c in ("/", "\\", "\0") if c in name), None)
    if bad is not None:
        return (f"must be a plain name (one folder or file name) without {bad!r}, got "
                f"{name!r}")
    return None


def check_name(name, key) -> None:
    """InputError naming ``key`` unless ``name`` is one plain path component (name_problem)."""
    problem = name_problem(name)
    if problem is not None:
        raise InputError(key, problem)


def check_inside(results_dir, *paths, key="run.results_dir") -> None:
    """InputError unless every path of ``paths`` (under results_dir) stays inside results_dir
    once links are followed: a link in the folder pointing elsewhere would have runs written
    outside it."""
    root = Path(results_dir).expanduser().resolve()
    for path in paths:
        target = Path(path).expanduser().resolve()
        if target != root and root not in target.parents:
            raise InputError(f"{key}={results_dir}", f"{path} leads outside the folder (to "
                             f"{target}, through a link): nothing is written outside it")


def runs_dir(results_dir, figure) -> Path:
    return Path(results_dir) / "runs" / figure


def training_cache_dir(results_dir) -> Path:
    """Trained agent-centric knowledge, shared by the figures (experiment.trained_agent)."""
    return Path(results_dir) / "cache" / "training"


def atomic_write(path: Path, write) -> None:
    """``write(tmp_path)`` to a hidden temporary name beside ``path``, then rename it into place,
    so a killed writer leaves no half file (remove_partial_files cleans the temporary); a
    write that fails (a full disk, a capped file size) removes its temporary itself."""
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        write(tmp)
    except BaseException as e:
        tmp.unlink(missing_ok=True)
        if isinstance(e, OSError) and e.filename is None:
            e.filename = str(path)  # the file the user will look for, not its temporary
        raise
    os.replace(tmp, path)


def _atomic_write_parquet(df: pd.DataFrame, path: Path) -> None:
    atomic_write(path, lambda tmp: df.to_parquet(tmp, index=False))


def _atomic_write_text(text: str, path: Path) -> None:
    atomic_write(path, lambda tmp: tmp.write_text(text))


def run_files(directory: Path, rid: str):
    return directory / f"{rid}.curve.parquet", directory / f"{rid}.summary.parquet"


def checksum_file(directory: Path, rid: str) -> Path:
    return directory / f"{rid}.sha256"


def _digest_of(data: bytes) -> list:
    """[size, SHA-256] of a file's bytes, as checksum files store them."""
    return [len(data), hashlib.sha256(data).hexdigest()]


def _digest(path: Path) -> list:
    return _digest_of(path.read_bytes())


def run_problem(directory: Path, rid: str):
    """None if the run is stored whole; 'not stored' if it never finished; else what is wrong
    with it, naming the file."""
    marker = checksum_file(directory, rid)
    if not marker.exists():
        return "not stored"
    try:
        expected = json.loads(marker.read_text())
    except (ValueError, OSError):
        return f"{marker}: its checksums cannot be read"
    for path in run_files(directory, rid):
        if not path.exists():
            return f"{path}: missing"
        size, digest = _digest(path)
        want = expected.get(path.name, [None, None])
        if size != want[0]:
            return f"{path}: {size} bytes, {want[0]} were stored (truncated or overwritten?)"
        if digest != want[1]:
            return f"{path}: its contents do not match their checksum"
    return None


def is_stored(directory: Path, rid: str) -> bool:
    return run_problem(directory, rid) is None


def summary_records(directory: Path, run_ids) -> list:
    """Each run's summary row as a dict, in the order of run_ids (rows_of)."""
    return rows_of(directory, list(run_ids), "summary").to_dict("records") if run_ids else []


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def remove_partial_files(directory: Path) -> None:
    """Delete the temporary files (named .<file>.<pid>.tmp) of writers that are no longer
    alive: a killed run's leftovers, never a live process's file in flight."""
    for tmp in Path(directory).glob(".*.tmp"):
        pid = tmp.name.rsplit(".", 2)[-2]
        if not pid.isdigit() or not _alive(int(pid)):
            tmp.unlink(missing_ok=True)


def remove_runs(directory: Path, run_ids) -> None:
    """Forget stored runs so they are recomputed (``run.recompute=true``, a damaged run)."""
    for rid in run_ids:
        checksum_file(directory, rid).unlink(missing_ok=True)  # first: it marks a whole run
        for path in run_files(directory, rid):
            path.unlink(missing_ok=True)


@contextlib.contextmanager
def locked(results_dir, label="predtransfer"):
    """Hold results_dir's lock (an fcntl lock on <results_dir>/.lock) for the block: one
    writer at a time. A second start says in one line who holds it, and waits."""
    root = Path(results_dir)
    root.mkdir(parents=True, exist_ok=True)
    with open(root / ".lock", "a+") as handle:
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            handle.seek(0)
            holder = handle.read().strip() or "another process"
            print(f"[{label}] waiting: {results_dir} is being written by {holder}",
                  file=sys.stderr, flush=True)
            fcntl.flock(handle, fcntl.LOCK_EX)
        handle.seek(0)
        handle.truncate()
        handle.write(f"pid {os.getpid()} ({' '.join(sys.argv)[:200]})\n")
        handle.flush()
        try:
            yield
        finally:
            fcntl.flock(handle, fcntl.LOCK_UN)


def write_run(directory: Path, rid: str, steps, cumulative, summary: dict,
              series: dict = None, domain_metrics=()) -> None:
    """``series``: {name: (steps, values)} measured at some of ``steps`` (e.g. the network's
    greedy-policy value), stored as a column of the curve, empty at the other steps;
    ``domain_metrics``: the names of the summary values the run's domain adds."""
    pd = _tables('pd')
    directory.mkdir(parents=True, exist_ok=True)
    curve_path, summary_path = run_files(directory, rid)
    steps = np.asarray(steps)
    curve = {**{k: summary[k] for k in CONDITION_COLUMNS + ["seed"]}, "step": steps,
             "cumulative_reward": np.asarray(cumulative)}
    for name, (at, values) in (series or {}).items():
        curve[name] = pd.Series(values, index=at).reindex(steps).to_numpy()
    row = {k: summary.get(k) for k in summary_columns(domain_metrics)}
    files = {curve_path: parquet_bytes(curve, len(steps), lambda: pd.DataFrame(curve)),
             summary_path: parquet_bytes(row, 1, lambda: _summary_frame(row))}
    for path, data in files.items():
        atomic_write(path, lambda tmp, data=data: tmp.write_bytes(data))
    sums = {path.name: _digest_of(data) for path, data in files.items()}
    _atomic_write_text(json.dumps(sums), checksum_file(directory, rid))  # last: a whole run


def _summary_frame(row: dict):
    """A run's summary row as pandas holds it: the step where the curve first crosses zero an
    integer that may be missing."""
    df = _tables('pd').DataFrame([row])
    df["zero_crossing_step"] = df["zero_crossing_step"].astype("Int64")
    return df


# A run's two tables are written as pandas' DataFrame.to_parquet(index=False) writes them, byte
# for byte, but built by pyarrow from the columns directly: every run passes through the
# driver, and pandas' way (a DataFrame, then its conversion to arrow, which starts a thread
# pool for each table) costs it more than twice as much a run, and those threads slow the
# kernels beside them (docs/performance.md). The schema, with pandas' metadata, is pandas' own for
# the first table of each layout (its columns' names and the types of their values); that
# table's bytes are checked against pandas' once, and a layout whose bytes differ stays with
# pandas (none does under the pinned pandas and pyarrow).
_SCHEMAS = {}


def _layout(columns: dict) -> tuple:
    return tuple((name, v.dtype.str if isinstance(v, np.ndarray) else type(v).__name__)
                 for name, v in columns.items())


def _arrow_bytes(columns: dict, n: int, schema) -> bytes:
    pa, pq = _tables('pa', 'pq')
    arrays = [pa.array(columns[f.name] if isinstance(columns[f.name], np.ndarray)
                       else [columns[f.name]] * n, type=f.type, from_pandas=True)
              for f in schema]  # (from_pandas: NaN is stored as missing, as pandas stores it)
    out = io.BytesIO()
    pq.write_table(pa.Table.from_arrays(arrays, schema=schema), out)
    return out.getvalue()


def parquet_bytes(columns: dict, n: int, frame) -> bytes:
    """The parquet file of a table of ``n`` rows, ``columns``: name -> a numpy array of n
    values, or one value for every row; ``frame()``: the same table as a pandas DataFrame,
    whose to_parquet gives the bytes wanted (see _SCHEMAS)."""
    pa = _tables('pa')
    layout = _layout(columns)
    if layout not in _SCHEMAS:
        df = frame()
        want = _pandas_bytes(df)
        schema = pa.Schema.from_pandas(df, preserve_index=False)
        try:
            same = _arrow_bytes(columns, n, schema) == want
        except (pa.ArrowException, TypeError, ValueError):  # values pyarrow takes otherwise
            same = False
        _SCHEMAS[layout] = schema if same else None
        return want
    if _SCHEMAS[layout] is not None:
        with contextlib.suppress(pa.ArrowException, TypeError, ValueError):
            return _arrow_bytes(columns, n, _SCHEMAS[layout])
    return _pandas_bytes(frame())


def _pandas_bytes(df) -> bytes:
    out = io.BytesIO()
    df.to_parquet(out, index=False)
    return out.getvalue()


def copy_run(source: Path, directory: Path, rid: str, commit: str) -> bool:
    """Copy run ``rid`` whole from another runs folder into ``directory``, if it is stored
    there whole and was made by ``commit``; returns whether it was copied.

    Its files are read once, checked against its checksum file from those very bytes (a run
    being rewritten there meanwhile is never half copied), and written as write_run writes
    them: atomically, the checksum file last."""
    pq = _tables('pq')
    try:
        marker = checksum_file(source, rid).read_text()
        expected = json.loads(marker)
        curve, summary = run_files(source, rid)
        blobs = {path.name: path.read_bytes() for path in (curve, summary)}
        if any(_digest_of(data) != expected.get(name) for name, data in blobs.items()):
            return False
        made_by = pq.read_table(io.BytesIO(blobs[summary.name]),
                                columns=["git_commit"]).column(0)[0].as_py()
    except (OSError, ValueError, KeyError, TypeError, AttributeError):  # (not a JSON object)
        return False
    if made_by != commit:
        return False
    directory.mkdir(parents=True, exist_ok=True)
    for name, data in blobs.items():
        atomic_write(directory / name, lambda tmp, data=data: tmp.write_bytes(data))
    _atomic_write_text(marker, checksum_file(directory, rid))  # last: a whole run
    return True


def write_manifest(directory: Path, run_ids: list, config: dict) -> None:
    directory.mkdir(parents=True, exist_ok=True)
    _atomic_write_text(json.dumps({"run_ids": run_ids, "config": config}, indent=1),
                       directory / "manifest.json")


def manifest_run_ids(directory: Path) -> list:
    path = directory / "manifest.json"
    if not path.exists():
        return []
    try:
        return list(json.loads(path.read_text())["run_ids"])
    except (ValueError, KeyError, TypeError, OSError):
        raise InputError(str(path), "damaged (not a manifest): rerun the figure to rewrite "
                         "it") from None


def _verified_ids(directory: Path) -> list:
    """The manifest's run ids, each checked whole; a damaged one raises InputError."""
    ids = manifest_run_ids(directory)
    for rid in ids:
        problem = run_problem(directory, rid)
        if problem is not None:
            raise InputError(str(directory), f"stored run {rid} is damaged ({problem}): "
                             "rerun the figure to recompute it")
    return ids


# Reading a figure's runs file by file costs 4-5 ms a file in pandas (2 in pyarrow), and every
# figure's runs are read again for results/summary.parquet after each figure: rows_of keeps
# the concatenation beside the runs, keyed by the runs' checksum files. A runs folder is read
# for several sets of runs (a study's readings share one: each reads its own), so it keeps an
# entry per set, the ROWS_CACHE_ENTRIES used last (with one entry, each reading's read would
# put out the other's, and a study with every run stored would read each run's files again).
CACHE_KINDS = {"curve": 0, "summary": 1}
ROWS_CACHE_ENTRIES = 16


def _rows_cache(directory: Path, kind: str, key: str) -> tuple:
    stem = f".rows-{kind}-{key[:16]}"
    return directory / f"{stem}.parquet", directory / f"{stem}.json"


def _mtime(path: Path) -> int:
    try:
        return path.stat().st_mtime_ns
    except OSError:  # (put out meanwhile)
        return 0


def _mark_used(directory: Path, kind: str, key_path: Path) -> None:
    """The entry's key file's mtime after every other entry's of ``kind``: the clock's now, or
    a nanosecond past the newest. (``os.utime``'s own now is the kernel's coarse clock, which
    can lie before a file written a moment earlier: the entry used last would sort older.)"""
    with contextlib.suppress(OSError):
        newest = max((p.stat().st_mtime_ns for p in directory.glob(f".rows-{kind}-*.json")
                      if p != key_path), default=0)
        t = max(time.time_ns(), newest + 1)
        os.utime(key_path, ns=(t, t))


def _keep_last_rows_caches(directory: Path, kind: str) -> None:
    """Remove all but the ROWS_CACHE_ENTRIES entries of ``kind`` used last (and a one-entry
    cache an older layout of the store kept)."""
    keys = sorted(directory.glob(f".rows-{kind}-*.json"), key=_mtime, reverse=True)
    for key_path in keys[ROWS_CACHE_ENTRIES:]:
        key_path.unlink(missing_ok=True)  # first: without it the data is never read
        key_path.with_suffix(".parquet").unlink(missing_ok=True)
    for old in (f".rows-{kind}.json", f".rows-{kind}.parquet"):
        (directory / old).unlink(missing_ok=True)


def rows_of(directory: Path, run_ids: list, kind: str) -> pd.DataFrame:
    """The rows of these runs' ``kind`` files ("curve" or "summary"), in the order of
    run_ids: pd.concat of their DataFrames (tested equal), except that a column empty (None)
    in some runs and numbers in others comes as floats with NaN, where pandas makes it
    objects.

    From the cache beside the runs when it was made from the very same files (its key: the
    run ids and their checksum files' texts; its own size and SHA-256 checked, so a damaged
    cache is rebuilt, never read); else read with pyarrow, concatenated and cached."""
    pd, pa, pq = _tables('pd', 'pa', 'pq')
    key = hashlib.sha256("\n".join(
        f"{rid} {checksum_file(directory, rid).read_text()}" for rid in run_ids).encode()
    ).hexdigest()
    data_path, key_path = _rows_cache(directory, kind, key)
    with contextlib.suppress(OSError, ValueError, KeyError, TypeError):
        stored = json.loads(key_path.read_text())
        data = data_path.read_bytes()  # read once: checked, then parsed
        if stored["key"] == key and _digest_of(data) == stored["digest"]:
            _mark_used(directory, kind, key_path)
            return pd.read_parquet(io.BytesIO(data))
    table = pa.concat_tables(
        [pq.read_table(run_files(directory, rid)[CACHE_KINDS[kind]]) for rid in run_ids],
        promote_options="default")
    df = table.to_pandas()
    with contextlib.suppress(OSError):  # a cache that cannot be written is only slower
        _atomic_write_parquet(df, data_path)
        _atomic_write_text(json.dumps({"key": key, "digest": _digest(data_path)}), key_path)
        _mark_used(directory, kind, key_path)
        _keep_last_rows_caches(directory, kind)
    return df


def load_summary(directory: Path) -> pd.DataFrame:
    pd = _tables('pd')
    ids = _verified_ids(directory)
    if not ids:
        return pd.DataFrame(columns=summary_columns())
    return rows_of(directory, ids, "summary")


def load_curves(directory: Path) -> pd.DataFrame:
    pd = _tables('pd')
    ids = _verified_ids(directory)
    if not ids:
        raise InputError(str(directory), "no stored runs: run the figure first")
    return rows_of(directory, ids, "curve")


def figures_stored(results_dir) -> list:
    root = Path(results_dir) / "runs"
    return sorted(p.parent.name for p in root.glob("*/manifest.json"))


def with_lengths(rows: pd.DataFrame, run: dict) -> pd.DataFrame:
    """A figure's summary rows with the run lengths they rest on (``train_steps``, ``steps``,
    from the config ``run`` block they were made with), so that a verdict can say them."""
    pd = _tables('pd')
    rows = rows.copy()
    rows["train_steps"] = [train_steps_of(m, int(run["train_steps"])) for m in rows.method]
    rows["steps"] = int(run["steps"])
    return rows


def write_summary(results_dir) -> pd.DataFrame:
    """results/summary.parquet: the summary rows of every figure's manifest, each with its
    run lengths (with_lengths)."""
    pd = _tables('pd')
    frames = [with_lengths(load_summary(d), manifest_config(d)["run"]) for d in
              (runs_dir(results_dir, f) for f in figures_stored(results_dir))]
    frames = [f for f in frames if len(f)]
    df = (pd.concat(frames, ignore_index=True) if frames
          else pd.DataFrame(columns=summary_columns()))
    Path(results_dir).mkdir(parents=True, exist_ok=True)
    write_summary_files(df, results_dir)
    return df


TIMINGS = ["wall_seconds"]  # what a rerun of the same commit measures anew


def write_summary_files(df: pd.DataFrame, folder) -> None:
    """``folder``/summary.parquet, all that a rerun of the same config and commit gives again
    bit for bit, and timings.parquet beside it, each run's wall time (run_id, wall_seconds),
    which it does not."""
    pd = _tables('pd')
    _atomic_write_parquet(df.drop(columns=TIMINGS, errors="ignore"),
                          Path(folder) / "summary.parquet")
    if set(TIMINGS) <= set(df.columns):
        _atomic_write_parquet(df[["run_id", *TIMINGS]], Path(folder) / "timings.parquet")


def manifest_config(directory: Path) -> dict:
    """The resolved config the figure's latest runs were made with."""
    return json.loads((directory / "manifest.json").read_text())["config"]
