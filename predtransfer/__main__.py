"""Command line: ``python -m predtransfer figure=fig3 [key=value ...]`` (Hydra).

Runs the figure's sweep (skipping runs already stored), rebuilds results/summary.parquet and
draws the figure. Bad input stops before any run with one line naming the key or file.
"""
import sys

import hydra
from omegaconf import DictConfig

from .errors import InputError


def main(cfg: DictConfig) -> None:
    """Plain function behind the Hydra entry point; tests call it with a composed config."""
    from . import experiment, plots, runner, store

    experiment.validate(cfg)
    if cfg.figure.kind == "maps":
        plots.draw_maps(cfg)
        return
    runner.run_figure(cfg)
    store.write_summary(cfg.run.results_dir)
    plots.draw_figure(cfg.run.results_dir, cfg.figure.name)


@hydra.main(version_base="1.3", config_path="../conf", config_name="config")
def cli(cfg: DictConfig) -> None:
    try:
        main(cfg)
    except InputError as e:
        print(f"predtransfer: error: {e}", file=sys.stderr)
        sys.exit(2)


if __name__ == "__main__":
    cli()
