"""Where runs compute (run/pool.py): a Dask cluster gives the local runner's results bit for bit,
a worker writes nothing (the driver stores: run/runner.py), and the runs of several figures
are one stream in which a run two of them share is run once."""
import json
import pickle
import subprocess
import sys
from types import SimpleNamespace

import pytest

from predtransfer.errors import InputError
from predtransfer.run import conditions, pool, runner, store
from predtransfer.run.config import validate
from tests.helpers import full_collections_while_sleeping, make_cfg, stored_results, tiny


def _fig3(root, *extra):
    # compute_matched (a pilot), shared training (a cache), two learners: every kind of task
    return make_cfg(["figure=fig3", *tiny(root), "run.jobs=2", *extra])


@pytest.mark.parametrize("backend, engine", [("dask", "distributed"), ("ray", "ray")])
def test_a_cluster_gives_the_local_runners_results_bit_for_bit(tmp_path, backend, engine):
    """A local Dask cluster (make test) and a local Ray instance (where `make ray` installed
    Ray: `make ray` runs it) against loky: every stored run and pilot budget the same."""
    pytest.importorskip(engine)
    runner.run_figure(_fig3(tmp_path / "loky"))
    runner.run_figure(_fig3(tmp_path / backend, f"run.backend={backend}"))
    for got, want in zip(stored_results(tmp_path / backend), stored_results(tmp_path / "loky")):
        assert got.equals(want)
    pilots = sorted(p.read_text() for p in (tmp_path / backend).glob("cache/training/pilot/*"))
    assert pilots and pilots == sorted(
        p.read_text() for p in (tmp_path / "loky").glob("cache/training/pilot/*"))


def test_a_worker_writes_nothing_and_returns_what_the_driver_stores(tmp_path, monkeypatch):
    cfg = _fig3(tmp_path)
    cond = next(c for c in conditions.conditions(cfg) if "pilot" in c)

    def refuse(*args, **kwargs):
        raise AssertionError("a worker wrote a file")

    for module, name in ((store, "atomic_write"), (store, "write_run"),
                         (runner, "store_trained"), (runner, "store_trained_bytes"),
                         (runner, "store_budget")):
        monkeypatch.setattr(module, name, refuse)
    out = runner._task(cond, 1, None, 3.0, "c0ffee", conditions.run_id(cond, 1), "tag")
    assert not list(tmp_path.rglob("*"))
    assert out["tag"] == "tag" and out["rid"] == conditions.run_id(cond, 1)
    assert out["summary"]["git_commit"] == "c0ffee" and len(out["steps"]) == len(
        out["cumulative"])
    monkeypatch.undo()
    cached = tmp_path / "agent.npz"  # the agent as trained, before its test went on learning
    runner.store_trained_bytes(cached, out["new_training"])
    arrays, _ = runner.load_trained(cached)
    _, p_train, train_seed, _ = runner.run_params(cond, 1, 3.0)
    trained, _ = runner.trained_agent(cond, p_train, train_seed)
    for name, array in arrays.items():
        assert (array == getattr(trained, name)).all(), name
    assert pickle.loads(pickle.dumps(out))["rid"] == out["rid"]  # it crosses processes


# What a worker doing a run must not load: the driver's encoding, analysis and config (pandas
# and pyarrow alone are 80 MB a worker, against one run's budget of 250 MB: make bench).
# scipy it does load: the optimum as yardstick of a stochastic task (core/optimality.py).
DRIVER_ONLY = ("pandas", "pyarrow", "matplotlib", "statsmodels", "hydra")
WORKER = """
import json, sys
from predtransfer.run import runner
cond = json.loads(sys.stdin.read())
out = runner._task(cond, 1, None, None, "c0ffee", "rid", "tag")
assert out["new_training"] is not None and len(out["steps"])
print(json.dumps(sorted(m for m in sys.modules if m.split(".")[0] in %r)))
""" % (DRIVER_ONLY,)


def test_a_worker_doing_a_run_loads_none_of_the_drivers_libraries(tmp_path):
    cond = next(c for c in conditions.conditions(_fig3(tmp_path)) if c["method"] == "prediction")
    out = subprocess.run([sys.executable, "-c", WORKER], input=json.dumps(cond),
                         capture_output=True, text=True, check=True)
    assert json.loads(out.stdout) == []


def test_a_run_two_figures_share_is_run_once_in_their_one_stream(tmp_path, monkeypatch,
                                                                  capsys):
    real, computed = runner._task, []

    def task(cond, seed, *args):
        out = real(cond, seed, *args)
        if out["rid"] is not None:
            computed.append(out["rid"])
        return out

    monkeypatch.setattr(runner, "_task", task)
    # one figure under two method lists: the same runs folder, no transfer's 2 runs in both
    one = make_cfg(["figure=fig3", *tiny(tmp_path), "figure.methods=[no_transfer]",
                    "figure.controls=[]", "figure.learners=[q_learning]"])
    two = make_cfg(["figure=fig3", *tiny(tmp_path), "figure.methods=[no_transfer,prediction]",
                    "figure.controls=[]", "figure.learners=[q_learning]"])
    ids = runner.run_figures([one, two], "both")
    assert set(ids[0]) < set(ids[1])
    assert sorted(computed) == sorted(ids[1]) and len(computed) == 4  # each run once
    assert "[both] 4 runs (0 already stored, 4 run)" in capsys.readouterr().out
    for rids in ids:
        assert all(store.is_stored(store.runs_dir(tmp_path, "fig3"), r) for r in rids)


