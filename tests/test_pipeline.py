"""Every figure config composes and runs in a tiny size; determinism; metrics; bad input."""
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from predtransfer import experiment, metrics, store
from predtransfer.__main__ import main
from predtransfer.errors import InputError
from predtransfer.envs import grid

from conftest import CONF, make_cfg, stored_results, tiny

FIGURES = sorted(p.stem for p in Path(CONF, "figure").glob("*.yaml"))


@pytest.mark.parametrize("figure", FIGURES)
def test_every_figure_config_runs_tiny(tmp_path, figure):
    cfg = make_cfg([f"figure={figure}", *tiny(tmp_path)])
    main(cfg)
    assert (tmp_path / "figures" / f"{figure}.png").exists()
    assert (tmp_path / "figures" / f"{figure}.pdf").exists()
    if cfg.figure.kind == "curves":
        summary = pd.read_parquet(tmp_path / "summary.parquet")
        assert len(summary) == len(experiment.conditions(cfg)) * cfg.run.seeds
        assert set(store.SUMMARY_COLUMNS) <= set(summary.columns)
        curve = store.load_curves(store.runs_dir(tmp_path, figure))
        runs = curve.groupby(["method", "learner", "variant", "seed"])
        assert len(runs) == len(summary) and runs.step.max().eq(cfg.run.steps).all()




def test_results_are_identical_with_one_or_two_jobs(tmp_path):
    out = []
    for jobs in (1, 2):
        cfg = make_cfg(["figure=fig3", *tiny(tmp_path / f"j{jobs}"), f"run.jobs={jobs}",
                        "run.steps=3000"])
        main(cfg)
        out.append(stored_results(tmp_path / f"j{jobs}", "fig3"))
    pd.testing.assert_frame_equal(out[0][0], out[1][0])
    pd.testing.assert_frame_equal(out[0][1], out[1][1])


def test_distinct_seeds_get_distinct_streams():
    """Seed indices 0..999 of a root: 2000 task seeds (training, test), no two alike, and the
    first draws of the kernels' generator under them all differ (numba's generator is the
    Mersenne Twister that numpy's RandomState is, seeded alike: the reference agent relies on
    it). The same index under another root gets other seeds."""
    seeds = [experiment.phase_seeds(2018, i) for i in range(1000)]
    flat = [s for pair in seeds for s in pair]
    assert len(set(flat)) == len(flat)
    first = [np.random.RandomState(s).random_sample() for s in flat]
    assert len(set(first)) == len(first)
    assert experiment.phase_seeds(2019, 0) != seeds[0]
    assert experiment.phase_seeds(2018, 3) == seeds[3]


def test_rerun_skips_stored_runs_and_a_changed_value_reruns(tmp_path, capsys):
    cfg = make_cfg(["figure=fig3", *tiny(tmp_path)])
    main(cfg)
    main(cfg)
    assert "already stored, 0 run" in capsys.readouterr().out
    main(make_cfg(["figure=fig3", *tiny(tmp_path), "learner.alpha=0.1"]))
    assert "(0 already stored" in capsys.readouterr().out


def test_metrics_of_a_hand_made_curve():
    # 10 steps of -1, then +0.5 for 90 steps: min -10 at step 10, recouped at step 30
    rewards = np.concatenate([-np.ones(10), 0.5 * np.ones(90)])
    m = metrics.curve_metrics(rewards)
    assert m["cost_of_learning"] == -10 and m["step_of_minimum"] == 10
    assert m["zero_crossing_step"] == 30
    assert m["asymptotic_slope"] == pytest.approx(0.5)
    assert m["convergence_step"] == 10
    assert m["final_cumulative_reward"] == pytest.approx(35)
    never = metrics.curve_metrics(-np.ones(50))
    assert never["zero_crossing_step"] is None


