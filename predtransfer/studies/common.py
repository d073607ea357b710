"""What every study shares: the configs it composes (each validated before any run), its record
of what it ran (study.json, which its report reads), where its outputs go, the index of
studies, its figures' files."""
import json
import shutil
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402
from omegaconf import OmegaConf  # noqa: E402

from .. import EXPERIMENTS_DIR  # noqa: E402
from ..errors import InputError  # noqa: E402
from ..learners import LEARNERS  # noqa: E402
from ..run import store  # noqa: E402
from ..run.config import validate  # noqa: E402

SHORT = {name: m.SHORT for name, m in LEARNERS.items()}
RECORD = "study.json"  # <study folder>/study.json: what the study ran, for its report


def known(folder=EXPERIMENTS_DIR) -> list:
    """The studies of experiments/ (the config group ``experiment``)."""
    return sorted(p.stem for p in Path(folder).glob("*.yaml"))


def spec_file(name: str) -> str:
    """How a study's messages name its file."""
    return f"experiments/{name}.yaml"


def need_keys(spec, keys, where) -> None:
    """InputError naming the study's file unless every key of ``keys`` is given."""
    for k in keys:
        if spec.get(k) is None:
            raise InputError(where, f"missing key {k!r}")


def compose_checked(compose, overrides, where: str):
    """The config of ``overrides``, validated; a problem raises InputError naming ``where``
    (the study and the part of it: every config of a study is checked before any run)."""
    try:
        cfg = compose(overrides)
        validate(cfg)
    except InputError as e:
        raise InputError(e.where, f"{e.problem} ({where})") from None
    return cfg


def plain(node):
    """A config node as plain data (what a study's record keeps of its spec)."""
    return OmegaConf.to_container(node, resolve=True) if OmegaConf.is_config(node) else node


def lengths(cfg) -> dict:
    """A study part's run lengths as its record keeps them (``run``), for ``with_lengths``."""
    return {"train_steps": int(cfg.run.train_steps), "steps": int(cfg.run.steps)}


def with_lengths(records: list, part: dict) -> list:
    """A part's summary rows with the run lengths its record keeps (store.with_lengths), so
    that each verdict says the steps it rests on; as they are, for a record without them."""
    if not records or "run" not in part:
        return records
    return store.with_lengths(pd.DataFrame(records), part["run"]).to_dict("records")


def write_record(folder, record: dict) -> None:
    """The study's record: its name, kind, spec, root, and what it ran (kind-specific); the
    first file of a new report set (keep_previous)."""
    keep_previous(folder)
    store.atomic_write(Path(folder) / RECORD,
                       lambda tmp: tmp.write_text(json.dumps(record, indent=1)))


# A study's report set: every file of its folder but its stored runs and inputs (KEPT): its
# record, verdicts, figures, tables, report and index entry. While a new set is written the
# last whole one waits in PREVIOUS, so that a record or report that fails halfway leaves the
# previous set whole (keep_previous, restore_previous) and never a mix of the two.
PREVIOUS = ".previous"
KEPT = {"runs", "cache", "maps", ".lock", PREVIOUS, PREVIOUS + ".tmp"}


def _report_set(folder) -> list:
    return sorted(p for p in Path(folder).iterdir() if p.name not in KEPT)


def keep_previous(folder) -> None:
    """The folder's report set copied aside, before its record or report is rewritten; once:
    a copy left by an interrupted rewrite is the last whole set, and is kept."""
    folder = Path(folder)
    if (folder / PREVIOUS).exists() or not folder.is_dir():
        return
    tmp = folder / (PREVIOUS + ".tmp")
    shutil.rmtree(tmp, ignore_errors=True)
    tmp.mkdir()
    for p in _report_set(folder):
        (shutil.copytree if p.is_dir() else shutil.copy2)(p, tmp / p.name)
    tmp.rename(folder / PREVIOUS)


def restore_previous(folder) -> None:
    """The set keep_previous kept, back in place of whatever the failed rewrite wrote."""
    folder, previous = Path(folder), Path(folder) / PREVIOUS
    if not previous.is_dir():
        return
    for p in _report_set(folder):
        shutil.rmtree(p) if p.is_dir() else p.unlink()
    for p in previous.iterdir():
        p.rename(folder / p.name)
    previous.rmdir()


def drop_previous(folder) -> None:
    """The new set is whole: the previous one is no longer needed."""
    shutil.rmtree(Path(folder) / PREVIOUS, ignore_errors=True)


def load_record(folder) -> dict:
    """A stored study's record; InputError if the folder holds none (or a damaged one)."""
    path = Path(folder) / RECORD
    if not path.is_file():
        raise InputError(str(folder), f"no stored study here (no {RECORD}): run it first, "
                         "e.g. python -m predtransfer experiment=NAME")
    try:
        return json.loads(path.read_text())
    except ValueError:
        raise InputError(str(path), "damaged: run the study again to rewrite it") from None


def report_path(folder, name: str) -> Path:
    """Where a study's Markdown report goes: inside the study's own folder, named after the
    study in capitals (results/experiments/readings/READINGS.md)."""
    return Path(folder) / f"{name.upper()}.md"


INDEX = "EXPERIMENTS.md"


def write_index(root) -> Path:
    """<root>/EXPERIMENTS.md: every study stored under <root> (its index.json), with its
    question, setup, report, figure and verdict. Only ``python -m predtransfer.studies.report
    --index ROOT`` writes it (make experiments, for the showcase): a study writes inside its
    own folder alone, so two studies never write one file."""
    root = Path(root)
    lines = ["# Studies beyond the paper", "",
             "Written by `make experiments` (`python -m predtransfer experiment=NAME`, then "
             "`python -m predtransfer.studies.report --index ROOT`); each study is a file in "
             f"experiments/ and stores its runs and report under {root}/<name>/.", ""]
    for path in sorted(root.glob("*/index.json")):
        name = path.parent.name
        index = json.loads(path.read_text())
        lines += [f"## {name}", "", f"**Question.** {index['question']}", "",
                  f"**Setup.** {index['setup']}.", "",
                  f"**Report.** [{name.upper()}.md]({name}/{name.upper()}.md)", "",
                  f"**Verdict.** {index['verdict']}", "",
                  # the answer's one table where the study has one, else its figure
                  *(index["table"] if index.get("table") else
                    [f"![{name}]({name}/{index['figure']})"]), ""]
    store.atomic_write(root / INDEX, lambda tmp: tmp.write_text("\n".join(lines)))
    return root / INDEX


def write_index_entry(folder, index: dict) -> None:
    """A study's index.json, in its folder: its entry in <root>/EXPERIMENTS.md (question,
    setup, verdict: at most three sentences from its data; then its table, Markdown lines,
    where it gives one, else its figure)."""
    (Path(folder) / "index.json").write_text(json.dumps(index, indent=1))


def save_figure(fig, path_stem) -> None:
    """A study's figure as ``path_stem``.png and .pdf (130 dpi), and closed; the PDF without a
    creation date, so that an unchanged figure is an unchanged file."""
    for ext in ("png", "pdf"):
        fig.savefig(f"{path_stem}.{ext}", dpi=130,
                    metadata={"CreationDate": None} if ext == "pdf" else None)
    plt.close(fig)
