"""What every study shares: its spec file in experiments/, the configs it composes (each
validated before any run), where its outputs go, the index of studies, its figures' files."""
import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from omegaconf import OmegaConf  # noqa: E402

from ..errors import InputError  # noqa: E402
from ..run import store  # noqa: E402
from ..run.conditions import validate  # noqa: E402

EXPERIMENTS_DIR = store.CHECKOUT / "experiments"
KINDS = ("readings", "pairs", "targets")  # one module each, in this folder
DEFAULT_ROOT = "work/experiments"
SHORT = {"q_learning": "Q", "model_based": "MB"}


def known() -> list:
    return sorted(p.stem for p in EXPERIMENTS_DIR.glob("*.yaml"))


def load(name: str):
    path = EXPERIMENTS_DIR / f"{name}.yaml"
    if not path.is_file():
        raise InputError(f"experiment={name}", f"no such study in {EXPERIMENTS_DIR} "
                         f"(known: {', '.join(known()) or 'none'})")
    try:
        spec = OmegaConf.load(path)
    except Exception as e:  # YAML syntax
        raise InputError(str(path), f"not a valid study file ({str(e).splitlines()[0]})") from None
    kind = spec.get("kind", "readings")
    if kind not in KINDS:
        raise InputError(str(path), f"unknown kind {kind!r} (known: {', '.join(KINDS)})")
    if kind == "readings":
        for key in ("question", "figures", "overrides", "readings"):
            if key not in spec:
                raise InputError(str(path), f"missing key {key!r}")
    return spec


def _split_root(overrides):
    root, rest = DEFAULT_ROOT, []
    for o in overrides:
        if o.startswith("run.results_dir="):
            root = o.split("=", 1)[1]
        else:
            rest.append(o)
    return root, rest


def compose_checked(compose, overrides, where: str):
    """The config of ``overrides``, validated; a problem raises InputError naming ``where``
    (the study and the part of it: every config of a study is checked before any run)."""
    try:
        cfg = compose(overrides)
        validate(cfg)
    except InputError as e:
        raise InputError(e.where, f"{e.problem} ({where})") from None
    return cfg


def report_path(root, name: str) -> Path:
    """Where a study's Markdown report goes: beside <root>, named after the study in capitals
    (results/READINGS.md for the readings study under results/experiments)."""
    return Path(root).parent / f"{name.upper()}.md"


def write_index(root) -> None:
    """EXPERIMENTS.md beside <root>: every study stored under it (its index.json), with its
    question, setup, report, figure and verdict."""
    root = Path(root)
    lines = ["# Studies beyond the paper", "",
             "Written by `make experiments` (`python -m predtransfer experiment=NAME`); each "
             "study is a file in experiments/ and stores its runs under "
             f"{root}/<name>/.", ""]
    for path in sorted(root.glob("*/index.json")):
        name = path.parent.name
        index = json.loads(path.read_text())
        lines += [f"## {name}", "", f"**Question.** {index['question']}", "",
                  f"**Setup.** {index['setup']}.", "",
                  f"**Table.** [{name.upper()}.md]({name.upper()}.md)", "",
                  f"![{name}]({path.parent.relative_to(root.parent)}/{index['figure']})", "",
                  f"**Verdict.** {index['verdict']}", ""]
    (root.parent / "EXPERIMENTS.md").write_text("\n".join(lines))


def save_figure(fig, path_stem) -> None:
    """A study's figure as ``path_stem``.png and .pdf (130 dpi), and closed; the PDF without a
    creation date, so that an unchanged figure is an unchanged file."""
    for ext in ("png", "pdf"):
        fig.savefig(f"{path_stem}.{ext}", dpi=130,
                    metadata={"CreationDate": None} if ext == "pdf" else None)
    plt.close(fig)


