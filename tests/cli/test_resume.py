"""Killing a real sweep at a random moment and running it again gives the uninterrupted
results."""
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd

from predtransfer.run import store
from tests.helpers import stored_results

# Fig. 3's four methods on 3 seeds each (no controls, no tuning runs: the subject is the process)
ARGS = ["figure=fig3", "run.seeds=3", "run.steps=100000", "run.train_steps=20000", "run.jobs=2",
        "run.curve_points=50", "run.bootstrap=50", "figure.controls=[]",
        "method.abstract_policy.tuning_share=0"]


def _cmd(results, tmp_path):
    return [sys.executable, "-m", "predtransfer", *ARGS, f"run.results_dir={results}",
            f"hydra.run.dir={tmp_path / 'hydra'}"]


def _stored_whole(runs) -> int:
    """Runs stored whole: a run's checksum file, written last, marks it so (a killed writer
    may leave a run's parquet files without it: that run is not stored, and is rerun)."""
    return len(list(runs.glob("*.sha256")))


def test_killed_sweep_resumes_to_exactly_the_uninterrupted_results(tmp_path):
    reference, killed = tmp_path / "reference", tmp_path / "killed"
    subprocess.run(_cmd(reference, tmp_path), check=True, capture_output=True)
    total = _stored_whole(store.runs_dir(reference, "fig3"))

    proc = subprocess.Popen(_cmd(killed, tmp_path), start_new_session=True,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    runs = store.runs_dir(killed, "fig3")
    deadline = time.monotonic() + 120
    while _stored_whole(runs) < 5 and time.monotonic() < deadline:
        time.sleep(0.01)
    os.killpg(proc.pid, signal.SIGKILL)  # the main process and its joblib workers, mid-write
    proc.wait()
    at_kill = _stored_whole(runs)
    assert 0 < at_kill < total, "the kill did not land mid-sweep"
    assert not (runs / "manifest.json").exists()

    rerun = subprocess.run(_cmd(killed, tmp_path), check=True, capture_output=True, text=True)
    assert f"({at_kill} already stored, {total - at_kill} run)" in rerun.stdout
    assert not list(runs.glob(".*.tmp"))
    ref_summary, ref_curves = stored_results(reference)
    got_summary, got_curves = stored_results(killed)
    pd.testing.assert_frame_equal(ref_summary, got_summary)
    pd.testing.assert_frame_equal(ref_curves, got_curves)


def _children(pid) -> set:
    """The processes whose parent is ``pid`` (Linux's /proc)."""
    out = set()
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[1]) == pid:
            out.add(int(stat.parent.name))
    return out


def _alive(pids) -> set:
    return {p for p in pids if Path(f"/proc/{p}").exists()
            and Path(f"/proc/{p}/stat").read_text().rsplit(")", 1)[1].split()[0] != "Z"}


def _start_and_wait_for_runs(results, tmp_path, n):
    """The sweep started with Ctrl-C's default action (a shell's background job ignores it),
    once ``n`` of its runs are stored."""
    proc = subprocess.Popen(_cmd(results, tmp_path), start_new_session=True, text=True,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    runs, deadline = store.runs_dir(results, "fig3"), time.monotonic() + 180
    while _stored_whole(runs) < n and time.monotonic() < deadline and proc.poll() is None:
        time.sleep(0.05)
    assert proc.poll() is None, "the sweep ended before it could be stopped"
    return proc


def test_ctrl_c_stops_in_one_line_and_leaves_no_worker(tmp_path):
    proc = _start_and_wait_for_runs(tmp_path / "r", tmp_path, 2)
    workers = _children(proc.pid)
    os.killpg(proc.pid, signal.SIGINT)  # what Ctrl-C sends: the whole foreground group
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130
    lines = err.strip().splitlines()
    assert "Traceback" not in err and lines[-1].startswith("predtransfer: interrupted; ")
    # the runs the main process saw end, of Fig. 3's 3 seeds x 2 learners x 7 conditions; a
    # worker may have stored one more before it stopped
    said = re.search(r"interrupted; (\d+) of fig3's 42 runs stored: run the same command "
                     r"again to resume", lines[-1])
    assert said, lines[-1]
    assert int(said.group(1)) <= _stored_whole(store.runs_dir(tmp_path / "r", "fig3"))
    deadline = time.monotonic() + 10
    while _alive(workers) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert not _alive(workers)


def test_a_killed_main_process_takes_its_workers_with_it(tmp_path):
    """kill -9 of the main process alone (not its group): its joblib workers end within
    seconds instead of computing on (runner._start_worker)."""
    proc = _start_and_wait_for_runs(tmp_path / "r", tmp_path, 1)
    workers = _children(proc.pid)
    assert workers
    proc.kill()
    proc.wait()
    deadline = time.monotonic() + 10
    while _alive(workers) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert not _alive(workers)
