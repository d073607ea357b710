"""Studies beyond the paper's figures: ``python -m predtransfer experiment=NAME [overrides]``.

A study is one file in experiments/ (the config group ``experiment``), of one kind, each kind a
module here:
- readings.py: the paper's grid claims under each reading of its open choices;
- pairs.py: one figure's methods on many train/test pairs (generated maps, MiniGrid), claims
  checked pair by pair;
- targets.py: readings of the predicate compared part by part, with stated targets;
- tuning.py: every method's own values, one budget per method on held-out maps (the tuned
  variant).

Running and judging are apart: a kind's ``run`` composes and checks every config of the study
before any run, stores what is not stored yet and writes the study's record (study.json:
what it ran); its ``report`` reads the record and the stored runs only, and writes the
verdicts, figures and Markdown report, so ``python -m predtransfer.studies.report FOLDER``
redraws a report without running anything. Command-line overrides after ``experiment=NAME``
apply to every run; ``run.results_dir=DIR`` sets the root (the study's folder is DIR/NAME).
"""
from pathlib import Path

from omegaconf import OmegaConf

from ..errors import InputError
from . import common, pairs, readings, targets, tuning

KIND_MODULES = {"readings": readings, "pairs": pairs, "targets": targets, "tuning": tuning}
# Command-line overrides a study does not pass on to the configs it composes: its choice, its
# root (each config gets its own folder), its own keys.
NOT_PASSED_ON = ("experiment=", "run.results_dir=", "study.", "+study.", "++study.")


def run(cfg, overrides=()) -> dict:
    """Run the study ``cfg`` describes (what is not stored yet), then write its report;
    returns the report's record (verdicts, comparisons)."""
    extra = [o for o in overrides if not o.startswith(NOT_PASSED_ON)]
    module = KIND_MODULES[cfg.study.kind]
    folder = module.run(narrowed(cfg.study), cfg.run.results_dir, extra)
    return write_report(folder)


def narrowed(spec):
    """The study with ``only_readings`` applied: its readings cut to those named (a study of
    fewer readings, so its record and report say what was run). A targets study compares its
    readings target by target, so it takes every one."""
    only = spec.get("only_readings")
    if only is None:
        return spec
    where = "study.only_readings"
    if spec.kind not in ("readings", "pairs"):
        raise InputError(where, f"a {spec.kind} study runs every reading")
    spec = OmegaConf.to_container(spec, resolve=True)
    named = spec.get("readings") or (pairs.IMPLICIT_READINGS if spec["kind"] == "pairs" else {})
    unknown = [r for r in only if r not in named]
    if unknown or not only:
        raise InputError(where, f"{', '.join(unknown) or 'none given'}: name one or more of "
                         f"the study's readings ({', '.join(named) or 'none'})")
    # in the study's own order: its first reading stays the one the others are read against
    spec.update(readings={r: o for r, o in named.items() if r in only},
                only_readings=None)
    return OmegaConf.create(spec)


def write_report(folder) -> dict:
    """A stored study's verdicts, figures and report, from its record and runs only, written
    as one set with the record: if anything fails, the previous set comes back whole
    (common.keep_previous) and one line says why. (Not named ``report``: importing the
    submodule report.py would rebind that name to it.)"""
    record = common.load_record(folder)
    common.keep_previous(folder)
    try:
        out = KIND_MODULES[record["kind"]].report(record, Path(folder))
    except InputError as e:
        common.restore_previous(folder)
        raise InputError(e.where, f"{e.problem} (the report is not written: the previous one "
                         "is kept whole)") from None
    except Exception as e:
        common.restore_previous(folder)
        first = (str(e).strip().splitlines() or [""])[0]
        raise InputError(str(folder), f"the report could not be written ({type(e).__name__}: "
                         f"{first}); the previous one is kept whole") from e
    except BaseException:  # interrupted: the previous set, whole, and the interruption
        common.restore_previous(folder)
        raise
    common.drop_previous(folder)
    return out
