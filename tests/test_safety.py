"""Nothing a user runs harms their results: the committed showcase is written only by the
commands whose job it is, and reading or drawing nothing refuses in one line."""
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from predtransfer import store

from conftest import CONF, make_cfg

ROOT = Path(__file__).resolve().parent.parent


def _cli(*args, cwd=None):
    env = {k: v for k, v in os.environ.items() if k != store.SHOWCASE_ENV}
    return subprocess.run([sys.executable, *args], capture_output=True, text=True, cwd=cwd,
                          env=env)


def _one_line_error(proc, *expected):
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in proc.stderr, proc.stderr
    for text in expected:
        assert text in lines[0], lines[0]


def _snapshot(folder):
    return {p: p.read_bytes() for p in Path(folder).rglob("*") if p.is_file()}


def test_the_default_results_folder_is_not_the_showcase():
    cfg = make_cfg([])
    assert cfg.run.results_dir == "work"
    assert not store.is_showcase(cfg.run.results_dir)
    assert store.is_showcase(ROOT / "results") and store.is_showcase(ROOT / "results" / "x")


def test_a_run_into_the_showcase_is_refused_before_any_work():
    before = _snapshot(ROOT / "results")
    proc = _cli("-m", "predtransfer", "figure=fig2", f"run.results_dir={ROOT / 'results'}")
    _one_line_error(proc, "run.results_dir=", "committed showcase", "work/")
    assert _snapshot(ROOT / "results") == before


@pytest.mark.parametrize("module", ["predtransfer.plots", "predtransfer.claims"])
def test_drawing_or_checking_nothing_refuses_in_one_line(tmp_path, module):
    empty = tmp_path / "empty"
    empty.mkdir()
    _one_line_error(_cli("-m", module, str(empty), cwd=tmp_path), str(empty), "no stored runs")
    assert list(empty.iterdir()) == []


@pytest.mark.parametrize("module", ["predtransfer.plots", "predtransfer.claims"])
def test_help_is_help(tmp_path, module):
    proc = _cli("-m", module, "--help", cwd=tmp_path)
    assert proc.returncode == 0 and "usage:" in proc.stdout
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("module", ["predtransfer.plots", "predtransfer.claims"])
def test_the_showcase_is_not_redrawn_by_hand(module):
    before = _snapshot(ROOT / "results")
    _one_line_error(_cli("-m", module, str(ROOT / "results")), "committed showcase")
    assert _snapshot(ROOT / "results") == before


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


def test_comments_name_no_file_outside_the_repository():
    """Docstrings and comments say the fact in place: no pointer to notes outside this
    repository (a .md that is not one of ours). The authors' C# files may be named: as the
    source of a value stated beside them (conf/variant/authors_code.yaml gives the commit)."""
    ours = {"README.md", "CLAIMS.md", "summary.md", "BENCH.md", "READINGS.md", "EXPERIMENTS.md",
            "GENERATED.md", "MINIGRID.md", "CONFIDENT.md"}
    for folder in ("predtransfer", "conf", "tests", "experiments"):
        for path in (ROOT / folder).rglob("*"):
            if path.suffix not in (".py", ".yaml") or "__pycache__" in path.parts:
                continue
            for name in re.findall(r"[\w.-]+\.md\b", path.read_text()):
                assert name in ours, f"{path.relative_to(ROOT)} names {name}"


# ---------------------------------------------------------------- parsers: any bytes in
import tempfile  # noqa: E402

import yaml  # noqa: E402
from hypothesis import HealthCheck, given, settings, strategies as st  # noqa: E402

from predtransfer.envs import grid, robot  # noqa: E402
from predtransfer.errors import InputError  # noqa: E402

# derandomize: the same 300 examples on every run, so CI cannot fail by chance (a bug found
# is then found every time); no example database left in the checkout.
FUZZ = settings(max_examples=300, deadline=None, derandomize=True, database=None,
                suppress_health_check=[HealthCheck.too_slow])


