"""docs/running.md's table of what each command writes, against what each command writes when
run (at a small size, in this process: tests.helpers.command) in an empty folder: every file or
folder it makes is named in its row."""
import re

from tests.helpers import ROOT, command

TINY = ["run.seeds=2", "run.steps=300", "run.train_steps=300", "run.curve_points=10",
        "run.bootstrap=20", "run.jobs=1", "figure.learners=[q_learning]"]


def _row(command: str) -> str:
    """The table row whose first cell names ``command``."""
    text = (ROOT / "docs" / "running.md").read_text()
    table = text[text.index("| command | reads | writes |"):]
    rows = [r for r in table.splitlines() if r.startswith("| ") and command in r.split(" | ")[0]]
    assert len(rows) == 1, command
    return rows[0]


def _written(folder) -> set:
    """The files and folders directly in ``folder`` (``runs/``, ``.lock``)."""
    return {p.name + ("/" if p.is_dir() else "") for p in folder.iterdir()}


def _named(row: str) -> set:
    """What a row names as written: its `backticked` names, and the first folder of a
    backticked path (`multirun/<time>/multirun.yaml`: ``multirun/``)."""
    names = set(re.findall(r"`([^`]+)`", row))
    return names | {n.split("/")[0] + "/" for n in names if "/" in n.rstrip("/")}


def _run(cwd, *args):
    proc = command("-m", *args, cwd=cwd)
    assert proc.returncode == 0, proc.stderr[-2000:]


def test_a_figure_and_a_multirun_write_what_the_table_says(tmp_path):
    _run(tmp_path, "predtransfer", "figure=fig3", *TINY)
    _run(tmp_path, "predtransfer", "-m", "figure=fig3", *TINY)
    row = _row("python -m predtransfer figure=...")
    assert {p.name for p in tmp_path.iterdir()} == {"work"}  # nothing else in the current folder
    assert _written(tmp_path / "work") == {"runs/", "cache/", "summary.parquet", "figures/",
                                           "timings.parquet", ".lock", "multirun/"}
    assert _written(tmp_path / "work") <= _named(row)
    # a sweep of the results folder itself: its record in the folder holding every point's,
    # none in a point's folder (nor in one of a value no point has)
    _run(tmp_path, "predtransfer", "-m", "figure=fig3", *TINY, "learner.alpha=0.1,0.3",
         "run.results_dir=work/sweeps/a${learner.alpha}")
    assert _written(tmp_path / "work" / "sweeps") == {"a0.1/", "a0.3/", "multirun/"}
    assert all("multirun/" not in _written(tmp_path / "work" / "sweeps" / p)
               for p in ("a0.1", "a0.3"))
    assert list((tmp_path / "work" / "sweeps" / "multirun").glob("*/multirun.yaml"))


def test_redrawing_checking_indexing_and_generating_write_what_the_table_says(tmp_path):
    _run(tmp_path, "predtransfer", "figure=fig3", *TINY, "run.results_dir=DIR")
    before = _written(tmp_path / "DIR")
    _run(tmp_path, "predtransfer.analysis.figures", "DIR")
    _run(tmp_path, "predtransfer.analysis.claims", "DIR")
    made = _written(tmp_path / "DIR") - before
    assert made and made <= _named(_row("predtransfer.analysis.figures [DIR]"))
    (tmp_path / "ROOT").mkdir()
    _run(tmp_path, "predtransfer.studies.report", "--index", "ROOT")
    assert _written(tmp_path / "ROOT") <= _named(_row("studies.report --index ROOT"))
    _run(tmp_path, "predtransfer.envs.grid.generate", "--seed", "1", "--out", "MAPS")
    assert _written(tmp_path / "MAPS") <= _named(_row("envs.grid.generate"))
    assert {p.name for p in tmp_path.iterdir()} == {"DIR", "ROOT", "MAPS"}
