"""The run store and the runner's own rules, without running anything: provenance, partial
files, column types, the ETA, the order of runs, seeds, numba's cache save."""
import io
import os
import re
import subprocess
import sys
import threading
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from numba.core import caching

from predtransfer.core.seeding import phase_seeds
from predtransfer.errors import InputError
from predtransfer.run import runner, store
from predtransfer.run.conditions import conditions
from predtransfer.run.runner import expected_seconds
from tests.helpers import make_cfg


def test_provenance_ignores_what_the_pipeline_writes(tmp_path):
    """A run's git_commit is -dirty only for changes outside results/."""
    def git(*args):
        subprocess.run(["git", "-c", "user.name=t", "-c", "user.email=t@t", *args], cwd=tmp_path,
                       check=True, capture_output=True)
    git("init", "-q")
    (tmp_path / "code.py").write_text("x = 1\n")
    (tmp_path / "results").mkdir()
    (tmp_path / "results" / "summary.md").write_text("old\n")
    git("add", ".")
    git("commit", "-q", "-m", "c")
    clean = store.git_commit(tmp_path)
    assert re.fullmatch("[0-9a-f]{40}", clean)
    (tmp_path / "results" / "summary.md").write_text("new\n")
    assert store.git_commit(tmp_path) == clean
    (tmp_path / "code.py").write_text("x = 2\n")
    assert store.git_commit(tmp_path) == clean + "-dirty"


def test_a_column_empty_in_some_runs_reads_as_floats(tmp_path):
    runs = tmp_path / "runs"
    summary = {k: None for k in store.summary_columns(["prediction_accuracy"])} | {
        k: "x" for k in store.CONDITION_COLUMNS} | {"seed": 0}
    store.write_run(runs, "a", [1], [0.0], summary, domain_metrics=["prediction_accuracy"])
    store.write_run(runs, "b", [1], [0.0], {**summary, "prediction_accuracy": 0.5},
                    domain_metrics=["prediction_accuracy"])
    got = store.rows_of(runs, ["a", "b"], "summary")["prediction_accuracy"]
    assert got.dtype == np.float64 and np.isnan(got[0]) and got[1] == 0.5


def _pandas_bytes(df) -> bytes:
    out = io.BytesIO()
    df.to_parquet(out, index=False)  # the oracle: what the store wrote through pandas
    return out.getvalue()


# a value of a summary row, as runs give them: a float (NaN or not), an integer, a numpy
# float, a missing value, a string, a flag
VALUES = st.one_of(st.floats(allow_nan=True, allow_infinity=True),
                   st.integers(-2 ** 40, 2 ** 40), st.floats(width=32).map(np.float64),
                   st.none(), st.text(max_size=8), st.booleans())


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(tables=st.lists(st.tuples(
    st.integers(1, 40),                                     # the curve's points
    st.lists(st.floats(allow_nan=True), min_size=40, max_size=40),  # rewards, NaN among them
    st.lists(st.booleans(), min_size=40, max_size=40),      # a series measured where True
    st.dictionaries(st.sampled_from(["a", "b", "c"]), VALUES, min_size=3, max_size=3)),
    min_size=1, max_size=6))
def test_a_runs_tables_are_the_bytes_pandas_writes(tables):
    """Curves and summary rows of one layout after another, each encoded by the store
    (pandas' schema kept from the first of its layout) and by pandas itself: the same bytes,
    NaN and missing values where the first table of the layout had none included."""
    pd = pytest.importorskip("pandas")
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(store, "_SCHEMAS", {})  # every layout's first table met in this example
        _encode_each(pd, tables)
        assert None not in store._SCHEMAS.values()  # each by pyarrow, none left to pandas


def _encode_each(pd, tables):
    for n, rewards, measured, row in tables:
        at = np.flatnonzero(measured[:n]) * 10
        curve = {"figure": "fig3", "seed": 3, "step": np.arange(n, dtype=np.int64) * 10,
                 "cumulative_reward": np.array(rewards[:n]),
                 "value": pd.Series(np.ones(len(at)), index=at).reindex(
                     np.arange(n) * 10).to_numpy()}
        row = {**row, "zero_crossing_step": row["a"] if type(row["a"]) is int else None}
        for columns, rows, frame in ((curve, n, lambda: pd.DataFrame(curve)),
                                     (row, 1, lambda: store._summary_frame(row))):
            assert store.parquet_bytes(columns, rows, frame) == _pandas_bytes(frame())