def _load_bytes(data: bytes, suffix, load):
    """load(path) of a file holding ``data``: a valid result, or one InputError naming it."""
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / f"fuzz{suffix}"
        path.write_bytes(data)
        try:
            return load(str(path))
        except InputError as e:
            assert str(path) in str(e) and "\n" not in str(e)
            return None


MAP_TEXT = st.text(alphabet=".#~GS\n\r x\t", max_size=120)


@FUZZ
@given(st.one_of(st.binary(max_size=200), MAP_TEXT.map(str.encode)))
def test_any_bytes_give_a_valid_map_or_one_line(data):
    m = _load_bytes(data, ".txt", grid.load_map)
    if m is not None:  # valid: one start, one goal, reachable
        assert (m.cells >= 0).all() and m.cells[m.start[1], m.start[0]] != grid.WALL


NUMBERS = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-10, 10 ** 400),
                    st.booleans(), st.none(), st.text(max_size=3))
STRUCTURES = st.recursive(NUMBERS, lambda inner: st.lists(inner, max_size=6) | st.dictionaries(
    st.sampled_from(["walls", "beacon", "start", "name"]), inner, max_size=4), max_leaves=30)


@FUZZ
@given(st.one_of(st.binary(max_size=200), STRUCTURES.map(lambda d: yaml.safe_dump(d).encode())))
def test_any_bytes_give_a_valid_enclosure_or_one_line(data):
    enc = _load_bytes(data, ".yaml", lambda p: robot.load_enclosure(p, 0.17))
    if enc is not None:
        assert enc.walls.shape[1] == 4 and robot._inside(enc.start[0], enc.start[1], enc.walls)


def test_a_binary_map_is_one_line_before_any_run(tmp_path):
    bad = tmp_path / "binary.txt"
    bad.write_bytes(b"#####\n#S\xffG#\n#####\n")
    proc = _cli("-m", "predtransfer", "figure=fig3", f"env.test_map={bad}",
                f"run.results_dir={tmp_path / 'r'}")
    _one_line_error(proc, "env.test_map", "not a text file")
    assert not (tmp_path / "r").exists()


@pytest.mark.parametrize("override, expected", [
    ("run.steps=0", "run.steps: must be >= 1"),
    ("run.results_dir=FILE/sub", "is a file, not a folder"),
])
def test_bad_run_values_are_one_line_before_any_run(tmp_path, override, expected):
    (tmp_path / "FILE").write_text("x")
    override = override.replace("FILE", str(tmp_path / "FILE"))
    extra = [] if "results_dir" in override else [f"run.results_dir={tmp_path / 'r'}"]
    proc = _cli("-m", "predtransfer", "figure=fig3", override, *extra)
    _one_line_error(proc, expected)
    assert not (tmp_path / "r").exists()


def test_a_read_only_results_folder_is_refused(tmp_path, monkeypatch):
    """(Run as root, as CI is, no folder is read-only: the permission check is stubbed.)"""
    target = tmp_path / "ro"
    target.mkdir()
    real = os.access
    monkeypatch.setattr(os, "access", lambda p, mode: False if Path(p) == target
                        else real(p, mode))
    with pytest.raises(InputError, match="is not writable"):
        store.check_results_dir(target / "sub")


