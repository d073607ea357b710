"""The command line's answers, run in this process (tests.helpers.command: the entry point
with the user's sys.argv, its exit code, stdout and stderr): one-line errors before any run,
Hydra's flags, the committed showcase written only by the commands whose job it is, a MiniGrid
pair from the command line. The process itself (a second start, a pipe, an installed copy, a
real traceback-free exit) is tests/cli/test_cli.py's."""
import json
import os
import re
import shutil

import pandas as pd
import pytest
import yaml
from joblib import delayed

from predtransfer.analysis import figures
from predtransfer.cli import main
from predtransfer.envs.robot import env as rb
from predtransfer.run import pool, store
from predtransfer.run.config import Config
from predtransfer.schema import help_lines
from predtransfer.studies import pairs
from tests.helpers import ROOT, command, make_cfg, one_line_error, snapshot, tiny, truncate


def test_a_run_into_the_showcase_is_refused_before_any_work():
    before = snapshot(ROOT / "results")
    proc = command("-m", "predtransfer", "figure=fig2", f"run.results_dir={ROOT / 'results'}")
    one_line_error(proc, "run.results_dir=", "committed showcase", "work/")
    assert snapshot(ROOT / "results") == before


@pytest.mark.parametrize("module", ["predtransfer.analysis.figures", "predtransfer.analysis.claims"])
def test_drawing_or_checking_nothing_refuses_in_one_line(tmp_path, module):
    empty = tmp_path / "empty"
    empty.mkdir()
    one_line_error(command("-m", module, str(empty), cwd=tmp_path), str(empty), "no stored runs")
    assert list(empty.iterdir()) == []


@pytest.mark.parametrize("module", ["predtransfer.analysis.figures", "predtransfer.analysis.claims"])
def test_help_is_help(tmp_path, module):
    proc = command("-m", module, "--help", cwd=tmp_path)
    assert proc.returncode == 0 and "usage:" in proc.stdout
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("module", ["predtransfer.analysis.figures", "predtransfer.analysis.claims"])
def test_the_showcase_is_not_redrawn_by_hand(module):
    before = snapshot(ROOT / "results")
    one_line_error(command("-m", module, str(ROOT / "results")), "committed showcase")
    assert snapshot(ROOT / "results") == before


def test_a_binary_map_is_one_line_before_any_run(tmp_path):
    bad = tmp_path / "binary.txt"
    bad.write_bytes(b"#####\n#S\xffG#\n#####\n")
    proc = command("-m", "predtransfer", "figure=fig3", f"env.test_map={bad}",
                f"run.results_dir={tmp_path / 'r'}")
    one_line_error(proc, "env.test_map", "not a text file")
    assert not (tmp_path / "r").exists()


@pytest.mark.parametrize("override, expected", [
    ("run.steps=0", "run.steps: must be >= 1"),
    ("run.results_dir=FILE/sub", "is a file, not a folder"),
])
def test_bad_run_values_are_one_line_before_any_run(tmp_path, override, expected):
    (tmp_path / "FILE").write_text("x")
    override = override.replace("FILE", str(tmp_path / "FILE"))
    extra = [] if "results_dir" in override else [f"run.results_dir={tmp_path / 'r'}"]
    proc = command("-m", "predtransfer", "figure=fig3", override, *extra)
    one_line_error(proc, expected)
    assert not (tmp_path / "r").exists()