def test_a_layout_whose_bytes_differ_from_pandas_stays_with_pandas(monkeypatch):
    pd = pytest.importorskip("pandas")
    monkeypatch.setattr(store, "_SCHEMAS", {})
    monkeypatch.setattr(store, "_arrow_bytes", lambda *args: b"not pandas' file")
    for reward in (0.5, 1.5):
        columns = {"figure": "fig3", "cumulative_reward": np.array([reward])}
        got = store.parquet_bytes(columns, 1, lambda: pd.DataFrame(columns))
        assert got == _pandas_bytes(pd.DataFrame(columns))
    assert list(store._SCHEMAS.values()) == [None]


def test_temporary_files_of_live_writers_are_kept(tmp_path):
    finished = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                              capture_output=True, text=True).stdout.strip()
    live = tmp_path / f".a.summary.parquet.{os.getpid()}.tmp"
    dead = tmp_path / f".b.summary.parquet.{finished}.tmp"
    for p in (live, dead):
        p.write_text("x")
    store.remove_partial_files(tmp_path)
    assert live.exists() and not dead.exists()


def test_the_eta_is_measured_by_kind_of_run(monkeypatch):
    """Two kinds of run, A expected 9 s and B 1 s each; one A is done after 6 s of work and 3 s
    of wall time (two workers): A runs take 2/3 of their expected time, so the A left costs 6
    s of work and, before any B ends, the three B runs 3 x 2/3 = 2 s: 8 s of work at 3 s of
    wall per 6 s of work, 4 s. Once a B has taken 3 s (3 x its expected), the two B left cost
    6 s: (6 + 6) s of work at 4 s of wall per 9 s of work, 5.3 s. Counting runs alone (1 of
    5 done in 3 s) would say 12 s; the expected costs alone (9 of 21 units in 3 s) 4 s."""
    now = [0.0]
    monkeypatch.setattr(runner.time, "perf_counter", lambda: now[0])
    monkeypatch.setattr(sys.stderr, "isatty", lambda: False)
    monkeypatch.setattr(runner.Progress, "_plain", lambda self: None)
    progress = runner.Progress("x", 5, 0, [("A", 9.0), ("A", 9.0), ("B", 1.0), ("B", 1.0),
                                           ("B", 1.0)])
    now[0] = 3.0
    progress.update("A", 9.0, 6.0)
    assert progress.eta() == "4 s"
    now[0] = 4.0
    progress.update("B", 1.0, 3.0)
    assert progress.eta() == "5 s"


def test_a_kind_not_measured_yet_is_costed_at_the_median_kind_not_at_one_far_off(
        monkeypatch):
    """Four kinds: A takes 2/3 of its expected time, R (its rough speed 50 times too slow)
    1/50, C 1, and B has not ended yet. B's two runs of 6 s are costed at the
    median ratio, 2/3: 8 s; with A's, R's and C's runs left (9 x 2/3 + 100 / 50 + 3 x 1 = 11
    s), 19 s of work at 5 s of wall per 11 s of work, 8.6 s. The ratio of all the runs
    measured (11 s for 112 expected), which R sets, would cost B at 1.2 s: 5.5 s."""
    now = [0.0]
    monkeypatch.setattr(runner.time, "perf_counter", lambda: now[0])
    monkeypatch.setattr(sys.stderr, "isatty", lambda: False)
    monkeypatch.setattr(runner.Progress, "_plain", lambda self: None)
    progress = runner.Progress("x", 8, 0, [(k, e) for k, e in (("A", 9.0), ("R", 100.0),
                                                               ("C", 3.0), ("B", 6.0))
                                           for _ in range(2)])
    for t, (kind, expected, took) in enumerate((("A", 9.0, 6.0), ("R", 100.0, 2.0),
                                                ("C", 3.0, 3.0)), start=3):
        now[0] = float(t)
        progress.update(kind, expected, took)
    assert progress.eta() == "9 s"


def test_runs_are_ordered_longest_first_by_family_and_method():
    cfg3 = make_cfg(["figure=fig3"])
    by_cost = sorted(conditions(cfg3), key=runner_cost, reverse=True)
    assert by_cost[0]["learner"] == "model_based" and by_cost[-1]["learner"] == "q_learning"
    robot = conditions(make_cfg(["figure=fig8"]))[0]
    assert runner_cost(robot) > runner_cost(by_cost[0])


def runner_cost(cond):
    return expected_seconds(cond)


def test_distinct_seeds_get_distinct_streams():
    """Seed indices 0..999 of a root: 2000 task seeds (training, test), no two alike, and the
    first draws of the kernels' generator under them all differ (numba's generator is the
    Mersenne Twister that numpy's RandomState is, seeded alike: the reference agent relies on
    it). The same index under another root gets other seeds."""
    seeds = [phase_seeds(2018, i) for i in range(1000)]
    flat = [s for pair in seeds for s in pair]
    assert len(set(flat)) == len(flat)
    first = [np.random.RandomState(s).random_sample() for s in flat]
    assert len(set(first)) == len(first)
    assert phase_seeds(2019, 0) != seeds[0]
    assert phase_seeds(2018, 3) == seeds[3]