# ------------------------------------------------------------------------ Hydra's own flags
@pytest.mark.parametrize("args, expected", [
    (["--cfg", "job"], "seeds: 20"),
    (["-c", "job", "figure=fig4"], "test_map: test2"),
    (["-cn", "config", "--cfg", "job"], "root_seed: 2018"),
    (["--config-name=config", "-c", "job"], "root_seed: 2018"),
    (["--info"], "Hydra"),
    (["--help"], "Configuration groups"),
])
def test_hydras_flags_work(tmp_path, args, expected):
    proc = _cli("-m", "predtransfer", *args, cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert expected in proc.stdout
    assert not (tmp_path / "work").exists()   # shown, not run


def test_a_mistyped_key_names_the_keys_near_it(tmp_path):
    proc = _cli("-m", "predtransfer", "run.seed=3", cwd=tmp_path)
    _one_line_error(proc, "run.seed", "no such key", "did you mean run.seeds")


# ---------------------------------------------------------- stored files verified on read
import threading  # noqa: E402

import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from predtransfer import experiment  # noqa: E402
from predtransfer.__main__ import main  # noqa: E402

from conftest import stored_results, tiny  # noqa: E402


def _truncate(path, keep=0.5):
    data = path.read_bytes()
    path.write_bytes(data[:int(len(data) * keep)])


@pytest.mark.parametrize("kind", ["curve.parquet", "summary.parquet", "sha256"])
def test_a_damaged_stored_run_is_named_and_recomputed(tmp_path, capsys, kind):
    cfg = make_cfg(["figure=fig3", *tiny(tmp_path)])
    main(cfg)
    reference = stored_results(tmp_path)
    runs = store.runs_dir(tmp_path, "fig3")
    victim = sorted(runs.glob(f"*.{kind}"))[3]
    _truncate(victim)
    capsys.readouterr()
    main(cfg)
    out = capsys.readouterr()
    damaged = [ln for ln in out.err.splitlines() if "damaged" in ln]
    assert len(damaged) == 1 and victim.stem.split(".")[0] in damaged[0], out.err
    assert "(27 already stored, 1 run)" in out.out
    for got, want in zip(stored_results(tmp_path), reference):
        assert got.equals(want)


def _each_run(directory, kind):
    """A figure's rows read run by run, as the store read them before it kept a cache."""
    index = store.CACHE_KINDS[kind]
    return pd.concat([pd.read_parquet(store.run_files(directory, rid)[index])
                      for rid in store.manifest_run_ids(directory)], ignore_index=True)


def test_the_rows_cache_gives_the_runs_own_rows_and_follows_them(tmp_path):
    main(make_cfg(["figure=fig3", *tiny(tmp_path)]))
    runs = store.runs_dir(tmp_path, "fig3")
    for kind, load in (("summary", store.load_summary), ("curve", store.load_curves)):
        want = _each_run(runs, kind)
        for _ in range(2):  # made, then read from the cache
            got = load(runs)
            assert got.equals(want) and list(got.dtypes) == list(want.dtypes)
    # A run stored again with other contents: the cache is keyed by the runs' checksums.
    rid = store.manifest_run_ids(runs)[5]
    row = store.summary_records(runs, [rid])[0]
    curve = pd.read_parquet(store.run_files(runs, rid)[0])
    store.write_run(runs, rid, curve["step"].to_numpy(), curve["cumulative_reward"].to_numpy(),
                    {**row, "cost_of_learning": 123.5})
    got = store.load_summary(runs)
    assert got.equals(_each_run(runs, "summary"))
    assert got.set_index("run_id").loc[rid, "cost_of_learning"] == 123.5


def test_the_rows_cache_keeps_an_entry_per_set_of_runs(tmp_path, monkeypatch):
    """A study's readings read one runs folder for different sets of runs: each set's rows
    come from its own cache entry (no run file read again), equal to the runs' own rows; the
    entries used last are kept, up to ROWS_CACHE_ENTRIES."""
    import pyarrow.parquet as pq
    main(make_cfg(["figure=fig3", *tiny(tmp_path)]))
    runs = store.runs_dir(tmp_path, "fig3")
    ids = store.manifest_run_ids(runs)
    sets = [ids[:4], ids, ids[4:9]]
    for one in sets:  # made
        store.rows_of(runs, one, "summary")
    wants = [pd.concat([pd.read_parquet(store.run_files(runs, rid)[1]) for rid in one],
                       ignore_index=True) for one in sets]
    reads = []  # run files read (the cache's own bytes come as a BytesIO)
    read_table = pq.read_table
    monkeypatch.setattr(pq, "read_table", lambda source, *a, **k: (
        reads.append(source) if isinstance(source, Path) else None) or read_table(source, *a, **k))
    for one, want in [*zip(sets, wants), *zip(sets[::-1], wants[::-1])]:
        assert store.rows_of(runs, one, "summary").equals(want)
    assert reads == []
    monkeypatch.setattr(store, "ROWS_CACHE_ENTRIES", 2)
    store.rows_of(runs, ids[1:3], "summary")  # a fourth set: it and the one used last stay
    kept = {p.name for p in runs.glob(".rows-summary-*")}
    assert len(kept) == 4  # 2 entries x (data, key)
    reads.clear()
    store.rows_of(runs, ids[:4], "summary")  # used last before the fourth: still kept
    store.rows_of(runs, ids[1:3], "summary")
    assert reads == []
    store.rows_of(runs, ids, "summary")      # put out: read again
    assert len(reads) == len(ids)


def test_a_damaged_or_altered_rows_cache_is_rebuilt_not_read(tmp_path):
    main(make_cfg(["figure=fig3", *tiny(tmp_path)]))
    runs = store.runs_dir(tmp_path, "fig3")
    want = _each_run(runs, "summary")
    store.load_summary(runs)
    (cache,) = runs.glob(".rows-summary-*.parquet")
    _truncate(cache)
    assert store.load_summary(runs).equals(want)
    # another valid parquet file in its place, its key file untouched: the digest tells
    want.assign(cost_of_learning=0.0).to_parquet(cache, index=False)
    assert store.load_summary(runs).equals(want)


def test_a_column_empty_in_some_runs_reads_as_floats(tmp_path):
    runs = tmp_path / "runs"
    summary = {k: None for k in store.SUMMARY_COLUMNS} | {
        k: "x" for k in store.CONDITION_COLUMNS} | {"seed": 0}
    store.write_run(runs, "a", [1], [0.0], summary)
    store.write_run(runs, "b", [1], [0.0], {**summary, "prediction_accuracy": 0.5})
    got = store.rows_of(runs, ["a", "b"], "summary")["prediction_accuracy"]
    assert got.dtype == np.float64 and np.isnan(got[0]) and got[1] == 0.5


def test_reading_a_damaged_run_is_one_line(tmp_path):
    main(make_cfg(["figure=fig3", *tiny(tmp_path)]))
    _truncate(sorted(store.runs_dir(tmp_path, "fig3").glob("*.curve.parquet"))[0])
    _one_line_error(_cli("-m", "predtransfer.plots", str(tmp_path)), "is damaged",
                    ".curve.parquet")
    (store.runs_dir(tmp_path, "fig3") / "manifest.json").write_text('{"run_ids": [')
    _one_line_error(_cli("-m", "predtransfer.plots", str(tmp_path)), "manifest.json",
                    "damaged")


def test_a_damaged_training_cache_is_named_and_retrained(tmp_path, capsys):
    cfg = make_cfg(["figure=fig3", "figure.learners=[model_based]", "figure.methods=[prediction]",
                    "run.train_steps=3000", "run.steps=500"])
    (cond,) = experiment.conditions(cfg)
    fresh, _ = experiment.run_one(cond, 1, cache_dir=tmp_path)
    (npz,) = tmp_path.glob("*.npz")
    for damage in (lambda p: _truncate(p), lambda p: p.write_bytes(
            p.read_bytes()[:200] + b"\0" * (len(p.read_bytes()) - 200))):
        damage(npz)
        capsys.readouterr()
        again, _ = experiment.run_one(cond, 1, cache_dir=tmp_path)
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and "damaged training cache" in err[0] and str(npz) in err[0]
        assert np.array_equal(again, fresh)
        experiment.run_one(cond, 1, cache_dir=tmp_path)       # stored whole again: no report
        assert capsys.readouterr().err == ""


# ------------------------------------------------------------ one writer per results folder
def test_a_second_start_says_who_holds_the_folder_and_waits(tmp_path):
    results = tmp_path / "r"
    args = ["-m", "predtransfer", "figure=fig3", *tiny(results)]
    held, release = threading.Event(), threading.Event()

    def hold():
        with store.locked(results, "test"):
            held.set()
            release.wait(60)
    holder = threading.Thread(target=hold)
    holder.start()
    held.wait(10)
    env = {k: v for k, v in os.environ.items() if k != store.SHOWCASE_ENV}
    proc = subprocess.Popen([sys.executable, *args], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env=env)
    try:
        deadline = __import__("time").monotonic() + 60
        line = proc.stderr.readline()     # the first thing it says: it waits, and for whom
        assert "waiting" in line and str(results) in line and f"pid {os.getpid()}" in line
        assert __import__("time").monotonic() < deadline
        assert not store.runs_dir(results, "fig3").exists()   # nothing written meanwhile
    finally:
        release.set()
        holder.join()
    out, err = proc.communicate(timeout=300)
    assert proc.returncode == 0, err
    assert "(0 already stored, 28 run)" in out


def test_temporary_files_of_live_writers_are_kept(tmp_path):
    finished = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                              capture_output=True, text=True).stdout.strip()
    live = tmp_path / f".a.summary.parquet.{os.getpid()}.tmp"
    dead = tmp_path / f".b.summary.parquet.{finished}.tmp"
    for p in (live, dead):
        p.write_text("x")
    store.remove_partial_files(tmp_path)
    assert live.exists() and not dead.exists()


