"""Killing a real sweep at a random moment and running it again gives the uninterrupted results;
runs stored in another results folder are copied only when copying equals computing them."""
import json
import os
import signal
import subprocess
import sys
import time

import pandas as pd
import pytest

from predtransfer import store

from conftest import make_cfg, stored_results, tiny

ARGS = ["figure=fig3", "run.seeds=6", "run.steps=300000", "run.train_steps=50000", "run.jobs=2",
        "run.curve_points=50", "run.bootstrap=50"]


def _cmd(results, tmp_path):
    return [sys.executable, "-m", "predtransfer", *ARGS, f"run.results_dir={results}",
            f"hydra.run.dir={tmp_path / 'hydra'}"]




def test_killed_sweep_resumes_to_exactly_the_uninterrupted_results(tmp_path):
    reference, killed = tmp_path / "reference", tmp_path / "killed"
    subprocess.run(_cmd(reference, tmp_path), check=True, capture_output=True)
    total = len(list(store.runs_dir(reference, "fig3").glob("*.summary.parquet")))

    proc = subprocess.Popen(_cmd(killed, tmp_path), start_new_session=True,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    runs = store.runs_dir(killed, "fig3")
    deadline = time.monotonic() + 120
    while len(list(runs.glob("*.summary.parquet"))) < 5 and time.monotonic() < deadline:
        time.sleep(0.01)
    os.killpg(proc.pid, signal.SIGKILL)  # the main process and its joblib workers, mid-write
    proc.wait()
    at_kill = len(list(runs.glob("*.summary.parquet")))
    assert 0 < at_kill < total, "the kill did not land mid-sweep"
    assert not (runs / "manifest.json").exists()

    rerun = subprocess.run(_cmd(killed, tmp_path), check=True, capture_output=True, text=True)
    assert f"({at_kill} already stored, {total - at_kill} run)" in rerun.stdout
    assert not list(runs.glob(".*.tmp"))
    ref_summary, ref_curves = stored_results(reference)
    got_summary, got_curves = stored_results(killed)
    pd.testing.assert_frame_equal(ref_summary, got_summary)
    pd.testing.assert_frame_equal(ref_curves, got_curves)


def test_runs_from_another_code_version_are_flagged_and_recompute_reruns(tmp_path, capsys):
    from predtransfer.__main__ import main
    cfg = make_cfg(["figure=fig3", *tiny(tmp_path)])
    main(cfg)
    d = store.runs_dir(tmp_path, "fig3")
    first = sorted(d.glob("*.summary.parquet"))[0]
    row = pd.read_parquet(first)
    row["git_commit"] = "0123456789abcdef-old"
    row.to_parquet(first, index=False)
    rid = first.name[:-len(".summary.parquet")]   # as that version would have stored it whole
    store.checksum_file(d, rid).write_text(json.dumps(
        {p.name: store._digest(p) for p in store.run_files(d, rid)}))
    capsys.readouterr()
    main(cfg)
    out = capsys.readouterr().out
    assert "other code versions (0123456789ab)" in out and "0 run)" in out
    main(make_cfg(["figure=fig3", *tiny(tmp_path), "run.recompute=true"]))
    out = capsys.readouterr().out
    assert "(0 already stored" in out
    assert pd.read_parquet(first)["git_commit"].iloc[0] != "0123456789abcdef-old"


CLEAN = "c0ffee" * 6 + "abcd"  # a commit of a clean checkout, as store.git_commit gives it


def _run_counting(monkeypatch, overrides):
    """Run a tiny fig3 with ``overrides``; the seeds of the runs actually computed."""
    from predtransfer import experiment
    from predtransfer.__main__ import main
    real, computed = experiment.run_one, []

    def run_one(cond, seed, cache_dir=None):
        if cond["steps"] == 400:  # not runner._warm_up's tiny compile runs
            computed.append(seed)
        return real(cond, seed, cache_dir)

    monkeypatch.setattr(experiment, "run_one", run_one)
    main(make_cfg(["figure=fig3", *overrides]))
    return computed


def test_runs_stored_elsewhere_by_this_commit_are_copied_and_equal_computing_them(
        tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(store, "git_commit", lambda root=None: CLEAN)
    a, b, fresh = tmp_path / "a", tmp_path / "b", tmp_path / "fresh"
    _run_counting(monkeypatch, tiny(a))                       # seeds 0 and 1
    capsys.readouterr()
    computed = _run_counting(monkeypatch, tiny(b, "run.seeds=3", f"run.reuse_from=[{a}]"))
    out = capsys.readouterr().out
    n_conds = len(list(store.runs_dir(a, "fig3").glob("*.sha256"))) // 2
    assert sorted(computed) == [2] * n_conds                  # only the new seed is run
    assert f"{2 * n_conds} runs copied from {store.runs_dir(a, 'fig3').resolve()}" in out
    for rid in store.manifest_run_ids(store.runs_dir(a, "fig3")):  # the very files
        for got, want in zip(store.run_files(store.runs_dir(b, "fig3"), rid),
                             store.run_files(store.runs_dir(a, "fig3"), rid)):
            assert got.read_bytes() == want.read_bytes()
    # the oracle: a folder whose runs were all computed holds the same results
    assert len(_run_counting(monkeypatch, tiny(fresh, "run.seeds=3", "run.reuse_from=[]"))) \
        == 3 * n_conds
    for got, want in zip(stored_results(b), stored_results(fresh)):
        pd.testing.assert_frame_equal(got, want)


@pytest.mark.parametrize("case", ["other commit", "dirty checkout", "damaged", "recompute"])
def test_runs_elsewhere_are_not_copied_unless_whole_and_made_by_this_clean_commit(
        tmp_path, monkeypatch, case):
    monkeypatch.setattr(store, "git_commit",
                        lambda root=None: CLEAN + "-dirty" if case == "dirty checkout" else CLEAN)
    a, b = tmp_path / "a", tmp_path / "b"
    _run_counting(monkeypatch, tiny(a))
    source = store.runs_dir(a, "fig3")
    n_runs = len(list(source.glob("*.sha256")))
    extra = []
    if case == "other commit":
        monkeypatch.setattr(store, "git_commit", lambda root=None: "f" * 40)
    elif case == "damaged":
        victim = sorted(source.glob("*.curve.parquet"))[0]
        victim.write_bytes(victim.read_bytes()[:-10])
    elif case == "recompute":
        extra = ["run.recompute=true"]
    computed = _run_counting(monkeypatch, tiny(b, f"run.reuse_from=[{a}]", *extra))
    assert len(computed) == (1 if case == "damaged" else n_runs)
