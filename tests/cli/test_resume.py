"""Killing a real sweep at a random moment and running it again gives the uninterrupted
results."""
import os
import signal
import subprocess
import sys
import time

import pandas as pd

from predtransfer.run import store
from tests.helpers import stored_results

ARGS = ["figure=fig3", "run.seeds=3", "run.steps=100000", "run.train_steps=20000", "run.jobs=2",
        "run.curve_points=50", "run.bootstrap=50"]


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