def test_thinned_curve_keeps_exact_minimum_and_zero_crossing():
    rng = np.random.default_rng(1)
    rewards = np.concatenate([-rng.random(777), rng.random(5000)])
    steps, C = metrics.thin_curve(rewards, 50)
    m = metrics.curve_metrics(rewards)
    assert C.min() == m["cost_of_learning"]
    assert m["step_of_minimum"] in steps and m["zero_crossing_step"] in steps


def _numpy_cumulative(rewards):
    """The readable definitions metrics.py's loops replace (their numpy expressions)."""
    return np.concatenate(([0.0], np.cumsum(rewards)))


def _numpy_convergence_step(C, slope, intercept):
    T = len(C) - 1
    t0 = min(int(round((1 - metrics.FINAL_FRACTION) * T)), T - 1)
    g = C - (intercept + slope * np.arange(T + 1))
    delta = max(metrics.CONVERGENCE_REL_TOL * float(np.abs(g).max()),
                metrics.CONVERGENCE_NOISE_SDS * float(np.std(g[t0:])))
    outside = np.nonzero(np.abs(g) > delta)[0]
    return 0 if len(outside) == 0 else int(outside[-1] + 1)


CURVES = {  # name: rewards; the kinds of curve the runs make, and edge cases
    "learning": lambda rng: np.concatenate([-rng.random(3000), 0.01 * rng.random(40_000)]),
    "grid steps": lambda rng: rng.choice([-0.01, -0.1, -1.0, 10.0], 20_000, p=[.9, .05, .04, .01]),
    "never recoups": lambda rng: -rng.random(5000),
    "flat": lambda rng: np.zeros(1000),
    "constant slope": lambda rng: np.full(1000, 0.25),
    "signed zeros": lambda rng: np.array([-0.0, 0.0, -0.0, 1.0, -1.0]),
    "one step": lambda rng: np.array([-3.0]),
    "two steps": lambda rng: np.array([2.0, -5.0]),
}


@pytest.mark.parametrize("name", CURVES)
def test_the_curve_loops_equal_their_numpy_definitions_bit_for_bit(name):
    """cumulative and convergence_step (numba loops) against the numpy expressions they
    replace, on the kinds of curve runs make and random others: equal to the last bit (a
    loop summing in another order, or a gap fused into one rounding, would differ)."""
    for seed in range(5):
        rewards = CURVES[name](np.random.default_rng(seed))
        C = metrics.cumulative(rewards)
        expected = _numpy_cumulative(rewards)
        assert C.tobytes() == expected.tobytes()  # (bytes: tells -0.0 from 0.0)
        slope, intercept = metrics.asymptote(C)
        assert metrics.convergence_step(C, slope, intercept) == _numpy_convergence_step(
            expected, slope, intercept)
        for tilt in (0.0, 1e-3, -0.3):  # lines that leave parts of the curve outside
            assert metrics.convergence_step(C, slope + tilt, intercept) == \
                _numpy_convergence_step(expected, slope + tilt, intercept)


# ------------------------------------------------------------------------------ bad input
BAD_MAPS = {
    "ragged": ("#####\n#S.G#\n###\n", "ragged rows"),
    "unknown": ("#####\n#S?G#\n#####\n", "unknown character '?'"),
    "nostart": ("#####\n#..G#\n#####\n", "no start"),
    "nogoal": ("#####\n#S..#\n#####\n", "no goal"),
    "unreachable": ("#####\n#S#G#\n#####\n", "unreachable"),
}


@pytest.mark.parametrize("name", BAD_MAPS)
def test_malformed_maps_are_named_with_their_problem(tmp_path, name):
    text, problem = BAD_MAPS[name]
    path = tmp_path / f"{name}.txt"
    path.write_text(text)
    with pytest.raises(InputError, match=problem) as err:
        grid.load_map(str(path))
    assert str(path) in str(err.value)


