"""The command line: ``python -m predtransfer figure=fig3 [key=value ...]`` runs a paper figure,
``python -m predtransfer experiment=NAME [key=value ...]`` a study of experiments/.

Hydra parses the command line and composes the config (@hydra.main); ``main`` is the plain
function behind it, which tests call with a composed config. Bad input stops before any run
with one line naming the key or file (``entry``): Hydra's own errors are raised to it
(HYDRA_FULL_ERROR) and said in one line, and a multirun's sweep points are each composed and
checked before the first one starts (CheckSweep, a Hydra callback).
"""
import contextlib
import itertools
import math
import os
import signal
import sys
import time
from pathlib import Path

import hydra
from hydra.core.hydra_config import HydraConfig
from hydra.core.override_parser.overrides_parser import OverridesParser
from hydra.errors import HydraException
from hydra.experimental.callback import Callback
from hydra.types import RunMode
from omegaconf import DictConfig, OmegaConf
from omegaconf.errors import OmegaConfBaseException

from . import CONF_DIR
from .errors import InputError, check_environment, write_failure
from .run import store
from .run.config import composing, describe, help_page, name_study, validate

# The studies, the drawing and the runner (statsmodels, scipy.stats, matplotlib, joblib) are
# imported where a command needs them, so --help and a one-line input error start fast.

MAX_PRECHECKED = 10_000  # sweep points composed up front; a larger sweep checks this many
SAY_CHECKING = 50  # more points than this: checking them is said, with the time it took
COMPOSE_SECONDS = 0.3  # composing and checking one point, measured here (the estimate said)
# A basic-launcher sweep of at most this many figure points runs them as one stream (their
# composed configs held meanwhile: some 100 kB each); a larger one runs point by point.
MAX_TOGETHER = 1_000
SWEEP_POINTS_ENV = "PREDTRANSFER_SWEEP_POINTS"
# The sweep's own folder, whose multirun/ keeps its record (multirun.yaml): the deepest folder
# holding every point's results folder (conf/config.yaml's hydra.sweep.dir reads it), so
# neither a value no point has nor each point's folder gets one.
SWEEP_ROOT_ENV = "PREDTRANSFER_SWEEP_ROOT"


class Refused(BaseException):
    """Bad input found inside Hydra's run of the application (a job, a callback): carried
    past Hydra, which reports an Exception of a job in lines of its own and turns one of a
    callback into a warning, to ``entry``, which says it in one line."""

    def __init__(self, error: InputError):
        super().__init__(str(error))
        self.error = error


def main(cfg: DictConfig, overrides=()):
    """Run what ``cfg`` describes: a study (``cfg.study``), or a figure's runs that are not
    stored yet, results/summary.parquet and the figure. ``overrides``: the command line's, which
    a study applies to every config it composes. Returns, for a figure's runs, the objective a
    Hydra sweeper optimises (objective); else None."""
    validate(cfg)
    if cfg.study is not None:
        from . import studies
        studies.run(cfg, overrides)
        return None
    from .analysis import figures
    from .run import runner
    with store.locked(cfg.run.results_dir, cfg.figure.name):  # one writer at a time
        if cfg.figure.kind == "maps":
            figures.draw_maps(cfg)
        elif cfg.figure.kind == "enclosures":
            figures.draw_enclosures(cfg)
        else:
            ids = runner.run_figure(cfg)
            if _where(cfg) in _DRAWN:  # drawn from these very runs by run_together
                _DRAWN.discard(_where(cfg))
            else:
                store.write_summary(cfg.run.results_dir)
                figures.draw_curves(cfg.run.results_dir, cfg.figure.name)
            return objective(cfg, ids)
    return None


def objective(cfg, run_ids) -> float:
    """run.objective's mean over the runs ``run_ids`` of the figure (NaN where a run has none:
    a sweeper then sees a failed trial, not a number)."""
    rows = store.summary_records(store.runs_dir(cfg.run.results_dir, cfg.figure.name), run_ids)
    values = [row.get(cfg.run.objective) for row in rows]
    values = [float("nan") if v is None else float(v) for v in values]
    return float(sum(values) / len(values)) if values else float("nan")


