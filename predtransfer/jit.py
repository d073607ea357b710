"""The one way kernels are compiled, and the one way they hold state.

cache=True: compiled once per machine, not once per run or per worker (NUMBA_CACHE_DIR is set
in predtransfer/__init__.py). error_model="numpy": no Python ZeroDivisionError checks in the
loops (they cost the model-based learner about half its speed); every division in the kernels
has a denominator known to be positive.

A few integers that a loop reassigns start as ``np.int64(...)``, not as a bare literal
(``k = 0``): numba types a literal start as a literal type, and where it widens to int64 only
in a later round of type inference, that round retypes every inlined overload of the kernel
(the learner dispatch, learners/__init__.py) with the learner's update: Fig. 3's model-based
prediction kernel compiled 15% slower for it (docs/performance.md). With them, Algorithm 1's
kernels (core/algorithm.py) are typed in two rounds (one to type, one to confirm).

State (an environment's tables, a learner's knowledge) lives in numba StructRefs, not
namedtuples: passing a namedtuple of n arrays into a kernel costs n atomic reference-count
updates per call, which makes the per-step loop six times slower; a StructRef costs one.
"""
import contextlib
import copy
import fcntl
import functools
import hashlib
import itertools
import os
import threading
import sys

import numba
import numpy as np
from numba import njit
from numba.core import caching, inline_closurecall, ir, types
from numba.experimental import structref


def _save_under_lock(self, key, data):
    """numba's IndexDataCacheFile.save, made safe for processes compiling at once.

    numba reads the cache index, picks the first free data file name, rewrites the index and
    then writes the data, with no lock: two processes saving different kernels of one index
    (the task kernels of every combination of parts share one) could pick the same name, and
    one would later load the other's machine code. Here the whole save holds an exclusive lock
    on the index, and the data is written before the index that names it, so a process reading
    meanwhile finds either no entry or a whole one. The joblib workers compile a figure's
    kernels side by side (runner._warm_up) under it. A cache that cannot take the kernel (a
    full disk, a capped file size) is left as it was: the kernel, compiled in memory, runs,
    and compiles again next time (said once a process).
    """
    try:
        handle = open(self._index_path + ".lock", "a")
    except OSError:  # a read-only cache: numba's own save fails quietly, as it would
        return self.unlocked_save(key, data)
    with handle:
        fcntl.flock(handle, fcntl.LOCK_EX)
        overloads = self._load_index()
        data_name = overloads.get(key)
        new = data_name is None
        if new:
            existing = set(overloads.values())
            data_name = next(name for name in map(self._data_name, itertools.count(1))
                             if name not in existing)
        try:  # numba writes each file to a temporary and renames it: no half file is left
            self._save_data(data_name, data)
            if new:
                overloads[key] = data_name
                self._save_index(overloads)
        except OSError as e:
            if not _UNCACHED:
                print(f"predtransfer: numba's cache ({os.path.dirname(self._index_path)}) "
                      f"cannot take compiled kernels ({e.strerror}): they compile again next "
                      "time", file=sys.stderr)
            _UNCACHED.append(self._index_path)


_UNCACHED = []  # the kernels this process could not cache


if not hasattr(caching.IndexDataCacheFile, "unlocked_save"):  # once, even if reloaded
    caching.IndexDataCacheFile.unlocked_save = caching.IndexDataCacheFile.save
    caching.IndexDataCacheFile.save = _save_under_lock


# Inlining without the copies nobody reads. numba's inliner (inline="always": inline_kernel
# below) builds the callee's IR afresh for each call site (InlineWorker.inline_function), then
# InlineWorker.inline_ir copies it twice before splicing it in: one copy to mutate, one kept
# "unmutated" that inline_function's caller drops. Each copy deep-copies the IR block by block,
# and each block's copy copies the function's whole variable scope again, so the cost grows as
# blocks x variables of a callee that holds its own inlined callees: more than half of the
# compile of Fig. 3's kernels (numba issues 8989 and 9204; docs/performance.md). Under the numba
# version this was read against (INLINE_COPIES_READ_FOR, the pinned one), inline_function's IR
# is spliced in uncopied; the machine code is the same (tests/unit/test_jit.py compares the LLVM
# IR). Any other numba version is left alone: it compiles as it does, only slower.
INLINE_COPIES_READ_FOR = "0.68.1"


class _CopyOfFreshIR:
    """inline_closurecall's ``copy`` module, whose deepcopy hands an IR block back uncopied
    inside ``fresh()`` (inline_ir's copy_ir is that module's one deepcopy)."""

    def __init__(self):
        self._local = threading.local()

    def __getattr__(self, name):
        return getattr(copy, name)

    @contextlib.contextmanager
    def fresh(self):
        previous = getattr(self._local, "fresh", False)
        self._local.fresh = True
        try:
            yield
        finally:
            self._local.fresh = previous

    def deepcopy(self, x, memo=None):
        if memo is None and isinstance(x, ir.Block) and getattr(self._local, "fresh", False):
            return x
        return copy.deepcopy(x, memo)


