"""Pairs studies (predtransfer/pairs.py): generated grid pairs and MiniGrid pairs end to end at
a tiny size, the user's own pair from the command line, bad input, and the diagnosis."""
import json
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

from predtransfer import pairs, study
from predtransfer.config import compose
from predtransfer.envs import grid
from predtransfer.maps.generate import MapSpec, generate_pair

from conftest import study_folder

TINY = ["run.seeds=2", "run.steps=3000", "run.train_steps=3000", "run.curve_points=20",
        "run.bootstrap=50", "run.jobs=1"]
GENERATED = f"""\
# Question: a test.
question: Does G1 hold on two small generated pairs?
kind: pairs
figure: transfer
overrides: [{", ".join(TINY)}, "figure.methods=[no_transfer,prediction]"]
generate: {{pairs: 2, seed: 5, width: 12, height: 8, lava_pools: 2, pool_size: 3}}
readings:
  q_gamma0: []
  sample_mean: [method.prediction.predictor=sample_mean]
claims:
  G1: {{better: prediction, than: no_transfer, metric: cost_of_learning, text: "lower cost"}}
"""


@pytest.fixture
def studies(tmp_path, monkeypatch):
    return study_folder(tmp_path, monkeypatch, {"gen": GENERATED})


def test_a_generated_pairs_study_runs_end_to_end(studies):
    root = studies / "out" / "experiments"
    record = study.run("gen", [f"run.results_dir={root}"])
    cs = record["comparisons"]
    # 2 pairs x 2 readings x 2 learners, one claim
    assert len(cs) == 8 and {c["pair"] for c in cs} == {"seed5", "seed6"}
    summary = pd.read_parquet(root / "gen" / "summary.parquet")
    assert {"pair", "reading", "cost_of_learning", "method", "seed"} <= set(summary.columns)
    # no transfer's runs are shared by the readings: one id, run once
    runs = list((root / "gen" / "runs" / "seed5").glob("*.sha256"))
    assert len(runs) == 2 * 2 * 1 + 2 * 2 * 2     # learners x seeds x (none; 2 predictors)
    report = study.report_path(root, "gen").read_text()
    assert "## Pooled" in report and "seed6" in report
    for c in cs:  # every pair that fails is explained in the report
        if c["verdict"] != "reproduced":
            assert f"- {c['pair']} {c['reading']}" in report
    assert (root / "gen" / "differences.png").stat().st_size > 0
    assert b"/CreationDate" not in (root / "gen" / "differences.pdf").read_bytes()
    index = (studies / "out" / "EXPERIMENTS.md").read_text()
    assert "## gen" in index and "pairs reproduced" in index
    assert (root / "gen" / "maps" / "seed5" / "train.txt").read_text() == \
        generate_pair(5, MapSpec(width=12, height=8, lava_pools=2, pool_size=3))[0]


def _cli(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "predtransfer", *args], capture_output=True,
                          text=True, cwd=cwd)


MINIGRID_PAIR = ["env.train_id=MiniGrid-DistShift1-v0", "env.train_seed=0",
                 "env.test_id=MiniGrid-DistShift2-v0", "env.test_seed=0"]


def test_any_minigrid_pair_from_the_command_line(tmp_path):
    """The issue's command, exactly, at a tiny size: DIR/summary.parquet with the usual
    columns and the MiniGrid ones."""
    out = tmp_path / "DIR"
    r = _cli("experiment=minigrid", *MINIGRID_PAIR, "run.seeds=2", "run.train_steps=2000",
             "run.steps=2000", "run.curve_points=20", "run.bootstrap=50",
             f"run.results_dir={out}")
    assert r.returncode == 0, r.stderr[-2000:]
    s = pd.read_parquet(out / "summary.parquet")
    for col in ("method", "learner", "seed", "cost_of_learning", "lava_deaths",
                "episodes_to_first_success", "pair", "reading"):
        assert col in s.columns, col
    assert set(s.method) == {"no_transfer", "shared_features", "abstract_policy", "prediction",
                             "prediction_scratch"}
    assert set(s.seed) == {0, 1} and (s.env == "MiniGrid-DistShift2-v0@0").all()
    assert (s.lava_deaths >= s.lava_deaths_before_success).all()
    assert json.loads((out / "comparisons.json").read_text())["comparisons"]