def test_sweep_points_may_not_share_a_figures_folder(tmp_path):
    proc = _cli("-m", "predtransfer", "-m", "figure=fig3", "learner.alpha=0.1,0.2",
                f"run.results_dir={tmp_path / 'r'}")
    _one_line_error(proc, "would both write fig3", "alpha${learner.alpha}")
    assert not (tmp_path / "r").exists()


# ----------------------------------------------------------------------------- progress
def test_progress_in_a_log_is_plain_lines_and_compiling_is_announced(tmp_path):
    """stderr to a pipe: whole lines, no carriage returns; the first run of this code in a
    fresh numba cache says it compiles, the second (cache warm) does not; a sweep says which
    point of how many it is at."""
    env = {**os.environ, "PREDTRANSFER_NUMBA_CACHE_ROOT": str(tmp_path / "cache")}
    env.pop("NUMBA_CACHE_DIR", None)
    args = [sys.executable, "-m", "predtransfer", "-m", "figure=fig3",
            "figure.learners=[q_learning]", "figure.methods=[no_transfer]", "run.seed=0",
            "run.seeds=2", "run.steps=500", "run.train_steps=500", "learner.alpha=0.1,0.2",
            f"run.results_dir={tmp_path}/a${{learner.alpha}}"]
    args.remove("run.seed=0")
    first = subprocess.run(args, capture_output=True, text=True, env=env)
    assert first.returncode == 0, first.stderr
    assert "\r" not in first.stderr
    assert "compiling 1 kernel (" in first.stderr and "kernels ready" in first.stderr
    assert "[sweep point 1 of 2]" in first.stdout and "[sweep point 2 of 2]" in first.stdout
    assert "[fig3] 2/2 runs" in first.stderr
    again = subprocess.run([a.replace("0.1,0.2", "0.3") for a in args], capture_output=True,
                           text=True, env=env)
    assert again.returncode == 0 and "compiling" not in again.stderr