def _drawn_ahead(calls, log, ahead=2):
    """A stream as joblib's draws calls: ``ahead`` of them out (two workers) before the
    first result comes back, then one more as each result is handed back; each call drawn
    logged as (tag, budget), none run: a result is its tag and a made-up pilot summary
    (backups a step 2 + seed)."""
    def result(call):
        _, (_, seed, _, _, _, rid, tag), _ = call
        return {"tag": tag, "rid": rid, "seconds": 0.0, "new_training": None,
                "summary": {"updates_per_step": 1.0, "predictions_per_step": 0.0,
                            "backups_per_step": 2.0 + seed}}
    flight = []
    for call in calls:
        log.append((call[1][6], call[1][3]))
        flight.append(call)
        if len(flight) > ahead:
            yield result(flight.pop(0))
    while flight:
        yield result(flight.pop(0))


@pytest.mark.parametrize("fillers", [True, False])
def test_the_controls_wait_for_their_pilots_budget_and_nothing_else_does(tmp_path, fillers):
    """Fig. 3's model-based compute-matched control: its 5 pilot runs go first, the runs that
    need no budget go on while they run (no barrier), and the control's runs go out only with
    the budget, the mean of the pilots' backups a step (2, 3, 4, 5, 6: 4.0); with nothing else
    to run, in a second stream after the pilots."""
    cfg = make_cfg(["figure=fig3", *tiny(tmp_path)])
    fig = SimpleNamespace(cache_dir=tmp_path / "cache")
    todo = [(c, s, conditions.run_id(c, s), fig) for c in conditions.conditions(cfg)
            for s in range(c["n_seeds"]) if fillers or "pilot" in c]
    pilots = runner._Pilots(todo)
    assert len(pilots.tasks) == 5
    tasks = pilots.tasks + [(("runs", rid), c, s, fig.cache_dir, rid) for c, s, rid, _ in todo]
    controls = {t[0] for t in tasks if "pilot" in t[1]}
    log, ended, drawn_meanwhile = [], [], None
    for out in pilots.results(lambda calls: _drawn_ahead(calls, log), tasks, "c0ffee", {}):
        if out["rid"] is None:
            pilots.add(out)
            if out["tag"] == pilots.tasks[-1][0]:  # the last pilot: drawn while they ran
                drawn_meanwhile = [tag for tag, _ in log[5:]]
        ended.append(out["tag"])
    assert sorted(ended, key=str) == sorted((t[0] for t in tasks), key=str)  # each once
    assert [tag for tag, _ in log[:5]] == [t[0] for t in pilots.tasks]
    assert all(budget == 4.0 for tag, budget in log if tag in controls)
    assert all(budget is None for tag, budget in log if tag not in controls)
    assert not controls & set(drawn_meanwhile)
    assert bool(drawn_meanwhile) == fillers  # the workers kept busy while the pilots ran
    stored = json.loads(next((tmp_path / "cache" / "pilot").glob("*.json")).read_text())
    assert stored["budget"] == 4.0 and stored["per_seed"] == [2.0, 3.0, 4.0, 5.0, 6.0]


def test_a_worker_does_not_collect_its_garbage_every_second():
    """loky checks a worker's memory after its tasks with psutil (a dependency for it), and
    collects the worker's garbage only if it has grown; without psutil it runs a full
    gc.collect() every second (slow with numba's objects loaded: docs/performance.md). Each
    worker sleeps through 2.4 s of tasks: one collection at most (loky's reference
    measurement, after its first task), where there would be 2."""
    from joblib import delayed
    out = pool.local(2)(delayed(full_collections_while_sleeping)(0.3) for _ in range(16))
    last = {}
    for pid, count in out:
        last[pid] = max(count, last.get(pid, 0))
    assert last and max(last.values()) <= 1, last


def test_a_backend_that_is_not_installed_is_refused_before_any_run(tmp_path, monkeypatch):
    def missing(name, *args, **kwargs):
        if name.split(".")[0] in ("ray", "distributed"):
            raise ImportError(name)
        return real_import(name, *args, **kwargs)

    real_import = __builtins__["__import__"] if isinstance(__builtins__, dict) \
        else __builtins__.__import__
    monkeypatch.setattr("builtins.__import__", missing)
    for backend, extra, target in (("ray", "ray", "make ray"), ("dask", "cluster", "make test")):
        with pytest.raises(InputError) as e:
            validate(_fig3(tmp_path, f"run.backend={backend}"))
        assert e.value.where == "run.backend" and f"[{extra}]" in e.value.problem
        assert f"(or {target})" in e.value.problem
    assert not tmp_path.exists() or not list(tmp_path.iterdir())
    assert pool.BACKENDS == ("loky", "dask", "ray")
