"""Command line: ``python -m predtransfer figure=fig3 [key=value ...]`` (Hydra), or
``python -m predtransfer experiment=NAME [key=value ...]`` for a study of experiments/ (study.py).

Runs the figure's sweep (skipping runs already stored), rebuilds results/summary.parquet and
draws the figure. Bad input stops before any run with one line naming the key or file: every
point of a multirun sweep is composed and validated before the first one starts.
"""
import itertools
import math
import os
import sys
from pathlib import Path

import hydra
from omegaconf import DictConfig

from . import CONF_DIR
from .errors import InputError
MAX_PRECHECKED = 10_000  # sweep points composed up front; a larger sweep checks this many


def main(cfg: DictConfig) -> None:
    """Plain function behind the Hydra entry point; tests call it with a composed config."""
    from .analysis import figures as plots
    from .run import conditions as experiment
    from .run import runner, store

    experiment.validate(cfg)
    with store.locked(cfg.run.results_dir, cfg.figure.name):  # one writer at a time
        if cfg.figure.kind == "maps":
            plots.draw_maps(cfg)
        elif cfg.figure.kind == "enclosures":
            plots.draw_enclosures(cfg)
        else:
            runner.run_figure(cfg)
            store.write_summary(cfg.run.results_dir)
            plots.draw_figure(cfg.run.results_dir, cfg.figure.name)


# Hydra's own flags: those that only show something (no run: nothing to check), and those
# whose value is the next argument (not an override).
SHOW_FLAGS = {"--help", "-h", "--hydra-help", "--version", "--cfg", "-c", "--info", "-i",
              "--shell-completion", "-sc", "--experimental-rerun", "--resolve"}
VALUE_FLAGS = {"--package", "-p", "--config-path", "-cp", "--config-name", "-cn",
               "--config-dir", "-cd", "--cfg", "-c", "--experimental-rerun"}


def split_argv(argv: list) -> tuple:
    """(overrides, {flag: value}) of a command line, Hydra's flags and their values apart."""
    overrides, flags, i = [], {}, 0
    while i < len(argv):
        arg = argv[i]
        name, eq, value = arg.partition("=")
        if arg.startswith("-") and name in VALUE_FLAGS:
            if not eq and i + 1 < len(argv):
                i += 1
                value = argv[i]
            flags[name] = value
        elif arg.startswith("-"):
            flags[name] = value if eq else True
        elif not arg.startswith(("hydra.", "hydra/")):
            overrides.append(arg)
        i += 1
    return overrides, flags


def _shared_folder(first, second, cfg) -> str:
    """The problem of two sweep points that would write one figure into one folder (the
    figure's manifest would keep only the last one's runs)."""
    differ = [b for a, b in zip(first, second) if a != b]
    keys = [d.split("=")[0] for d in differ]
    return (f"sweep points {' '.join(first)} and {' '.join(second)} would both write "
            f"{cfg.figure.name} into {cfg.run.results_dir}; give each its own folder, e.g. "
            f"'run.results_dir={cfg.run.results_dir}/" + "_".join(
                f"{k.split('.')[-1]}${{{k}}}" for k in keys) + "'")


def precheck(argv: list) -> int:
    """Compose and validate every sweep point of the command line; raise InputError. Returns
    the number of sweep points (1 without a sweep)."""
    from hydra.core.override_parser.overrides_parser import OverridesParser
    from hydra.errors import HydraException
    from omegaconf.errors import OmegaConfBaseException

    from .run.config import composer, describe
    from .run.conditions import validate

    args, flags = split_argv(argv)
    if SHOW_FLAGS & set(flags):
        return 0  # Hydra shows the config, its help or its info: nothing runs
    config_name = str(flags.get("--config-name", flags.get("-cn", "config")))
    config_dir = flags.get("--config-dir", flags.get("-cd", flags.get(
        "--config-path", flags.get("-cp", CONF_DIR))))
    try:
        parsed = OverridesParser.create().parse_overrides(args)
    except (HydraException, OmegaConfBaseException) as e:
        raise describe(e, list) from None
    choices = [[f"{o.get_key_element()}={v}" for v in o.sweep_string_iterator()]
               if o.is_sweep_override() else [o.input_line] for o in parsed]
    sweep = any(len(c) > 1 for c in choices)
    writers = {}  # (results folder, figure) -> the sweep point writing it
    with composer(config_dir, config_name) as compose:
        for point in itertools.islice(itertools.product(*choices), MAX_PRECHECKED):
            try:
                cfg = compose(point)
                validate(cfg)
            except InputError as e:
                if sweep:
                    raise InputError(e.where, f"{e.problem} (in sweep point "
                                              f"{' '.join(point)})") from None
                raise
            where = (str(Path(cfg.run.results_dir).resolve()), cfg.figure.name)
            if where in writers and ("-m" in flags or "--multirun" in flags):
                raise InputError("run.results_dir", _shared_folder(writers[where], point, cfg))
            writers[where] = point
    return math.prod(len(c) for c in choices)


SWEEP_POINTS_ENV = "PREDTRANSFER_SWEEP_POINTS"


def _announce_sweep_point() -> None:
    """'[sweep point k of N] overrides' at the start of each point of a multirun."""
    from hydra.core.hydra_config import HydraConfig
    from hydra.types import RunMode
    try:
        hc = HydraConfig.get()
    except ValueError:
        return
    if hc.mode == RunMode.MULTIRUN:
        total = os.environ.get(SWEEP_POINTS_ENV, "?")
        print(f"[sweep point {hc.job.num + 1} of {total}] {' '.join(hc.overrides.task)}",
              flush=True)


@hydra.main(version_base="1.3", config_path=CONF_DIR, config_name="config")
def cli(cfg: DictConfig) -> None:
    try:
        _announce_sweep_point()
        main(cfg)
    except InputError as e:
        print(f"predtransfer: error: {e}", file=sys.stderr)
        sys.exit(2)


def entry() -> None:
    """The command line: a study of experiments/, or a figure (Hydra)."""
    if any(arg.startswith("experiment=") for arg in sys.argv[1:]):  # a study (studies/)
        from .studies import main as study_main
        sys.exit(study_main(sys.argv[1:]))
    try:
        os.environ[SWEEP_POINTS_ENV] = str(precheck(sys.argv[1:]))
    except InputError as e:
        print(f"predtransfer: error: {e}", file=sys.stderr)
        sys.exit(2)
    cli()
