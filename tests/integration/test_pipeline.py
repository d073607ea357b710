"""Every figure config composes and runs in a tiny size; determinism; the trained-agent
cache; the authors' code variant; a domain of the user's."""
from pathlib import Path

import matplotlib.figure
import numpy as np
import pandas as pd
import pytest

from predtransfer import envs
from predtransfer.cli import main
from predtransfer.core import algorithm as alg
from predtransfer.errors import InputError
from predtransfer.learners import LEARNERS
from predtransfer.run import runner, store
from predtransfer.run.conditions import conditions
from predtransfer.run.config import compose, validate
from tests.helpers import CONF, FIGURE_LEARNERS, make_cfg, stored_results, tiny

FIGURES = sorted(p.stem for p in Path(CONF, "figure").glob("*.yaml"))


@pytest.mark.parametrize("figure", FIGURES)
def test_every_figure_config_runs_tiny(tmp_path, figure):
    cfg = make_cfg([f"figure={figure}", *tiny(tmp_path)])
    main(cfg)
    assert (tmp_path / "figures" / f"{figure}.png").exists()
    assert (tmp_path / "figures" / f"{figure}.pdf").exists()
    if cfg.figure.kind == "curves":
        summary = pd.read_parquet(tmp_path / "summary.parquet")
        assert len(summary) == sum(c["n_seeds"] for c in conditions(cfg))
        columns = set(store.summary_columns(envs.load(cfg.env).METRICS))
        assert columns - set(store.TIMINGS) <= set(summary.columns)  # the wall times apart:
        timings = pd.read_parquet(tmp_path / "timings.parquet")
        assert list(timings.run_id) == list(summary.run_id) and timings.wall_seconds.gt(0).all()
        curve = store.load_curves(store.runs_dir(tmp_path, figure))
        runs = curve.groupby(["method", "learner", "variant", "seed"])
        assert len(runs) == len(summary) and runs.step.max().eq(cfg.run.steps).all()


GRID_FIGURES = {f: tuple(c.figure.learners) for f in FIGURES
                if (c := make_cfg([f"figure={f}"])).env.family == "grid" and c.figure.learners}


@pytest.mark.parametrize("figure", GRID_FIGURES)
def test_every_grid_figure_runs_with_every_learner(tmp_path, figure):
    """A learner added to LEARNERS runs every figure of the grid: the figure's methods and
    controls, each learner's compute-matched control run by the learner it names."""
    others = [n for n in FIGURE_LEARNERS if n not in GRID_FIGURES[figure]]
    cfg = make_cfg([f"figure={figure}", f"figure.learners=[{','.join(others)}]", *tiny(tmp_path)])
    main(cfg)
    assert (tmp_path / "figures" / f"{figure}.png").exists()
    summary = pd.read_parquet(tmp_path / "summary.parquet")
    assert set(summary.learner) == set(others)
    assert len(summary) == sum(c["n_seeds"] for c in conditions(cfg))
    for c in conditions(cfg):
        runs = LEARNERS[c["learner"]].COMPUTE_MATCHED[0] if c["method"] == "compute_matched" \
            else c["learner"]
        assert c["params"]["learner"] == LEARNERS[runs].ID


def test_results_are_identical_with_one_or_two_jobs(tmp_path):
    out = []
    for jobs in (1, 2):
        cfg = make_cfg(["figure=fig3", *tiny(tmp_path / f"j{jobs}"), f"run.jobs={jobs}",
                        "run.steps=3000"])
        runner.run_figure(cfg)  # what main runs and stores; drawing is tested above
        out.append(stored_results(tmp_path / f"j{jobs}", "fig3"))
    pd.testing.assert_frame_equal(out[0][0], out[1][0])
    pd.testing.assert_frame_equal(out[0][1], out[1][1])


