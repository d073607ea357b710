import numpy as np
import pytest

from pathlib import Path

from predtransfer import algorithm as alg
from predtransfer.envs import grid

CONF = str(Path(__file__).resolve().parent.parent / "conf")
REWARDS = {"open": -0.01, "wall": -0.1, "lava": -1.0, "goal": 10.0}


def make_cfg(overrides=()):
    from predtransfer.config import compose
    return compose(overrides, config_dir=CONF)


def tiny(results_dir, *extra):
    """Overrides that shrink any figure to seconds."""
    return ["run.seeds=2", "run.steps=400", "run.train_steps=400", "run.curve_points=20",
            "run.bootstrap=50", "run.jobs=1", f"run.results_dir={results_dir}", *extra]


def study_folder(tmp_path, monkeypatch, studies: dict):
    """An experiments/ folder of the given study files ({name: YAML text}) in tmp_path, in
    place of the checkout's; returns tmp_path."""
    from predtransfer import study
    folder = tmp_path / "experiments"
    folder.mkdir()
    for name, text in studies.items():
        (folder / f"{name}.yaml").write_text(text)
    monkeypatch.setattr(study, "EXPERIMENTS_DIR", folder)
    return tmp_path


def params(learner="q_learning", method="no_transfer", **kw):
    """Params of one condition, taken from the default config (so tests use real values)."""
    cfg = make_cfg([f"figure.methods=[{method}]", f"figure.learners=[{learner}]"])
    from predtransfer.experiment import conditions
    p = dict(conditions(cfg)[0]["params"])
    p.update(kw)
    return alg.Params(**p)


def stored_results(results_dir, figure="fig3"):
    """A figure's stored summary rows (less wall time) and curves, in a fixed order, so two
    result folders can be compared bit for bit."""
    from predtransfer import store
    d = store.runs_dir(results_dir, figure)
    s = store.load_summary(d).drop(columns=["wall_seconds"]).sort_values("run_id")
    c = store.load_curves(d).sort_values(["method", "learner", "variant", "seed", "step"])
    return s.reset_index(drop=True), c.reset_index(drop=True)


@pytest.fixture(scope="session")
def test1():
    return grid.compile_grid(grid.load_map("test1"), REWARDS)


@pytest.fixture(scope="session")
def train_env():
    return grid.compile_grid(grid.load_map("train"), REWARDS)
