"""Command line: ``python -m predtransfer figure=fig3 [key=value ...]`` (Hydra).

Runs the figure's sweep (skipping runs already stored), rebuilds results/summary.parquet and
draws the figure. Bad input stops before any run with one line naming the key or file: every
point of a multirun sweep is composed and validated before the first one starts.
"""
import itertools
import sys
from pathlib import Path

import hydra
from omegaconf import DictConfig

from .errors import InputError

CONF_DIR = str(Path(__file__).resolve().parent.parent / "conf")
MAX_PRECHECKED = 10_000  # sweep points composed up front; a larger sweep checks this many


def main(cfg: DictConfig) -> None:
    """Plain function behind the Hydra entry point; tests call it with a composed config."""
    from . import experiment, plots, runner, store

    experiment.validate(cfg)
    if cfg.figure.kind == "maps":
        plots.draw_maps(cfg)
        return
    if cfg.figure.kind == "enclosures":
        plots.draw_enclosures(cfg)
        return
    runner.run_figure(cfg)
    store.write_summary(cfg.run.results_dir)
    plots.draw_figure(cfg.run.results_dir, cfg.figure.name)


def _hydra_message(error: Exception) -> str:
    """Hydra's multi-line message as one line (with the available options, if it lists any)."""
    lines = [ln.strip() for ln in str(error).splitlines() if ln.strip()]
    head = lines[0] if lines else type(error).__name__
    if "Available options" in str(error):
        i = next(k for k, ln in enumerate(lines) if ln.startswith("Available options"))
        options = list(itertools.takewhile(lambda ln: not ln.startswith("Config search path"),
                                           lines[i + 1:]))
        head += f" (available: {', '.join(options)})"
    return head


def precheck(argv: list) -> None:
    """Compose and validate every sweep point of the command line; raise InputError."""
    from hydra import compose, initialize_config_dir
    from hydra.core.override_parser.overrides_parser import OverridesParser
    from hydra.errors import HydraException
    from omegaconf.errors import OmegaConfBaseException

    from .experiment import validate

    args = [a for a in argv if not a.startswith("-") and not a.startswith(("hydra.", "hydra/"))]
    try:
        parsed = OverridesParser.create().parse_overrides(args)
        choices = [[f"{o.get_key_element()}={v}" for v in o.sweep_string_iterator()]
                   if o.is_sweep_override() else [o.input_line] for o in parsed]
        with initialize_config_dir(config_dir=CONF_DIR, version_base="1.3"):
            for point in itertools.islice(itertools.product(*choices), MAX_PRECHECKED):
                validate(compose(config_name="config", overrides=list(point)))
    except (HydraException, OmegaConfBaseException) as e:
        raise InputError("command line", _hydra_message(e)) from None
    except InputError as e:
        if len(choices) and any(len(c) > 1 for c in choices):
            raise InputError(e.where, f"{e.problem} (in sweep point {' '.join(point)})") from None
        raise


@hydra.main(version_base="1.3", config_path="../conf", config_name="config")
def cli(cfg: DictConfig) -> None:
    try:
        main(cfg)
    except InputError as e:
        print(f"predtransfer: error: {e}", file=sys.stderr)
        sys.exit(2)


if __name__ == "__main__":
    try:
        precheck(sys.argv[1:])
    except InputError as e:
        print(f"predtransfer: error: {e}", file=sys.stderr)
        sys.exit(2)
    cli()