def _shared_folder(first, second, cfg) -> str:
    """The problem of two sweep points that would write one figure into one folder (the
    figure's manifest would keep only the last one's runs)."""
    differ = [b for a, b in zip(first, second) if a != b]
    keys = [d.split("=")[0] for d in differ]
    return (f"sweep points {' '.join(first)} and {' '.join(second)} would both write "
            f"{cfg.figure.name} into {cfg.run.results_dir}; give each its own folder, e.g. "
            f"'run.results_dir={cfg.run.results_dir}/" + "_".join(
                f"{k.split('.')[-1]}${{{k}}}" for k in keys) + "'")


def sweep_choices(overrides) -> list:
    """Each override of a multirun's command line as the list of its sweep's values (one value
    for an override that does not sweep), by Hydra's own override parser."""
    parsed = OverridesParser.create().parse_overrides(list(overrides))
    choices = []
    for o in parsed:
        if o.is_interval_sweep():  # a sweeper's (Optuna's) range: its two ends are checked
            ends = o.value()
            choices.append([f"{o.get_key_element()}={v}" for v in (ends.start, ends.end)])
        elif o.is_sweep_override():
            choices.append([f"{o.get_key_element()}={v}" for v in o.sweep_string_iterator()])
        else:
            choices.append([o.input_line])
    return choices


class CheckSweep(Callback):
    """Before a multirun's first job: compose and validate every sweep point, and refuse two
    points that would write one figure into one folder; each job then says which point of how
    many it is."""

    def on_multirun_start(self, config: DictConfig, **kwargs) -> None:
        try:
            trials = config.hydra.sweeper.get("n_trials")  # a sweeper that picks its points
            together = trials is None and config.hydra.launcher._target_ == BASIC_LAUNCHER
            cfgs = self._check(task_overrides(config.hydra), config.hydra.job.config_name,
                               keep=together)
            if trials is not None:
                os.environ[SWEEP_POINTS_ENV] = str(trials)
            elif together:
                run_together(cfgs)
        except InputError as e:
            raise Refused(e) from None

    @staticmethod
    def _check(overrides, config_name, keep=False) -> list:
        """Every sweep point composed and checked (said, with the time it took, when there
        are more than SAY_CHECKING); with ``keep``, the configs of the points that run
        figures, up to MAX_TOGETHER of them (more: none, and each point runs alone)."""
        choices = sweep_choices(overrides)
        writers = {}  # (results folder, figure) -> the sweep point writing it
        folders = set()  # every point's results folder
        runs = []
        points = min(math.prod(len(c) for c in choices), MAX_PRECHECKED)
        keep = keep and points <= MAX_TOGETHER
        t0 = time.perf_counter()
        if points > SAY_CHECKING:
            print(f"[sweep] checking {points:,} sweep points before the first one starts "
                  f"(about {points * COMPOSE_SECONDS / 60:.0f} min) ...", file=sys.stderr, flush=True)
        with composing(config_name=config_name) as compose:
            for point in itertools.islice(itertools.product(*choices), MAX_PRECHECKED):
                try:
                    cfg = compose(point)
                    validate(cfg)
                except InputError as e:
                    raise InputError(e.where, f"{e.problem} (in sweep point "
                                              f"{' '.join(point)})") from None
                if cfg.study is not None:
                    continue  # a study checks its own configs before it runs
                where = _where(cfg)
                if where in writers:
                    raise InputError("run.results_dir", _shared_folder(writers[where], point, cfg))
                writers[where] = point
                folders.add(cfg.run.results_dir)
                if keep and cfg.figure.kind not in ("maps", "enclosures"):
                    runs.append(cfg)
        if points > SAY_CHECKING:
            print(f"[sweep] {points:,} points checked in {time.perf_counter() - t0:.0f} s",
                  file=sys.stderr, flush=True)
        os.environ[SWEEP_POINTS_ENV] = str(math.prod(len(c) for c in choices))
        if folders:
            os.environ[SWEEP_ROOT_ENV] = os.path.commonpath(
                [os.path.abspath(f) for f in folders])
        return runs

    def on_job_start(self, config: DictConfig, **kwargs) -> None:
        hc = HydraConfig.get()
        if hc.mode == RunMode.MULTIRUN:
            total = os.environ.get(SWEEP_POINTS_ENV, "?")
            print(f"[sweep point {hc.job.num + 1} of {total}] {' '.join(hc.overrides.task)}",
                  flush=True)


BASIC_LAUNCHER = "hydra._internal.core_plugins.basic_launcher.BasicLauncher"