@pytest.mark.parametrize("task", [
    ["env.test.kwargs.is_slippery=true"],  # slippery FrozenLake, trained on firm ice
    ["env.reading=taxi", "+env.test.kwargs.is_rainy=true",  # Taxi, rainy in the test
     *(x for w in ("train", "test") for x in (f"env.{w}.id=Taxi-v4", f"env.{w}.map_size=0",
                                              f"~env.{w}.kwargs.is_slippery"))],
])
def test_a_stochastic_gymnasium_task_runs_with_its_optimum_identically_on_two_jobs(tmp_path,
                                                                                   task):
    """The kernels draw a stochastic task's outcomes and starts from each run's own stream,
    so the stored results are the same whatever the number of workers; the optimum as
    yardstick is defined (expected values, the chain's exact gain)."""
    out = []
    for jobs in (1, 2):
        cfg = make_cfg(["env=gym_tabular", "figure=transfer", *task,
                        "figure.methods=[no_transfer,prediction]",
                        *tiny(tmp_path / f"j{jobs}"), f"run.jobs={jobs}", "run.steps=3000",
                        "run.train_steps=3000", "run.policy_checkpoints=5"])
        runner.run_figure(cfg)
        out.append(stored_results(tmp_path / f"j{jobs}", "transfer"))
    pd.testing.assert_frame_equal(out[0][0], out[1][0])
    pd.testing.assert_frame_equal(out[0][1], out[1][1])
    summary = out[0][0]
    assert summary.optimal_reward_per_step.gt(0).all()
    assert summary.final_policy_gap.between(-1e-9, np.inf).all()


def test_rerun_skips_stored_runs_and_a_changed_value_reruns(tmp_path, capsys):
    cfg = make_cfg(["figure=fig3", *tiny(tmp_path)])
    runner.run_figure(cfg)
    runner.run_figure(cfg)
    assert "already stored, 0 run" in capsys.readouterr().out
    runner.run_figure(make_cfg(["figure=fig3", *tiny(tmp_path), "learner.alpha=0.1"]))
    assert "(0 already stored" in capsys.readouterr().out


def test_a_cached_trained_agent_gives_the_same_run(tmp_path):
    cfg = make_cfg(["figure=fig3", "figure.learners=[model_based]", "figure.methods=[prediction]",
                    "run.train_steps=5000", "run.steps=3000"])
    cond = conditions(cfg)[0]
    fresh, _ = runner.run_one(cond, 1)
    stored, _ = runner.run_one(cond, 1, cache_dir=tmp_path)   # trains and stores
    loaded, _ = runner.run_one(cond, 1, cache_dir=tmp_path)   # loads
    assert len(list(tmp_path.glob("*.npz"))) == 1
    assert np.array_equal(fresh, stored) and np.array_equal(fresh, loaded)
    other_map, _ = runner.run_one({**cond, "test_map": "test2"}, 1, cache_dir=tmp_path)
    assert len(list(tmp_path.glob("*.npz"))) == 1  # the test map is no part of training


def test_fig6_agents_are_trained_as_the_prediction_method_is(tmp_path):
    """Fig. 6 replaces the agent-centric system by a noisy oracle in the test only: its agent
    is the very one Figs. 3-5's prediction method trains (one training, cached once)."""
    cfg = make_cfg(["figure=fig6", "figure.learners=[model_based]", "run.train_steps=3000",
                    "run.steps=500"])
    noisy = next(c for c in conditions(cfg) if c["variant"] == "p=30%")
    cfg3 = make_cfg(["figure=fig3", "figure.learners=[model_based]",
                     "figure.methods=[prediction]", "figure.controls=[]", "run.train_steps=3000",
                     "run.steps=500"])
    (prediction,) = conditions(cfg3)
    runner.run_one(prediction, 2, cache_dir=tmp_path)
    runner.run_one(noisy, 2, cache_dir=tmp_path)
    assert len(list(tmp_path.glob("*.npz"))) == 1


@pytest.mark.parametrize("learner", FIGURE_LEARNERS)
def test_abstract_policy_trains_once_for_every_tau(tmp_path, learner):
    """Its training task starts with no sets, so it never reads tau: training under two
    different taus gives the very same agent, and Fig. 3's taus share one trained agent."""
    cfg = make_cfg(["figure=fig3", f"figure.learners=[{learner}]",
                    "figure.methods=[abstract_policy]", "figure.controls=[]",
                    "run.train_steps=4000", "run.steps=500"])
    conds = [c for c in conditions(cfg) if "tuning" not in c["variant"]]
    assert len({c["params"]["tau"] for c in conds}) == len(conds) > 1
    agents = [runner._plain_agent(envs.of(c).train(c, alg.Params(**c["params"]), 7))[0]
              for c in conds[:2]]  # the kernels under their own taus, no runner in between
    assert all(np.array_equal(agents[0][k], agents[1][k]) for k in agents[0])
    assert agents[0]["abstract_greedy"].any()  # (a training that left sets to compare)
    for c in conds:
        runner.run_one(c, 1, cache_dir=tmp_path)
    assert len(list(tmp_path.glob("*.npz"))) == 1