def _inline_function(self, caller_ir, block, i, function, arg_typs=None):
    """numba's InlineWorker.inline_function (the same three steps), its callee IR, built here
    for this call site alone, spliced in uncopied."""
    callee_ir = self.run_untyped_passes(function)
    freevars = function.__code__.co_freevars
    with _COPY_OF_FRESH_IR.fresh():
        return self.inline_ir(caller_ir, block, i, callee_ir, freevars, arg_typs=arg_typs)


_COPY_OF_FRESH_IR = _CopyOfFreshIR()
if numba.__version__ == INLINE_COPIES_READ_FOR:
    inline_closurecall.copy = _COPY_OF_FRESH_IR
    inline_closurecall.InlineWorker.inline_function = _inline_function


def compile_lock_path(dispatcher, sig):
    """The lock file under which ``call`` compiles ``dispatcher`` for the argument types
    ``sig``, named by the kernel, its closure constants and sig; None without an on-disk
    cache (nothing to share then)."""
    cache = numba.config.CACHE_DIR
    if not cache or not os.path.isdir(cache):
        return None
    fn = dispatcher.py_func
    constants = [c.cell_contents for c in fn.__closure__ or ()]
    name = hashlib.sha1(repr((fn.__module__, fn.__qualname__, constants, sig)).encode())
    return os.path.join(cache, f"compile-{name.hexdigest()[:16]}.lock")


def call(dispatcher, *args):
    """``dispatcher(*args)``, its machine code for these argument types compiled by one process
    at a time.

    numba does not coordinate processes: two of them (pytest-xdist's or joblib's workers, a
    Hydra launcher's jobs) that need one kernel at once would each compile it, tens of seconds
    of work done twice. Here a process compiles under an exclusive lock (compile_lock_path); a
    second one waits, then loads the first's machine code from numba's on-disk cache. Only the
    compile holds the lock, never the run.
    """
    sig = tuple(numba.typeof(a) for a in args)
    path = None if sig in dispatcher.overloads else compile_lock_path(dispatcher, sig)
    if path is not None:
        try:
            handle = open(path, "a")
        except OSError:
            pass  # a read-only cache: numba compiles in memory, unlocked
        else:
            with handle:
                fcntl.flock(handle, fcntl.LOCK_EX)
                dispatcher.compile(sig)  # loads from the cache if another process saved it
    return dispatcher(*args)


def first_call_shared(dispatcher):
    """``dispatcher`` for a Python loop that calls it many times: the first call goes through
    ``call`` (compiled by one process at a time), the others straight to numba, sparing the
    loop ``call``'s typing of every argument at every step."""
    first = True

    def run(*args):
        nonlocal first
        if first:
            first = False
            return call(dispatcher, *args)
        return dispatcher(*args)

    return run


kernel = functools.partial(njit, cache=True, error_model="numpy")
# Small kernels called in the inner loop are inlined into it at numba's IR level.
inline_kernel = functools.partial(njit, cache=True, error_model="numpy", inline="always")


class StateType(types.StructRef):
    """Base of the StructRef types: fields typed by value, never as literals."""

    def preprocess_fields(self, fields):
        return tuple((name, types.unliteral(typ)) for name, typ in fields)


class State(structref.StructRefProxy):
    """Python face of a StructRef: built from keyword arguments, fields read as attributes.

    The proxy keeps the numpy arrays it was built from; the StructRef holds the same buffers,
    so what a kernel writes is seen here without a copy (and without a jitted getter).
    """

    FIELDS: tuple = ()
    DEFAULTS: dict = {}  # values of the fields a caller may leave out

    def __new__(cls, **fields):
        fields = {**cls.DEFAULTS, **fields}
        if set(fields) != set(cls.FIELDS):
            raise TypeError(f"{cls.__name__} takes exactly the fields {cls.FIELDS}")
        self = structref.StructRefProxy.__new__(cls, *(fields[f] for f in cls.FIELDS))
        self._python_fields = fields
        return self

    def __getattr__(self, name):
        fields = self.__dict__.get("_python_fields", {})
        if name in fields:
            return fields[name]
        raise AttributeError(f"{type(self).__name__} has no field {name!r}")


def define_state(proxy, typ):
    structref.define_proxy(proxy, typ, list(proxy.FIELDS))
    return proxy


__all__ = ["call", "first_call_shared", "kernel", "inline_kernel", "StateType", "State",
           "define_state", "np"]
