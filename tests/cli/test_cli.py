"""The command line as a process of its own: a second start waiting for the first, progress
in a log (a pipe, a fresh numba cache), an installed package run from elsewhere, and a real
process's one-line error. What the commands say and write is tests/integration/test_commands.py's
(in this process)."""
import os
import shutil
import subprocess
import sys
import threading

from predtransfer.cli import main
from predtransfer.run import store
from tests.helpers import ROOT, make_cfg, tiny


# ------------------------------------------------------------ one writer per results folder
def test_a_second_start_says_who_holds_the_folder_and_waits(tmp_path):
    results = tmp_path / "r"
    # one method and learner of Fig. 3 (the subject is the lock, not what runs: a run of one
    # kernel, which compiles in seconds where Fig. 3's set takes a minute in a fresh cache)
    args = ["-m", "predtransfer", "figure=fig3", *tiny(results), "figure.controls=[]",
            "figure.methods=[no_transfer]", "figure.learners=[q_learning]"]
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
    assert "(0 already stored, 2 run)" in out  # 1 learner x 1 condition x 2 seeds


# ----------------------------------------------------------------------------- progress
def test_progress_in_a_log_is_plain_lines_and_compiling_is_announced(tmp_path):
    """stderr to a pipe: whole lines, no carriage returns; the first run of this code in a
    fresh numba cache says it compiles, the second (cache warm) does not; a sweep says which
    point of how many it is at."""
    env = {**os.environ, "PREDTRANSFER_NUMBA_CACHE_ROOT": str(tmp_path / "cache")}
    env.pop("NUMBA_CACHE_DIR", None)
    args = [sys.executable, "-m", "predtransfer", "-m", "figure=fig3",
            "figure.learners=[q_learning]", "figure.methods=[no_transfer]",
            "figure.controls=[]", "run.seed=0",
            "run.seeds=2", "run.steps=500", "run.train_steps=500", "run.jobs=1",
            "learner.alpha=0.1,0.2",
            f"run.results_dir={tmp_path}/a${{learner.alpha}}"]
    args.remove("run.seed=0")
    first = subprocess.run(args, capture_output=True, text=True, env=env)
    assert first.returncode == 0, first.stderr
    assert "\r" not in first.stderr
    assert "compiling 1 kernel (" in first.stderr and "kernels ready" in first.stderr
    assert "[sweep point 1 of 2]" in first.stdout and "[sweep point 2 of 2]" in first.stdout
    assert "[sweep of 2 figures] 4/4 runs" in first.stderr  # the sweep's runs: one stream
    again = subprocess.run([a.replace("0.1,0.2", "0.3") for a in args], capture_output=True,
                           text=True, env=env)
    assert again.returncode == 0 and "compiling" not in again.stderr


# ------------------------------------------------------------------ an installed package
def test_an_installed_package_runs_a_figure_from_any_directory(tmp_path):
    """pip install . (into a folder of its own, the dependencies from this environment), then
    a figure from an unrelated directory: the configs, maps and enclosures ship with it."""
    site, elsewhere, source = tmp_path / "site", tmp_path / "elsewhere", tmp_path / "source"
    elsewhere.mkdir()
    for name in ("predtransfer", "conf", "experiments"):  # a copy: a build leaves build/ in it
        shutil.copytree(ROOT / name, source / name,
                        ignore=shutil.ignore_patterns("__pycache__", "*.egg-info"))
    for name in ("pyproject.toml", "README.md", "LICENSE"):  # the metadata's files
        shutil.copy2(ROOT / name, source)
    subprocess.run([sys.executable, "-m", "pip", "install", "-q", "--no-deps", "--target",
                    str(site), str(source)], check=True, capture_output=True)
    assert (site / "predtransfer" / "conf" / "figure" / "fig3.yaml").is_file()
    assert (site / "predtransfer" / "conf" / "experiment" / "readings.yaml").is_file()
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
    study = subprocess.run([sys.executable, "-m", "predtransfer", "experiment=readings",
                            "--cfg", "job"], cwd=elsewhere, env=env, capture_output=True,
                           text=True)  # the studies ship as the config group experiment
    assert study.returncode == 0 and "kind: readings" in study.stdout, study.stderr


def test_cli_bad_input_is_one_line_and_touches_nothing(tmp_path):
    bad = tmp_path / "bad.txt"
    bad.write_text("#####\n#S.G#\n###\n")
    results = tmp_path / "results"
    # something stored to keep: runs, a trained agent and a figure (two of Fig. 3's kernels, not
    # its whole set: the subject is that nothing stored changes, not what is stored)
    main(make_cfg(["figure=fig3", *tiny(results), "figure.learners=[q_learning]",
                   "figure.methods=[no_transfer,prediction]", "figure.controls=[]"]))
    before = {p: p.read_bytes() for p in results.rglob("*") if p.is_file()}
    assert {p.suffix for p in before} >= {".parquet", ".png"}  # runs and a figure to keep
    proc = subprocess.run(
        [sys.executable, "-m", "predtransfer", "figure=fig3", f"env.test_map={bad}",
         f"run.results_dir={results}", f"hydra.run.dir={tmp_path / 'hydra'}"],
        capture_output=True, text=True)
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in proc.stderr
    assert "env.test_map" in lines[0] and "ragged rows" in lines[0]
    after = {p: p.read_bytes() for p in results.rglob("*") if p.is_file()}
    assert after == before



def test_a_file_that_cannot_be_written_is_one_line_and_the_rerun_completes(tmp_path):
    """A capped file size (what a full disk also gives: a write that fails): one line
    naming the file, exit 2, no temporary left behind (in the runs or the training cache),
    and the same command without the cap completes."""
    import resource
    results = tmp_path / "r"
    args = [sys.executable, "-m", "predtransfer", "figure=fig3", *tiny(results),
            "figure.learners=[q_learning]", "figure.methods=[no_transfer,prediction]",
            "figure.controls=[]", f"hydra.run.dir={tmp_path / 'hydra'}"]
    capped = subprocess.run(args, capture_output=True, text=True, preexec_fn=lambda: (
        resource.setrlimit(resource.RLIMIT_FSIZE, (2000, 2000))))
    assert capped.returncode == 2 and "Traceback" not in capped.stderr, capped.stderr
    last = capped.stderr.strip().splitlines()[-1]
    assert last.startswith("predtransfer: error: ") and "cannot be written (File too large)" in last
    assert str(results) in last
    assert not list(results.rglob("*.tmp"))
    done = subprocess.run(args, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert "4 run)" in done.stdout


def test_sigterm_says_interrupted_as_ctrl_c_does(tmp_path):
    """A kill (SIGTERM, what a scheduler sends) mid-run: the interrupted line and exit code
    of Ctrl-C, no traceback."""
    import signal
    args = [sys.executable, "-m", "predtransfer", "figure=fig3", "run.seeds=1000",
            "run.steps=20000", "run.train_steps=20000", "run.jobs=1",
            f"run.results_dir={tmp_path / 'r'}", "figure.learners=[q_learning]",
            "figure.methods=[no_transfer]", "figure.controls=[]",
            f"hydra.run.dir={tmp_path / 'hydra'}"]
    proc = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    said = []
    for line in proc.stderr:  # the progress line: runs are under way
        said.append(line)
        if "runs, " in line:
            break
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=60)
    err = "".join(said) + err
    assert proc.returncode == 130, err
    assert "Traceback" not in err
    assert "predtransfer: interrupted; " in err and "run the same command again" in err