def test_two_savers_of_one_index_take_turns_and_keep_both_kernels(tmp_path, monkeypatch):
    """Two processes compiling kernels of one cache index at once (the joblib workers warming
    up side by side): numba alone lets the second pick the first's data file while the first
    is still saving. Here the first is held inside its save; the second must wait for it, and
    then each key loads its own data."""
    files = [caching.IndexDataCacheFile(str(tmp_path), "kernel", ("stamp", 1)) for _ in range(2)]
    inside, release = threading.Event(), threading.Event()
    write = caching.IndexDataCacheFile._save_data

    def held_save_data(self, name, data):
        if data == b"first":
            inside.set()
            release.wait(10)
        write(self, name, data)

    monkeypatch.setattr(caching.IndexDataCacheFile, "_save_data", held_save_data)
    first = threading.Thread(target=files[0].save, args=("key-1", b"first"))
    first.start()
    assert inside.wait(10)
    second = threading.Thread(target=files[1].save, args=("key-2", b"second"))
    second.start()
    second.join(0.5)
    assert second.is_alive(), "the second save went ahead while the first held the index"
    release.set()
    first.join(10)
    second.join(10)
    loaded = caching.IndexDataCacheFile(str(tmp_path), "kernel", ("stamp", 1))
    assert loaded.load("key-1") == b"first" and loaded.load("key-2") == b"second"


def test_the_root_the_home_folder_and_the_checkout_are_no_results_folders(tmp_path):
    """runs/, figures/, summary.parquet and .lock would land among everything else there; a
    folder inside any of them is fine."""
    for bad, what in (("/", "root"), (str(Path.home()), "home folder"),
                      (str(store.CHECKOUT), "repository's root"), ("~", "home folder")):
        with pytest.raises(InputError, match=what):
            store.check_results_dir(bad)
    store.check_results_dir(str(tmp_path / "mine"))
    store.check_results_dir(str(store.CHECKOUT / "work"))


def test_the_showcase_refusal_names_every_make_target_that_writes_there():
    """The targets that export the showcase's permission (the Makefile's own line) are the
    ones the refusal names."""
    line = next(x for x in (store.CHECKOUT / "Makefile").read_text().splitlines()
                if store.SHOWCASE_ENV in x and x.split(":")[0].strip())
    targets = line.split(":")[0].split()
    assert sorted(store.SHOWCASE_TARGETS) == sorted(targets)
    with pytest.raises(InputError) as e:
        store.check_results_dir(store.SHOWCASE / "x")
    assert all(f" {t}" in str(e.value) for t in targets)


def test_a_write_that_fails_leaves_no_temporary_and_names_its_file(tmp_path):
    """A full disk or a capped file size fails the write: the temporary is removed at once
    (the rerun has nothing to clean) and the error names the file meant, not the temporary;
    the file already there is untouched."""
    import errno
    path = tmp_path / "a.npz"
    path.write_bytes(b"kept")

    def full(tmp):
        tmp.write_bytes(b"half")
        raise OSError(errno.ENOSPC, "No space left on device")
    with pytest.raises(OSError) as e:
        store.atomic_write(path, full)
    assert e.value.filename == str(path)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.npz"]
    assert path.read_bytes() == b"kept"
    from predtransfer.errors import write_failure
    assert "a.npz: cannot be written (No space left on device)" in str(write_failure(e.value))
    assert write_failure(OSError(errno.ENOENT, "gone")) is None  # not a write failure


def test_a_rerun_s_summary_is_the_same_file_and_its_wall_times_are_apart(tmp_path):
    """Two folders of the same runs, measured at different wall times: summary.parquet byte
    for byte the same, the times in timings.parquet."""
    import pandas as pd
    rows = pd.DataFrame({"run_id": ["a", "b"], "cost_of_learning": [-1.0, -2.0]})
    for name, seconds in (("one", [1.5, 2.5]), ("two", [3.0, 0.5])):
        (tmp_path / name).mkdir()
        store.write_summary_files(rows.assign(wall_seconds=seconds), tmp_path / name)
    same = [(tmp_path / n / "summary.parquet").read_bytes() for n in ("one", "two")]
    assert same[0] == same[1]
    assert "wall_seconds" not in pd.read_parquet(tmp_path / "one" / "summary.parquet")
    times = pd.read_parquet(tmp_path / "two" / "timings.parquet")
    assert times.to_dict("list") == {"run_id": ["a", "b"], "wall_seconds": [3.0, 0.5]}
