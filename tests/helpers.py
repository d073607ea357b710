"""What the tests share: configs composed from the checkout's conf/, tiny runs, results read
back in a fixed order, and the command line run as a user runs it."""
import contextlib
import importlib
import importlib.util
import io
import os
import subprocess
import sys
from pathlib import Path

from predtransfer import EXPERIMENTS_DIR, studies
from predtransfer.core import algorithm as alg
from predtransfer.run import store
from predtransfer.run.conditions import conditions
from predtransfer.run.config import compose, register_studies, validate

ROOT = Path(__file__).resolve().parent.parent
CONF = str(ROOT / "conf")
REWARDS = {"open": -0.01, "wall": -0.1, "lava": -1.0, "goal": 10.0}


def make_cfg(overrides=()):
    return compose(overrides, config_dir=CONF)


def tiny(results_dir, *extra):
    """Overrides that shrink any figure to seconds."""
    return ["run.seeds=2", "run.steps=400", "run.train_steps=400", "run.curve_points=20",
            "run.bootstrap=50", "run.jobs=1", f"run.results_dir={results_dir}", *extra]


def study_folder(tmp_path, studies: dict):
    """Study files in tmp_path/experiments ({name: the YAML text of its study block}), each
    registered as the config ``experiment=NAME``; returns tmp_path."""
    folder = tmp_path / "experiments"
    folder.mkdir()
    for name, text in studies.items():
        # Hydra finds experiments/'s own files first: a test study of the same name would
        # silently run that one instead
        assert not (EXPERIMENTS_DIR / f"{name}.yaml").exists(), f"{name}: a name of experiments/"
        block = "".join(f"  {line}\n" if line.strip() else "\n" for line in text.splitlines())
        (folder / f"{name}.yaml").write_text(f"# @package _global_\nstudy:\n{block}")
    register_studies(folder)
    return tmp_path


def run_study(name, *overrides):
    """``python -m predtransfer experiment=NAME OVERRIDES`` in this process: the study's config
    composed and checked, the study run and reported; returns its report's record."""
    overrides = [f"experiment={name}", *overrides]
    cfg = make_cfg(overrides)
    validate(cfg)
    return studies.run(cfg, overrides)


def params(learner="q_learning", method="no_transfer", _overrides=(), **kw):
    """Params of one condition, taken from the default config (so tests use real values),
    with the config ``_overrides`` and then the Params ``kw``."""
    cfg = make_cfg([f"figure.methods=[{method}]", f"figure.learners=[{learner}]", *_overrides])
    p = dict(conditions(cfg)[0]["params"])
    p.update(kw)
    return alg.Params(**p)


def stored_results(results_dir, figure="fig3"):
    """A figure's stored summary rows (less wall time) and curves, in a fixed order, so two
    result folders can be compared bit for bit."""
    d = store.runs_dir(results_dir, figure)
    s = store.load_summary(d).drop(columns=["wall_seconds"]).sort_values("run_id")
    c = store.load_curves(d).sort_values(["method", "learner", "variant", "seed", "step"])
    return s.reset_index(drop=True), c.reset_index(drop=True)


def cli(*args, cwd=None):
    """``python ARGS`` as a user runs it (not allowed to write the showcase)."""
    env = {k: v for k, v in os.environ.items() if k != store.SHOWCASE_ENV}
    return subprocess.run([sys.executable, *args], capture_output=True, text=True, cwd=cwd,
                          env=env)


# The entry point behind each ``python -m MODULE`` (its ``if __name__ == "__main__"`` block).
ENTRY_POINTS = {"predtransfer": ("predtransfer.cli", "entry")}


def command(*args, cwd=None):
    """``python -m MODULE ARGS`` run in this process: the same entry point with the same
    sys.argv, its exit code and what it writes to stdout and stderr, as ``cli`` returns them,
    without an interpreter's start (about 5 s). For tests whose subject is what a command
    says and writes; a test of the process itself (signals, a second process, an installed
    copy, a fresh numba cache) uses ``cli``. The environment and the current folder are
    restored afterwards (the entry point sets HYDRA_FULL_ERROR)."""
    assert args[0] == "-m", args
    module, argv = args[1], list(args[2:])
    name, function = ENTRY_POINTS.get(module, (module, "main"))
    entry = getattr(importlib.import_module(name), function)
    saved_argv, saved_env, saved_cwd = sys.argv, dict(os.environ), os.getcwd()
    out, err = io.StringIO(), io.StringIO()
    os.environ.pop(store.SHOWCASE_ENV, None)
    spec = importlib.util.find_spec(module)
    main_file = (Path(spec.origin).with_name("__main__.py") if spec.submodule_search_locations
                 else Path(spec.origin))
    sys.argv = [str(main_file), *argv]
    code = 0
    try:
        if cwd is not None:
            os.chdir(cwd)
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            returned = entry()
        code = returned or 0
    except SystemExit as e:
        code = e.code if isinstance(e.code, int) else (0 if e.code is None else 1)
    finally:
        sys.argv = saved_argv
        os.chdir(saved_cwd)
        os.environ.clear()
        os.environ.update(saved_env)
    return subprocess.CompletedProcess([sys.executable, *args], code, out.getvalue(),
                                       err.getvalue())


def one_line_error(proc, *expected):
    """The process stopped with exit code 2 and one line on stderr holding ``expected``."""
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in proc.stderr, proc.stderr
    for text in expected:
        assert text in lines[0], lines[0]


def snapshot(folder):
    return {p: p.read_bytes() for p in Path(folder).rglob("*") if p.is_file()}


def truncate(path, keep=0.5):
    """Cut a file short, as a killed writer or a full disk would."""
    data = path.read_bytes()
    path.write_bytes(data[:int(len(data) * keep)])


# The learners as the tests run them, from learners.LEARNERS (so a new learner is checked
# with no list to edit): those a figure runs, and the compute-matched controls (a learner
# that is another's COMPUTE_MATCHED: it runs no control of its own).
def _learner_roles():
    from predtransfer.learners import LEARNERS
    controls = {m.COMPUTE_MATCHED[0] for m in LEARNERS.values()
                if m.COMPUTE_MATCHED and m.COMPUTE_MATCHED[0] != m.NAME}
    return ([n for n in LEARNERS if n not in controls], [n for n in LEARNERS if n in controls])


FIGURE_LEARNERS, CONTROL_LEARNERS = _learner_roles()
# The paper's learners (Fig. 3's), whose tests cross every part of a domain; another learner's
# cases are those that reach its face in a way of their own (each test file says which).
PAPER_LEARNERS = tuple(make_cfg(["figure=fig3"]).figure.learners)


_FULL_COLLECTIONS = []  # in a worker process: the full garbage collections since it was asked


def full_collections_while_sleeping(seconds: float) -> tuple:
    """A worker's task: sleep ``seconds``; (this process's id, the full garbage collections
    it has made since its first such task)."""
    import gc
    import time
    if not _FULL_COLLECTIONS:
        _FULL_COLLECTIONS.append(0)
        gc.callbacks.append(lambda phase, info: phase == "start" and info["generation"] == 2
                            and _FULL_COLLECTIONS.__setitem__(0, _FULL_COLLECTIONS[0] + 1))
    time.sleep(seconds)
    return os.getpid(), _FULL_COLLECTIONS[0]
