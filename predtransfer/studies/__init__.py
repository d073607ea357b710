"""Studies beyond the paper's figures: ``python -m predtransfer experiment=NAME [overrides]``.

A study is one YAML file in experiments/ that opens with its question in a comment, of one
kind (``kind``, default ``readings``), each kind a module here:
- readings.py: the paper's grid claims under each reading of its open choices;
- pairs.py: one figure's methods on many train/test pairs (generated maps, MiniGrid), claims
  checked pair by pair;
- targets.py: readings of the predicate compared part by part, with stated targets.

Command-line overrides after ``experiment=NAME`` apply to every run; ``run.results_dir=DIR``
sets the root (default work/experiments; results/experiments is ``make experiments``' alone).
"""
import sys

from ..errors import InputError
from ..run import store
from . import pairs, readings, targets
from .common import _split_root, known, load

KIND_MODULES = {"readings": readings, "pairs": pairs, "targets": targets}


def run(name: str, overrides=()) -> dict:
    """Run a study (what is not stored yet) and write its outputs; returns its record."""
    spec = load(name)
    root, extra = _split_root(list(overrides))
    store.check_results_dir(root, "run.results_dir")
    return KIND_MODULES[spec.get("kind", "readings")].run(name, spec, root, extra)


def main(argv) -> int:
    """``experiment=NAME [overrides]`` (argv without the program name)."""
    names = [a.split("=", 1)[1] for a in argv if a.startswith("experiment=")]
    rest = [a for a in argv if not a.startswith("experiment=")]
    try:
        if len(names) != 1 or "," in names[0]:
            raise InputError("experiment", "give exactly one study, e.g. experiment=readings "
                             f"(known: {', '.join(known())})")
        run(names[0], rest)
    except InputError as e:
        print(f"predtransfer: error: {e}", file=sys.stderr)
        return 2
    return 0
