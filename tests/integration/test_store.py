"""Stored files verified on read: damaged runs, the rows cache, the trained-agent cache;
runs copied from another results folder only when copying equals computing them. A figure's
runs are stored by runner.run_figure, the part of cli.main that runs and stores (its drawing,
three quarters of a tiny figure's time, is tests/integration/test_pipeline.py's)."""
import json
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import pytest

from predtransfer.run import runner, store
from predtransfer.run.conditions import conditions
from tests.helpers import make_cfg, stored_results, tiny, truncate


@pytest.mark.parametrize("kind", ["curve.parquet", "summary.parquet", "sha256"])
def test_a_damaged_stored_run_is_named_and_recomputed(tmp_path, capsys, kind):
    cfg = make_cfg(["figure=fig3", *tiny(tmp_path)])
    runner.run_figure(cfg)
    reference = stored_results(tmp_path)
    runs = store.runs_dir(tmp_path, "fig3")
    victim = sorted(runs.glob(f"*.{kind}"))[3]
    truncate(victim)
    capsys.readouterr()
    runner.run_figure(cfg)
    out = capsys.readouterr()
    damaged = [ln for ln in out.err.splitlines() if "damaged" in ln]
    assert len(damaged) == 1 and victim.stem.split(".")[0] in damaged[0], out.err
    # fig3, tiny: 2 learners x (9 conditions x 2 seeds + 4 taus' tuning runs x 1 seed)
    assert "(43 already stored, 1 run)" in out.out
    for got, want in zip(stored_results(tmp_path), reference):
        assert got.equals(want)


def _each_run(directory, kind):
    """A figure's rows read run by run, as the store read them before it kept a cache."""
    index = store.CACHE_KINDS[kind]
    return pd.concat([pd.read_parquet(store.run_files(directory, rid)[index])
                      for rid in store.manifest_run_ids(directory)], ignore_index=True)


def test_the_rows_cache_gives_the_runs_own_rows_and_follows_them(tmp_path):
    runner.run_figure(make_cfg(["figure=fig3", *tiny(tmp_path)]))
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
                    {**row, "cost_of_learning": 123.5}, domain_metrics=["prediction_accuracy"])
    got = store.load_summary(runs)
    assert got.equals(_each_run(runs, "summary"))
    assert got.set_index("run_id").loc[rid, "cost_of_learning"] == 123.5


def test_the_rows_cache_keeps_an_entry_per_set_of_runs(tmp_path, monkeypatch):
    """A study's readings read one runs folder for different sets of runs: each set's rows
    come from its own cache entry (no run file read again), equal to the runs' own rows; the
    entries used last are kept, up to ROWS_CACHE_ENTRIES."""
    runner.run_figure(make_cfg(["figure=fig3", *tiny(tmp_path)]))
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
    runner.run_figure(make_cfg(["figure=fig3", *tiny(tmp_path)]))
    runs = store.runs_dir(tmp_path, "fig3")
    want = _each_run(runs, "summary")
    store.load_summary(runs)
    (cache,) = runs.glob(".rows-summary-*.parquet")
    truncate(cache)
    assert store.load_summary(runs).equals(want)
    # another valid parquet file in its place, its key file untouched: the digest tells
    want.assign(cost_of_learning=0.0).to_parquet(cache, index=False)
    assert store.load_summary(runs).equals(want)


def test_a_damaged_training_cache_is_named_and_retrained(tmp_path, capsys):
    cfg = make_cfg(["figure=fig3", "figure.learners=[model_based]", "figure.methods=[prediction]",
                    "figure.controls=[]", "run.train_steps=3000", "run.steps=500"])
    (cond,) = conditions(cfg)
    fresh, _ = runner.run_one(cond, 1, cache_dir=tmp_path)
    (npz,) = tmp_path.glob("*.npz")
    for damage in (lambda p: truncate(p), lambda p: p.write_bytes(
            p.read_bytes()[:200] + b"\0" * (len(p.read_bytes()) - 200))):
        damage(npz)
        capsys.readouterr()
        again, _ = runner.run_one(cond, 1, cache_dir=tmp_path)
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and "damaged training cache" in err[0] and str(npz) in err[0]
        assert np.array_equal(again, fresh)
        runner.run_one(cond, 1, cache_dir=tmp_path)       # stored whole again: no report
        assert capsys.readouterr().err == ""


def test_runs_from_another_code_version_are_flagged_and_recompute_reruns(tmp_path, capsys):
    cfg = make_cfg(["figure=fig3", *tiny(tmp_path)])
    runner.run_figure(cfg)
    d = store.runs_dir(tmp_path, "fig3")
    first = sorted(d.glob("*.summary.parquet"))[0]
    row = pd.read_parquet(first)
    row["git_commit"] = "0123456789abcdef-old"
    row.to_parquet(first, index=False)
    rid = first.name[:-len(".summary.parquet")]   # as that version would have stored it whole
    store.checksum_file(d, rid).write_text(json.dumps(
        {p.name: store._digest(p) for p in store.run_files(d, rid)}))
    capsys.readouterr()
    runner.run_figure(cfg)
    out = capsys.readouterr().out
    assert "other code versions (0123456789ab)" in out and "0 run)" in out
    runner.run_figure(make_cfg(["figure=fig3", *tiny(tmp_path), "run.recompute=true"]))
    out = capsys.readouterr().out
    assert "(0 already stored" in out
    assert pd.read_parquet(first)["git_commit"].iloc[0] != "0123456789abcdef-old"


CLEAN = "c0ffee" * 6 + "abcd"  # a commit of a clean checkout, as store.git_commit gives it


def _run_counting(monkeypatch, overrides):
    """Run a tiny fig3 with ``overrides``; the seeds of the runs actually computed."""
    real, computed = runner._task, []

    def task(cond, seed, *args):
        out = real(cond, seed, *args)
        if out["rid"] is not None:  # a stored run's, not a warm-up's or a pilot's
            computed.append(seed)
        return out

    monkeypatch.setattr(runner, "_task", task)
    runner.run_figure(make_cfg(["figure=fig3", *overrides]))
    return computed


def test_runs_stored_elsewhere_by_this_commit_are_copied_and_equal_computing_them(
        tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(store, "git_commit", lambda root=None: CLEAN)
    a, b, fresh = tmp_path / "a", tmp_path / "b", tmp_path / "fresh"
    same = "method.abstract_policy.tuning_share=0"  # every condition on run.seeds' seeds
    _run_counting(monkeypatch, tiny(a, same))                       # seeds 0 and 1
    capsys.readouterr()
    computed = _run_counting(monkeypatch, tiny(b, same, "run.seeds=3", f"run.reuse_from=[{a}]"))
    out = capsys.readouterr().out
    n_conds = len(list(store.runs_dir(a, "fig3").glob("*.sha256"))) // 2
    assert sorted(computed) == [2] * n_conds                  # only the new seed is run
    assert f"{2 * n_conds} runs copied from {store.runs_dir(a, 'fig3').resolve()}" in out
    for rid in store.manifest_run_ids(store.runs_dir(a, "fig3")):  # the very files
        for got, want in zip(store.run_files(store.runs_dir(b, "fig3"), rid),
                             store.run_files(store.runs_dir(a, "fig3"), rid)):
            assert got.read_bytes() == want.read_bytes()
    # the oracle: a folder whose runs were all computed holds the same results
    assert len(_run_counting(monkeypatch, tiny(fresh, same, "run.seeds=3", "run.reuse_from=[]"))) \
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