@pytest.mark.parametrize("bad,expected", [
    ("env.test_id=MiniGrid-DistShift3-v0", "unknown Gymnasium id 'MiniGrid-DistShift3-v0' (close:"),
    ("env.test_id=MiniGrid-Dynamic-Obstacles-6x6-v0", "is not a fixed layout"),
    ("env.test_seed=-1", "env.test_seed"),
    ("env.reading=behind", "env.reading"),
])
def test_a_bad_pair_stops_with_one_line_and_stores_nothing(tmp_path, bad, expected):
    out = tmp_path / "DIR"
    pair = [o for o in MINIGRID_PAIR if o.split("=")[0] != bad.split("=")[0]]
    r = _cli("experiment=minigrid", *pair, bad, f"run.results_dir={out}")
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and expected in lines[0], r.stderr
    assert not out.exists()


def test_generated_maps_are_not_shipped_maps():
    shipped = {p.read_text() for p in grid.MAPS_DIR.glob("*.txt")}
    for seed in range(1000, 1020):  # experiments/generated.yaml's seeds
        assert not set(generate_pair(seed, MapSpec())) & shipped


SMALL_TRAIN = """\
##########
#S...~...#
#.##.~.#.#
#....~..G#
##########
"""
SMALL_TEST = """\
#########
#S.~....#
#.#~.##.#
#...~..G#
#########
"""


@pytest.mark.parametrize("goal", grid.GOAL_TRANSITIONS)
def test_diagnosis_finds_exactly_the_wrong_predictions(tmp_path, goal):
    """Grid moves depend on the agent-centric state alone except the restart goal's jump back
    to the start, which depends on where the goal is: with sample means trained long, an
    absorbing goal gives no wrong prediction at all, a restart goal wrong next states only
    for moves into the goal (hand-derived; the diagnosis does not know it)."""
    for name, text in (("a", SMALL_TRAIN), ("b", SMALL_TEST)):
        (tmp_path / f"{name}.txt").write_text(text)
    cfg = compose(["figure=transfer", f"env.train_map={tmp_path / 'a.txt'}",
                   f"env.test_map={tmp_path / 'b.txt'}", f"env.goal={goal}",
                   "method.prediction.predictor=sample_mean", "run.train_steps=60000",
                   f"run.results_dir={tmp_path / 'r'}"])
    d = pairs.diagnose(cfg, "q_learning")
    assert d["predicted"] > 0
    if goal == "absorbing":
        assert d["wrong_next_state"] == 0 and d["wrong_reward"] == 0
    else:
        assert d["wrong_next_state"] > 0 and d["wrong_reward"] == 0
        for w in d["worst_pairs"]:  # d's neighbour in the direction of a is the goal
            assert w["d"] // grid.N_ELEMENTS ** w["a"] % grid.N_ELEMENTS == grid.GOAL


TOY_DOMAIN = '''
"""A domain of a user's: the grid world's, counting its tasks (no edit to predtransfer)."""
from predtransfer.domains import grid
from predtransfer.domains.grid import validate, task_names, env_texts  # noqa: F401
CALLS = []


def train(cond, p, seed):
    CALLS.append("train")
    return grid.train(cond, p, seed)


def test(cond, ak, p, seed):
    CALLS.append("test")
    return grid.test(cond, ak, p, seed)
'''


def test_a_new_domain_is_one_module_and_one_config(tmp_path, monkeypatch):
    """A module of the user's, named by env.domain, runs a figure; one lacking part of the
    face is refused in one line before any run."""
    from predtransfer import experiment
    from predtransfer.errors import InputError
    (tmp_path / "toy_domain.py").write_text(TOY_DOMAIN)
    (tmp_path / "half_domain.py").write_text("def validate(cfg):\n    pass\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    cfg = compose(["env.domain=toy_domain", *TINY, "figure.methods=[no_transfer]",
                   "figure.learners=[q_learning]", f"run.results_dir={tmp_path / 'r'}"])
    experiment.validate(cfg)
    import toy_domain
    cond = experiment.conditions(cfg)[0]
    experiment.run_one(cond, 0)
    assert toy_domain.CALLS == ["train", "test"]
    bad = compose(["env.domain=half_domain", f"run.results_dir={tmp_path / 'r'}"])
    with pytest.raises(InputError, match="lacks task_names, env_texts, train, test"):
        experiment.validate(bad)