def test_the_eta_weighs_runs_by_their_expected_cost(monkeypatch):
    """The slow run first (9 units of 12), done after 9 s: 3 units are left, so 3 s, not the
    27 s that counting runs (1 of 4 done) would say."""
    from predtransfer import runner
    clock = iter([0.0, 9.0, 9.0, 9.0, 9.0])
    monkeypatch.setattr(runner.time, "perf_counter", lambda: next(clock))
    monkeypatch.setattr(sys.stderr, "isatty", lambda: False)
    progress = runner.Progress("x", 4, 0, [9.0, 1.0, 1.0, 1.0])
    progress.cost_done, progress.done = 9.0, 1
    assert progress.eta() == "3 s"


def test_runs_are_ordered_longest_first_by_family_and_method():
    cfg3 = make_cfg(["figure=fig3"])
    by_cost = sorted(experiment.conditions(cfg3), key=runner_cost, reverse=True)
    assert by_cost[0]["learner"] == "model_based" and by_cost[-1]["learner"] == "q_learning"
    robot = experiment.conditions(make_cfg(["figure=fig8"]))[0]
    assert runner_cost(robot) > runner_cost(by_cost[0])


def runner_cost(cond):
    from predtransfer.runner import expected_seconds
    return expected_seconds(cond)


# ------------------------------------------------------------------ an installed package
def test_an_installed_package_runs_a_figure_from_any_directory(tmp_path):
    """pip install . (into a folder of its own, the dependencies from this environment), then
    a figure from an unrelated directory: the configs, maps and enclosures ship with it."""
    site, elsewhere, source = tmp_path / "site", tmp_path / "elsewhere", tmp_path / "source"
    elsewhere.mkdir()
    for name in ("predtransfer", "conf"):  # a copy: building leaves build/ in the source tree
        shutil.copytree(ROOT / name, source / name,
                        ignore=shutil.ignore_patterns("__pycache__", "*.egg-info"))
    shutil.copy2(ROOT / "pyproject.toml", source)
    subprocess.run([sys.executable, "-m", "pip", "install", "-q", "--no-deps", "--target",
                    str(site), str(source)], check=True, capture_output=True)
    assert (site / "predtransfer" / "conf" / "figure" / "fig3.yaml").is_file()
    env = {**os.environ, "PYTHONPATH": str(site),
           "PREDTRANSFER_NUMBA_CACHE_ROOT": str(tmp_path / "cache")}
    env.pop("NUMBA_CACHE_DIR", None)
    env.pop(store.SHOWCASE_ENV, None)
    proc = subprocess.run([sys.executable, "-m", "predtransfer", "figure=fig3",
                           "figure.learners=[q_learning]", "figure.methods=[no_transfer]",
                           "run.seeds=1", "run.steps=200", "run.train_steps=200",
                           "env.test_map=test2"], cwd=elsewhere, env=env, capture_output=True,
                          text=True)
    assert proc.returncode == 0, proc.stderr
    assert (elsewhere / "work" / "figures" / "fig3.png").is_file()
    assert str(site) in subprocess.run(
        [sys.executable, "-c", "import predtransfer; print(predtransfer.CONF_DIR)"],
        cwd=elsewhere, env=env, capture_output=True, text=True).stdout