# The (results folder, figure) of the sweep points whose summary and figures run_together
# has written already: each such point then only finds its runs stored.
_DRAWN = set()


def _where(cfg) -> tuple:
    """The (results folder, figure) a config writes: one writer each in a sweep."""
    return str(Path(cfg.run.results_dir).resolve()), cfg.figure.name


def run_together(cfgs) -> None:
    """The runs of a sweep whose points run one after another in this process (Hydra's basic
    launcher): one stream over one pool, longest first across the points, before the first
    point starts; then each folder's summary and every point's figures, the figures drawn on
    the workers side by side (drawn here alone under a backend that computes elsewhere); each
    point then finds its runs stored and drawn. (A launcher that spreads the points over
    processes or machines gets them one by one.)"""
    if len(cfgs) < 2:
        return
    from .analysis import figures
    from .run import runner
    folders = dict.fromkeys(_where(c)[0] for c in cfgs)
    with contextlib.ExitStack() as stack:
        for folder in folders:
            stack.enter_context(store.locked(folder, "a sweep's runs"))
        runner.run_figures(cfgs, f"sweep of {len(cfgs)} figures")
        for folder in folders:
            store.write_summary(folder)
        run = cfgs[0].run
        figures.draw_curves_of([(c.run.results_dir, c.figure.name) for c in cfgs],
                               run.jobs if run.backend == "loky" else 1)
    _DRAWN.update(_where(c) for c in cfgs)


def task_overrides(hydra_cfg) -> list:
    """The command line's overrides as typed (an interpolation such as ${learner.alpha} in
    one of them left as it is, not resolved)."""
    return list(OmegaConf.to_container(hydra_cfg.overrides.task, resolve=False))


@hydra.main(version_base="1.3", config_path=CONF_DIR, config_name="config")
def cli(cfg: DictConfig):
    try:
        hc = HydraConfig.get()
        return main(name_study(cfg, hc.runtime.choices.get("experiment")), task_overrides(hc))
    except InputError as e:
        raise Refused(e) from None
    except OSError as e:  # past Hydra too, to be said in one line (errors.write_failure)
        failure = write_failure(e)
        if failure is None:
            raise
        raise Refused(failure) from None


def _error(message: str, code: int = 2) -> None:
    print(f"predtransfer: {message}", file=sys.stderr)
    sys.exit(code)


def _raised_by_hydra(error: BaseException) -> bool:
    """Whether ``error`` was raised inside Hydra's own code (not the application's)."""
    tb = error.__traceback__
    while tb.tb_next is not None:
        tb = tb.tb_next
    return Path(hydra.__file__).parent in Path(tb.tb_frame.f_code.co_filename).parents


def _terminated(signum, frame):
    raise KeyboardInterrupt


def entry() -> None:
    """``python -m predtransfer``: Hydra's application, every error in one line (unless the
    user asked Hydra for full tracebacks with HYDRA_FULL_ERROR=1)."""
    full = os.environ.get("HYDRA_FULL_ERROR") == "1"
    os.environ["HYDRA_FULL_ERROR"] = "1"  # Hydra raises its errors here instead of printing them
    signal.signal(signal.SIGTERM, _terminated)  # a kill: the same line and resume as Ctrl-C
    try:
        check_environment()
        if any(arg in ("--help", "-h") for arg in sys.argv[1:]):
            print(help_page())  # Hydra's template, filled in without Hydra (help_page)
            return
        cli()
    except (InputError, Refused) as e:
        _error(f"error: {e}")
    except (HydraException, OmegaConfBaseException) as e:  # (Hydra's missing config is an
        if full:                                            # OSError too: first, here)
            raise
        _error(f"error: {describe(e)}")
    except OSError as e:  # a file that cannot be written: one line (errors.write_failure)
        failure = write_failure(e)
        if failure is None or full:
            raise
        _error(f"error: {failure}")
    except ValueError as e:  # Hydra's own usage errors (-m with --cfg, say): one line too
        if full or not _raised_by_hydra(e):
            raise
        _error(f"error: command line: {e}")
    except KeyboardInterrupt as e:
        stored = (f"{e.stored} of {e.figure}'s {e.total} runs stored"
                  if hasattr(e, "stored") else "the runs stored so far are kept")
        _error(f"interrupted; {stored}: run the same command again to resume", 130)