@pytest.mark.parametrize("override, key", [
    ("figure.methods=[teleport]", "figure.methods"),
    ("run.steps=-5", "run.steps"),
    ("learner.epsilon=1.5", "learner.epsilon"),
    ("learner.alpha=fast", "learner.alpha"),
    ("method.prediction.predicate=sometimes", "method.prediction.predicate"),
])
def test_bad_config_values_are_named(override, key):
    with pytest.raises(InputError, match=key.replace(".", r"\.")):
        experiment.validate(make_cfg(["figure=fig3", override]))


def test_cli_bad_input_is_one_line_and_touches_nothing(tmp_path):
    bad = tmp_path / "bad.txt"
    bad.write_text("#####\n#S.G#\n###\n")
    results = tmp_path / "results"
    main(make_cfg(["figure=fig3", *tiny(results)]))
    before = {p: p.read_bytes() for p in results.rglob("*") if p.is_file()}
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


@pytest.mark.parametrize("args, expected", [
    (["figure=fig99"], "Could not find 'figure/fig99' (available: fig2"),
    (["run.stepz=5"], "Could not override 'run.stepz'"),
    (["-m", "learner.alpha=0.1,7"], "learner.alpha: must be <= 1, got 7 (in sweep point"),
])
def test_cli_reports_hydra_and_sweep_errors_in_one_line(tmp_path, args, expected):
    proc = subprocess.run([sys.executable, "-m", "predtransfer", *args,
                           f"run.results_dir={tmp_path}"], capture_output=True, text=True)
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and expected in lines[0], proc.stderr
    assert not any(tmp_path.iterdir())  # nothing ran, nothing was written


def test_a_cached_trained_agent_gives_the_same_run(tmp_path):
    cfg = make_cfg(["figure=fig3", "figure.learners=[model_based]", "figure.methods=[prediction]",
                    "run.train_steps=5000", "run.steps=3000"])
    cond = experiment.conditions(cfg)[0]
    fresh, _ = experiment.run_one(cond, 1)
    stored, _ = experiment.run_one(cond, 1, cache_dir=tmp_path)   # trains and stores
    loaded, _ = experiment.run_one(cond, 1, cache_dir=tmp_path)   # loads
    assert len(list(tmp_path.glob("*.npz"))) == 1
    assert np.array_equal(fresh, stored) and np.array_equal(fresh, loaded)
    other_map, _ = experiment.run_one({**cond, "test_map": "test2"}, 1, cache_dir=tmp_path)
    assert len(list(tmp_path.glob("*.npz"))) == 1  # the test map is no part of training


def test_fig6_agents_are_trained_as_the_prediction_method_is(tmp_path):
    """Fig. 6 replaces the agent-centric system by a noisy oracle in the test only: its agent
    is the very one Figs. 3-5's prediction method trains (one training, cached once)."""
    cfg = make_cfg(["figure=fig6", "figure.learners=[model_based]", "run.train_steps=3000",
                    "run.steps=500"])
    noisy = next(c for c in experiment.conditions(cfg) if c["variant"] == "p=30%")
    cfg3 = make_cfg(["figure=fig3", "figure.learners=[model_based]",
                     "figure.methods=[prediction]", "run.train_steps=3000", "run.steps=500"])
    (prediction,) = experiment.conditions(cfg3)
    experiment.run_one(prediction, 2, cache_dir=tmp_path)
    experiment.run_one(noisy, 2, cache_dir=tmp_path)
    assert len(list(tmp_path.glob("*.npz"))) == 1


def test_authors_code_variant_runs_and_differs(tmp_path):
    for variant in ("paper", "authors_code"):
        main(make_cfg(["figure=fig3", *tiny(tmp_path / variant), f"variant={variant}",
                       "run.steps=3000", "run.train_steps=3000"]))
    paper, authors = (stored_results(tmp_path / v)[0].sort_values(
        ["method", "learner", "seed", "variant"]).reset_index(drop=True)
        for v in ("paper", "authors_code"))
    assert set(authors.config_variant) == {"authors_code"}
    assert set(authors[authors.method == "prediction"].variant) == {"authors_code"}
    assert not np.allclose(paper.final_cumulative_reward, authors.final_cumulative_reward)
