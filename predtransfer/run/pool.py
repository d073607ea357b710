"""Where the runs compute: joblib's own backends, so a study leaves this machine through an
existing engine, with no scheduler of our own (``run.backend``, ``run.address``).

- ``loky`` (the default): worker processes of this machine, started once per command and
  reused from one joblib call to the next.
- ``dask``: a Dask cluster through ``dask.distributed``'s joblib backend: the scheduler at
  ``run.address`` (``tcp://host:8786``: dask-jobqueue on SLURM, a Kubernetes cluster), or a
  ``LocalCluster`` of ``run.jobs`` single-threaded worker processes.
- ``ray``: a Ray cluster through ``ray.util.joblib``: ``run.address`` (``auto``,
  ``ray://host:10001``), or a local Ray instance of ``run.jobs`` CPUs (``make ray`` installs
  Ray).

A worker computes and returns; it writes nothing (runner.py: the driver stores every run), so
no backend needs a shared filesystem for the results. loky and Dask stream results back as
they end, Ray batch by batch (its backend returns lists); the results are the same on each (a
run's random streams come from its seed alone).
"""
import contextlib
import ctypes
import itertools
import logging
import os
import signal
import threading
import time

from joblib import Parallel, parallel_config

from ..errors import InputError

BACKENDS = ("loky", "dask", "ray")
# The extra that installs a backend's engine (pyproject.toml), and the make target that does,
# for the one-line refusal.
EXTRAS = {"dask": ("cluster", "make test"), "ray": ("ray", "make ray")}

# A loky worker never outlives the process that started it (a kill -9 of the main process
# would otherwise leave its workers computing, some 300 MB each): on Linux the kernel kills it
# when its parent dies (prctl's PR_SET_PDEATHSIG); elsewhere a thread polls the parent every
# WATCH_EVERY_S (a numba kernel holds the GIL, so the thread is only as prompt as the
# kernel's return). And a worker ignores Ctrl-C: the terminal sends it to the whole process
# group, and a worker interrupted mid-task or mid-wait would print its own traceback; the main
# process stops in one line and joblib then ends the workers. Under Dask and Ray a worker's
# parent is the engine's own process (a nanny, a raylet), whose lifetime the engine manages:
# the watchdog would end the worker at once, so it is loky's alone.
PR_SET_PDEATHSIG = 1
WATCH_EVERY_S = 1.0


def _start_worker(main_pid: int) -> None:
    """joblib's initializer of each loky worker process of the main process ``main_pid``."""
    if os.getpid() == main_pid:
        return  # not a worker: joblib ran the tasks in the main process
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    with contextlib.suppress(OSError, AttributeError):
        ctypes.CDLL(None, use_errno=True).prctl(PR_SET_PDEATHSIG, signal.SIGKILL)

    def watch():
        while os.getppid() == main_pid:
            time.sleep(WATCH_EVERY_S)
        os._exit(1)
    threading.Thread(target=watch, daemon=True, name="parent-watchdog").start()


def local(jobs: int, **kwargs) -> Parallel:
    """joblib's Parallel over ``jobs`` loky worker processes, each started by _start_worker
    (the same initializer every time, so joblib reuses its workers from one call to the next).

    loky checks each worker's memory after its tasks with psutil (a dependency for this
    alone), and collects its garbage only when it has grown; without psutil it would run a
    full gc.collect() in every worker each second, 0.2 s with numba's objects loaded."""
    return Parallel(n_jobs=jobs, initializer=_start_worker, initargs=(os.getpid(),), **kwargs)


def _engine(backend: str):
    """The engine's module, or one line saying how to install it."""
    try:
        if backend == "dask":
            import distributed
            return distributed
        import ray
        import ray.util.joblib  # noqa: F401  (registers nothing until register_ray)
        return ray
    except ImportError:
        extra, target = EXTRAS[backend]
        raise InputError("run.backend", f"{backend} is not installed: pip install -e "
                         f"'.[{extra}]' (or {target})") from None


def check(backend: str) -> None:
    """Refuse, before any run, a backend whose engine is not installed."""
    if backend != "loky":
        _engine(backend)


@contextlib.contextmanager
def _quiet(logger: str):
    """The logger ``logger`` at ERROR for the block."""
    log = logging.getLogger(logger)
    level = log.level
    log.setLevel(logging.ERROR)
    try:
        yield
    finally:
        log.setLevel(level)


@contextlib.contextmanager
def pool(jobs: int, backend: str = "loky", address=None):
    """A stream over the backend's workers for the block: ``stream(calls)`` runs joblib's
    delayed calls and yields their results as they end (any order)."""
    if backend == "loky":
        yield local(jobs, return_as="generator_unordered")
        return
    engine = _engine(backend)
    if backend == "dask":
        with contextlib.ExitStack() as stack:
            # the engine's own log lines (workers started, nannies closed) are not ours to print
            stack.enter_context(_quiet("distributed"))
            if address:
                stack.enter_context(engine.Client(address))
            else:
                cluster = stack.enter_context(engine.LocalCluster(
                    n_workers=jobs if jobs > 0 else None, threads_per_worker=1,
                    processes=True, dashboard_address=None, silence_logs=logging.ERROR))
                stack.enter_context(engine.Client(cluster))
            stack.enter_context(parallel_config(backend="dask"))
            # -1: every worker the scheduler has, as they join (a count of 1 would make
            # joblib run the tasks here, in this process)
            yield Parallel(n_jobs=-1, return_as="generator_unordered")
        return
    started = not engine.is_initialized()
    if started:
        engine.init(address=address or None,
                    num_cpus=None if address or jobs == -1 else jobs,  # None: every core
                    include_dashboard=False, log_to_driver=False)
    engine.util.joblib.register_ray()
    try:
        with parallel_config(backend="ray"):
            workers = (int(engine.cluster_resources().get("CPU", 1)) if jobs == -1
                       else jobs)
            # Ray's backend returns lists only (no generator): the runs go in batches of
            # RAY_BATCH per worker, each batch's results stored as it ends, all through one
            # Parallel kept open (each call of a new one starts new Ray workers, which load
            # the kernels again: seconds a batch)
            with Parallel(n_jobs=workers) as parallel:
                yield _batched(parallel, RAY_BATCH * workers)
    finally:
        if started:
            engine.shutdown()


RAY_BATCH = 4  # runs per worker in each of Ray's batches: few idle ends, frequent storing


def _batched(parallel: Parallel, size: int):
    """A stream over ``parallel`` (which returns lists) in batches of ``size`` calls."""
    def stream(calls):
        calls = iter(calls)
        while batch := list(itertools.islice(calls, size)):
            yield from parallel(batch)
    return stream