# ------------------------------------------------------------------------------ figures
def test_the_zoom_panel_reaches_past_every_minimum():
    import pandas as pd
    from predtransfer.plots import _zoom_end
    T = 400_000
    early = pd.Series([0.0, -5.0, -1.0], index=[0, 100, 200])        # minimum at step 100
    late = pd.Series([0.0, -3.0, -9.0, -2.0], index=[0, 1000, 300_000, 400_000])
    assert _zoom_end([early, late], T) == (375_000, 0)   # a quarter past the later minimum
    assert _zoom_end([early], T) == (4_000, 0)           # at least 1% of the run
    never = pd.Series([0.0, -1.0, -2.0], index=[0, 1000, T])      # minimum at the end
    assert _zoom_end([never], T) == (T, 0)
    assert _zoom_end([early, never], T) == (4_000, 1)    # the one that never turns: left out


def test_coinciding_curves_are_named_at_the_scale_they_coincide():
    import pandas as pd
    from predtransfer.plots import coinciding_labels
    steps = [0, 100, 1000, 100_000]
    none = pd.Series([0.0, -50.0, 0.0, 30_000.0], index=steps)
    same = none + 0.01                                   # hidden throughout
    close = none + pd.Series([0.0, 40.0, 40.0, 100.0], index=steps)  # hidden at full scale only
    other = none * 0.5                                   # far from it
    shown = [("no_transfer", ""), ("abstract_policy", "tau=100"), ("prediction", "novel"),
             ("shared_features", "")]
    labels = coinciding_labels(shown, dict(zip(shown, (none, same, close, other))), 1000)
    assert labels[shown[1]].endswith("(≈ no transfer, drawn under it)")
    assert labels[shown[2]].endswith("(≈ no transfer, at this scale; see the zoom)")
    assert labels[shown[3]] == "transfer by shared features"


