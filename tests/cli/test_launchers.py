"""A small multirun through Hydra's submitit_local launcher (and, where `make ray` installed
it, the Ray launcher), for real, gives the local runner's results bit for bit."""
import subprocess
import sys

import pandas as pd
import pytest

from tests.helpers import stored_results

SWEEP = ["figure=fig3", "figure.learners=[q_learning]", "figure.methods=[no_transfer,prediction]",
         "figure.controls=[]", "learner.alpha=0.1,0.2", "run.seeds=2", "run.steps=3000", "run.train_steps=3000",
         "run.jobs=1", "run.curve_points=20", "run.bootstrap=50"]


def _multirun(tmp_path, name, *launcher):
    subprocess.run([sys.executable, "-m", "predtransfer", "-m", *launcher, *SWEEP,
                    f"run.results_dir={tmp_path / name}/alpha_${{learner.alpha}}",
                    f"hydra.sweep.dir={tmp_path / name}/hydra"],
                   check=True, capture_output=True, text=True)


def _matches_local(tmp_path, name, launcher):
    """The sweep through ``launcher`` stores the very results of the local runner's."""
    _multirun(tmp_path, "local")
    _multirun(tmp_path, name, launcher)
    for alpha in ("0.1", "0.2"):
        local = stored_results(tmp_path / "local" / f"alpha_{alpha}")
        other = stored_results(tmp_path / name / f"alpha_{alpha}")
        assert len(local[0]) == 4  # 2 methods x 2 seeds
        pd.testing.assert_frame_equal(local[0], other[0])
        pd.testing.assert_frame_equal(local[1], other[1])
    assert not stored_results(tmp_path / "local" / "alpha_0.1")[0].cost_of_learning.equals(
        stored_results(tmp_path / "local" / "alpha_0.2")[0].cost_of_learning)  # the sweep did sweep


def test_submitit_local_multirun_matches_the_local_runner(tmp_path):
    _matches_local(tmp_path, "submitit", "hydra/launcher=submitit_local")


def test_ray_multirun_matches_the_local_runner(tmp_path):
    """Runs only where `make ray` installed the Ray launcher (`make ray` runs it); the default
    install leaves Ray out (240 MB)."""
    pytest.importorskip("hydra_plugins.hydra_ray_launcher")
    _matches_local(tmp_path, "ray", "hydra/launcher=ray")


def test_an_optuna_sweep_optimises_the_objective_a_run_returns(tmp_path):
    """hydra/sweeper=optuna over learner.alpha: each trial's value is run.objective's mean
    over its stored runs (cli.objective), and the best one Optuna reports is one of them."""
    pytest.importorskip("hydra_plugins.hydra_optuna_sweeper")
    proc = subprocess.run(
        [sys.executable, "-m", "predtransfer", "-m", "hydra/sweeper=optuna",
         "hydra.sweeper.n_trials=3", "hydra.sweeper.direction=maximize",
         "hydra.sweeper.sampler.seed=1", *[a for a in SWEEP if not a.startswith(
             ("learner.alpha", "figure.methods"))], "figure.methods=[no_transfer]",
         "learner.alpha=interval(0.05,0.5)", f"run.results_dir={tmp_path}/a${{learner.alpha}}",
         f"hydra.sweep.dir={tmp_path}/hydra"], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr[-2000:]
    values = {}
    for folder in tmp_path.glob("a*"):
        summary = stored_results(folder)[0]
        assert len(summary) == 2  # no transfer, 2 seeds
        values[folder.name[1:]] = summary.cost_of_learning.mean()
    assert len(values) == 3
    best = max(values.values())
    reported = [line for line in proc.stdout.splitlines() if "Best value:" in line]
    assert reported and float(reported[-1].split("Best value:")[1]) == pytest.approx(best)