def test_no_transfer_reads_nothing_a_training_task_leaves(tmp_path):
    """No transfer's test is the same after a training task as after none, which is why it
    runs none (conditions.train_steps_of)."""
    cfg = make_cfg(["figure=fig3", "figure.methods=[no_transfer]", "figure.controls=[]",
                    "run.train_steps=4000", "run.steps=3000"])
    for cond in conditions(cfg):
        assert cond["train_steps"] == 0
        domain, p = envs.of(cond), alg.Params(**cond["params"])
        trained, _ = domain.train({**cond, "train_steps": 4000}, p, 3)
        fresh, _ = domain.train(cond, p, 3)
        assert np.array_equal(domain.test(cond, trained, p, 5)[0],
                              domain.test(cond, fresh, p, 5)[0])


def test_authors_code_variant_runs_and_differs(tmp_path):
    for variant in ("paper", "authors_code"):
        runner.run_figure(make_cfg(["figure=fig3", *tiny(tmp_path / variant),
                                    f"variant={variant}", "run.steps=3000",
                                    "run.train_steps=3000"]))
    paper, authors = (stored_results(tmp_path / v)[0].sort_values(
        ["method", "learner", "seed", "variant"]).reset_index(drop=True)
        for v in ("paper", "authors_code"))
    assert set(authors.config_variant) == {"authors_code"}
    assert set(authors[authors.method == "prediction"].variant) == {"authors_code"}
    assert not np.allclose(paper.final_cumulative_reward, authors.final_cumulative_reward)


TINY = ["run.seeds=2", "run.steps=3000", "run.train_steps=3000", "run.curve_points=20",
        "run.bootstrap=50", "run.jobs=1"]


TOY_DOMAIN = '''
"""A domain of a user's: the grid world's, counting its tasks (no edit to predtransfer)."""
from predtransfer.envs.grid import domain as grid
from predtransfer.envs.grid.domain import METRICS, validate, task_names, env_texts  # noqa: F401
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
    (tmp_path / "toy_domain.py").write_text(TOY_DOMAIN)
    (tmp_path / "half_domain.py").write_text("def validate(cfg):\n    pass\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    cfg = compose(["env.domain=toy_domain", *TINY, "figure.methods=[no_transfer]",
                   "figure.learners=[q_learning]", f"run.results_dir={tmp_path / 'r'}"])
    validate(cfg)
    import toy_domain
    cond = conditions(cfg)[0]
    runner.run_one(cond, 0)
    assert toy_domain.CALLS == ["train", "test"]
    bad = compose(["env.domain=half_domain", f"run.results_dir={tmp_path / 'r'}"])
    with pytest.raises(InputError, match="lacks task_names, env_texts, train, test"):
        validate(bad)
    assert envs.member(toy_domain, "TASK_WORD") == "task"  # what stands in for the optional
    assert envs.member(toy_domain, "test_env") is None
    (tmp_path / "wordy_domain.py").write_text(TOY_DOMAIN + "TASK_WORD = 3\n")
    with pytest.raises(InputError, match="wordy_domain.*TASK_WORD must be a str, got 3"):
        validate(compose(["env.domain=wordy_domain", f"run.results_dir={tmp_path / 'r'}"]))


def test_a_small_figure_says_so_and_names_coinciding_curves(tmp_path, monkeypatch):
    """Drawn from a tiny run: the legend says that Q-learning's prediction with the literal
    predicate (which needs T_e > 1000: it cannot fire in 400 steps, so its curve is no
    transfer's) coincides with no transfer, and a note says that 2 seeds are few."""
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