def test_titles_name_the_environment_actually_used():
    from predtransfer.plots import figure_title
    grid_cfg = {"figure": {"title": "Grid world"},
                "env": {"family": "grid", "train_map": "/home/me/maps/mine.txt",
                        "test_map": "/home/me/maps/other.txt"}}
    assert figure_title(grid_cfg) == "Grid world, test map other.txt (trained in mine.txt)"
    grid_cfg["env"]["domain"] = "predtransfer.domains.grid"  # as configs now name it
    assert figure_title(grid_cfg) == "Grid world, test map other.txt (trained in mine.txt)"
    mg = {"figure": {"title": "Pair P1"},
          "env": {"family": "minigrid", "domain": "predtransfer.domains.minigrid",
                  "train_id": "MiniGrid-DistShift1-v0", "train_seed": 0,
                  "test_id": "MiniGrid-DistShift2-v0", "test_seed": 3}}
    assert figure_title(mg) == ("Pair P1, test layout MiniGrid-DistShift2-v0@3 (trained in "
                                "MiniGrid-DistShift1-v0@0)")
    net = {"figure": {"title": "Network routing"},
           "env": {"family": "network", "network": {"nodes": 128, "degree": 6, "seed": 3}}}
    assert figure_title(net) == "Network routing, 128 nodes, degree 6, network seed 3"


def test_a_small_figure_says_so_and_names_coinciding_curves(tmp_path, monkeypatch):
    """Drawn from a tiny run: the legend says that Q-learning's prediction with the literal
    predicate (which needs T_e > 1000: it cannot fire in 400 steps, so its curve is no
    transfer's) coincides with no transfer, and a note says that 2 seeds are few."""
    import matplotlib.figure
    texts = []
    real_text = matplotlib.figure.Figure.text
    monkeypatch.setattr(matplotlib.figure.Figure, "text",
                        lambda self, x, y, s, **kw: texts.append(s) or real_text(self, x, y, s,
                                                                                  **kw))
    labels = []
    real_legend = matplotlib.axes.Axes.legend
    monkeypatch.setattr(matplotlib.axes.Axes, "legend", lambda self, *a, **kw: labels.extend(
        self.get_legend_handles_labels()[1]) or real_legend(self, *a, **kw))
    main(make_cfg(["figure=fig3", "figure.learners=[q_learning]",
                   "figure.methods=[no_transfer,prediction]", "figure.predicates=[literal]",
                   *tiny(tmp_path)]))
    assert any("Only 2 seeds" in t for t in texts)
    assert any("(≈ no transfer, drawn under it)" in lb for lb in labels), labels


# --------------------------------------------------------------------- structured configs
@pytest.mark.parametrize("override, expected", [
    ("learner.model_based.max_backups=2.5", "learner.model_based.max_backups: Value '2.5'"),
    ("run.recompute=maybe", "run.recompute: Value 'maybe' is not a valid bool"),
    ("method.abstract_policy.taus=[1,fast]", "method.abstract_policy.taus"),
    ("figure.x_per_step=wide", "figure.x_per_step"),
])
def test_types_are_checked_by_the_schema_in_one_line(tmp_path, override, expected):
    _one_line_error(_cli("-m", "predtransfer", override, cwd=tmp_path), expected)
    assert not (tmp_path / "work").exists()


def test_every_config_file_fits_the_schema():
    """Each figure composes (its file's keys and types checked against predtransfer/config.py)
    and keeps its values: the schema adds types, not values."""
    for name in sorted(p.stem for p in Path(CONF, "figure").glob("*.yaml")):
        cfg = make_cfg([f"figure={name}"])
        assert cfg.figure.name == name and isinstance(cfg.learner.alpha, float)
    assert make_cfg([]).method.abstract_policy.taus == [100, 1000, 10000, 100000]


def test_every_mutant_still_applies():
    """Each mutant of tests/mutants.yaml names text that occurs exactly once in its file, so a
    refactoring that moves code cannot quietly leave `make mutants` unable to start."""
    import mutation
    try:
        mutants = mutation.load()
    except SystemExit as e:  # load reports a stale mutant and exits
        pytest.fail(str(e))
    assert len({m["id"] for m in mutants}) == len(mutants)