# ------------------------------------------------------------------------ Hydra's own flags
@pytest.mark.parametrize("args, expected", [
    (["--cfg", "job"], "seeds: 20"),
    (["-c", "job", "figure=fig4"], "test_map: test2"),
    (["-cn", "config", "--cfg", "job"], "root_seed: 2018"),
    (["--config-name=config", "-c", "job"], "root_seed: 2018"),
    (["--info"], "Hydra"),
    (["--help"], "Config groups"),
    (["experiment=readings", "--help"], "Config groups"),
    (["experiment=readings", "--cfg", "job"], "readings:"),
])
def test_hydras_flags_work(tmp_path, args, expected):
    proc = command("-m", "predtransfer", *args, cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert expected in proc.stdout
    assert list(tmp_path.iterdir()) == []   # shown, not run: no work/, no outputs/


def test_help_describes_every_key_and_the_other_commands(tmp_path):
    """Every key the schema declares, with its one line, and every other entry point."""
    out = command("-m", "predtransfer", "--help", cwd=tmp_path).stdout
    for name, text in help_lines(Config):
        assert re.search(rf"^  {re.escape(name)} +{re.escape(text)}$", out, re.M), name
    for other in ("experiment=NAME", "predtransfer.analysis.figures",
                  "predtransfer.analysis.claims", "predtransfer.studies.report",
                  "predtransfer.envs.grid.generate"):
        assert other in out, other


@pytest.mark.parametrize("args, expected", [
    (["-m", "figure=fig2", "--cfg", "job"], "Only one of --run, --multirun, --cfg"),
    (["figure=fig2", "run.results_dir=my", "runs"], "a value with spaces must be quoted"),
    (["figure=fig2", "run.results_dir=é"], "must be quoted"),
])
def test_a_malformed_command_line_is_one_line(tmp_path, args, expected):
    one_line_error(command("-m", "predtransfer", *args, cwd=tmp_path), expected)
    assert list(tmp_path.iterdir()) == []


def test_a_mistyped_key_names_the_keys_near_it(tmp_path):
    proc = command("-m", "predtransfer", "run.seed=3", cwd=tmp_path)
    one_line_error(proc, "run.seed", "no such key", "did you mean run.seeds")


# --------------------------------------------------------------------- structured configs
@pytest.mark.parametrize("override, expected", [
    ("learner.model_based.max_backups=2.5", "learner.model_based.max_backups: Value '2.5'"),
    ("run.recompute=maybe", "run.recompute: Value 'maybe' is not a valid bool"),
    ("method.abstract_policy.taus=[1,fast]", "method.abstract_policy.taus"),
    ("figure.x_per_step=wide", "figure.x_per_step"),
])
def test_types_are_checked_by_the_schema_in_one_line(tmp_path, override, expected):
    one_line_error(command("-m", "predtransfer", override, cwd=tmp_path), expected)
    assert not (tmp_path / "work").exists()


def test_reading_a_damaged_run_is_one_line(tmp_path):
    main(make_cfg(["figure=fig3", *tiny(tmp_path)]))
    truncate(sorted(store.runs_dir(tmp_path, "fig3").glob("*.curve.parquet"))[0])
    one_line_error(command("-m", "predtransfer.analysis.figures", str(tmp_path)), "is damaged",
                    ".curve.parquet")
    (store.runs_dir(tmp_path, "fig3") / "manifest.json").write_text('{"run_ids": [')
    one_line_error(command("-m", "predtransfer.analysis.figures", str(tmp_path)), "manifest.json",
                    "damaged")


def test_sweep_points_may_not_share_a_figures_folder(tmp_path):
    proc = command("-m", "predtransfer", "-m", "figure=fig3", "learner.alpha=0.1,0.2",
                f"run.results_dir={tmp_path / 'r'}")
    one_line_error(proc, "would both write fig3", "alpha${learner.alpha}")
    assert not (tmp_path / "r").exists()


def test_a_sweeps_figures_are_drawn_once_side_by_side_as_one_process_draws_them(tmp_path):
    """A sweep of two figures on two workers: each figure drawn once (by the sweep, not again
    by its point), its lines printed by the main process, and every PNG and PDF the very bytes
    that drawing the same stored runs in this process gives. The results folder is relative
    and the workers started in another folder."""
    results, again = tmp_path / "r", tmp_path / "again"
    list(pool.local(2)(delayed(os.getpid)() for _ in range(4)))  # the workers start here
    args = [a for a in tiny("r") if not a.startswith("run.jobs=")]
    proc = command("-m", "predtransfer", "-m", "figure=fig3,fig4", *args, "run.jobs=2",
                   "figure.controls=[]", "figure.methods=[no_transfer,prediction]",
                   "figure.learners=[q_learning]", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    for figure in ("fig3", "fig4"):
        assert proc.stdout.count(f"[{figure}] figure -> ") == 1, proc.stdout
        assert proc.stdout.count(f"[{figure}_policy_gap] figure -> ") == 1, proc.stdout
    drawn = sorted(p.name for p in (results / "figures").iterdir())
    assert len(drawn) == 8  # two figures and their policy gaps, PNG and PDF each
    shutil.copytree(results / "runs", again / "runs")
    for figure in ("fig3", "fig4"):
        figures.draw_curves(again, figure)
    for name in drawn:
        assert (results / "figures" / name).read_bytes() == (again / "figures" / name).read_bytes(), name


@pytest.mark.parametrize("args, expected", [
    (["figure=fig99"], "Could not find 'figure/fig99' (available: authors_csharp, fig2"),
    (["run.stepz=5"], "run.stepz: no such key (did you mean run.steps"),
    (["-m", "learner.alpha=0.1,7"], "learner.alpha: must be <= 1, got 7 (in sweep point"),
])
def test_cli_reports_hydra_and_sweep_errors_in_one_line(tmp_path, args, expected):
    proc = command("-m", "predtransfer", *args, f"run.results_dir={tmp_path}")
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and expected in lines[0], proc.stderr
    assert not any(tmp_path.iterdir())  # nothing ran, nothing was written


def test_cli_impossible_network_is_one_line_before_any_run(tmp_path):
    proc = command("-m", "predtransfer", "figure=fig9", "env.network.nodes=7",
                   "env.network.degree=3", f"run.results_dir={tmp_path / 'r'}")
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "not graphical" in lines[0] and "Traceback" not in proc.stderr
    assert not (tmp_path / "r").exists()


def test_cli_bad_enclosure_is_one_line_before_any_run(tmp_path):
    path = tmp_path / "open.yaml"
    enclosure = yaml.safe_load((rb.ENCLOSURES_DIR / "train.yaml").read_text())
    path.write_text(yaml.safe_dump({**enclosure, "walls": enclosure["walls"][:-1]}))
    proc = command("-m", "predtransfer", "figure=fig8", f"env.train_map={path}",
                   f"run.results_dir={tmp_path / 'r'}")
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "open boundary" in lines[0] and "Traceback" not in proc.stderr
    assert not (tmp_path / "r").exists()


MINIGRID_PAIR = ["env.train_id=MiniGrid-DistShift1-v0", "env.train_seed=0",
                 "env.test_id=MiniGrid-DistShift2-v0", "env.test_seed=0"]


def test_any_minigrid_pair_from_the_command_line(tmp_path):
    """The documented command, at a tiny size and under one reading (study.only_readings):
    DIR/pair_<ids and seeds>/summary.parquet with the usual columns and the MiniGrid ones, and
    nothing else in DIR (a second pair gets a folder of its own)."""
    root = tmp_path / "DIR"
    out = root / "pair_MiniGrid-DistShift1-v0_0_MiniGrid-DistShift2-v0_0"
    assert pairs.user_pair_folder(MINIGRID_PAIR) == out.name
    assert pairs.user_pair_folder([*MINIGRID_PAIR[:3], "env.test_seed=1"]) != out.name
    r = command("-m", "predtransfer", "experiment=minigrid", *MINIGRID_PAIR, "run.seeds=2",
                "run.train_steps=2000", "run.steps=2000", "run.curve_points=20",
                "run.bootstrap=50", "study.only_readings=[compass_map]", f"run.results_dir={root}")
    assert r.returncode == 0, r.stderr[-2000:]
    s = pd.read_parquet(out / "summary.parquet")
    for col in ("method", "learner", "seed", "cost_of_learning", "lava_deaths",
                "episodes_to_first_success", "pair", "reading"):
        assert col in s.columns, col
    assert set(s.method) == {"no_transfer", "shared_features", "abstract_policy", "prediction",
                             "prediction_scratch"}
    assert set(s.seed) == {0, 1} and (s.env == "MiniGrid-DistShift2-v0@0").all()
    assert set(s.reading) == {"compass_map"}  # study.only_readings: that reading alone
    assert (s.lava_deaths >= s.lava_deaths_before_success).all()
    assert json.loads((out / "comparisons.json").read_text())["comparisons"]
    assert [p.name for p in root.iterdir() if not p.name.startswith(".")] == [out.name]


def test_a_study_that_compares_every_reading_refuses_to_be_narrowed(tmp_path):
    """A targets study judges its readings target by target: study.only_readings stops it in
    one line before anything is stored."""
    r = command("-m", "predtransfer", "experiment=confident", "study.only_readings=[kwik]",
                f"run.results_dir={tmp_path / 'DIR'}")
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert lines == ["predtransfer: error: study.only_readings: a targets study runs every "
                     "reading"], r.stderr
    assert not (tmp_path / "DIR").exists()


@pytest.mark.parametrize("bad,expected", [
    ("env.test_id=MiniGrid-DistShift3-v0", "unknown Gymnasium id 'MiniGrid-DistShift3-v0' (close:"),
    ("env.test_id=MiniGrid-Dynamic-Obstacles-6x6-v0", "is not a fixed layout"),
    ("env.test_id=MiniGrid-MultiRoom-N2-S4-v0", "behind a door, and the agent's actions are "
                                                 "left, right, forward"),
    ("env.test_seed=-1", "env.test_seed"),
    ("env.reading=behind", "env.reading"),
    ("study.only_readings=[front_ego,behind]", "study.only_readings: behind: name one or more "
                                               "of the study's readings (front_ego, "),
])
def test_a_bad_pair_stops_with_one_line_and_stores_nothing(tmp_path, bad, expected):
    out = tmp_path / "DIR"
    pair = [o for o in MINIGRID_PAIR if o.split("=")[0] != bad.split("=")[0]]
    r = command("-m", "predtransfer", "experiment=minigrid", *pair, bad, f"run.results_dir={out}")
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and expected in lines[0], r.stderr
    assert not out.exists()


@pytest.mark.parametrize("override, expected", [
    ("env.test.id=NoSuchTask-v0", "env.test.id=NoSuchTask-v0: Gymnasium cannot make it"),
    ("+env.test.kwargs.fickle_passenger=true", "draws more than its model"),
    ("env.reading=no_such_reading", "env.reading: no such reading"),
    ("env.reading=no_such_module:reading", "env.reading: cannot import"),
    ("env.test.map_p=0", "env.test.map_p"),
])
def test_a_gymnasium_task_the_tables_cannot_hold_is_one_line_before_any_run(tmp_path, override,
                                                                             expected):
    # Taxi: FrozenLake's is_slippery (the config's tasks) taken out of its arguments
    extra = ["env.reading=taxi", *(f"{x}" for w in ("train", "test") for x in (
        f"env.{w}.id=Taxi-v4", f"env.{w}.map_size=0", f"~env.{w}.kwargs.is_slippery"))] \
        if "fickle" in override else []
    proc = command("-m", "predtransfer", "env=gym_tabular", "figure=transfer", *extra, override,
                   f"run.results_dir={tmp_path / 'r'}")
    one_line_error(proc, expected)
    assert not (tmp_path / "r").exists()
