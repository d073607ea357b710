"""jit.py's inlining without copies: the same machine code as numba's own inliner, and right.

The kernels under test are built here, not taken from the package, so each test compiles its
own small tree of inlined functions (inner inlined twice into mid, mid twice into outer: a
callee IR spliced in uncopied must not leak into the next call site).
"""
import copy
import re
from pathlib import Path

import numba
import numpy as np
import pytest
from numba import njit
from numba.core import inline_closurecall

from predtransfer import jit

ROOT = Path(__file__).resolve().parents[2]


def inner(a, i, v):
    if v > a[i]:
        a[i] = v
    return a[i] * 2.0


def mid(a, n):
    s = 0.0
    for i in range(n):
        s += inner(a, i % a.shape[0], float(i))
        if s > 100.0:
            s -= inner(a, 0, s)
    return s


def outer(a, n):
    return mid(a, n) + mid(a, n // 2)


def _compiled_tree():
    """A fresh dispatcher of ``outer`` with inner and mid inlined (numba's IR level)."""
    inner_k = njit(inline="always")(inner)
    mid_k = njit(inline="always")(type(mid)(mid.__code__, {**mid.__globals__, "inner": inner_k}))
    return njit(type(outer)(outer.__code__, {**outer.__globals__, "mid": mid_k}))


def _llvm(dispatcher) -> str:
    """The LLVM IR of its one signature, without what differs between two compiles of one
    function in one process: the functions' numbers in mangled and inlined names
    (``outerB2v1B``, ``mid_v9_s``) and so the lengths of the string constants that hold those
    names (``[141 x i8]`` for a number of one digit, ``[142 x i8]`` for two), block numbers (a
    process-wide counter) and the padding of the comments after block labels."""
    text = next(iter(dispatcher.inspect_llvm().values()))
    text = re.sub(r"\[\d+ x i8\]", "[n x i8]", text)
    text = re.sub(r"B\dv\d+B", "BvB", text)
    text = re.sub(r"_v\d+_", "_v_", text)
    names = {}
    text = re.sub(r"\bB\d+\b", lambda m: names.setdefault(m.group(0), f"B{len(names)}"), text)
    return re.sub(r" +;", " ;", text)


def test_the_pinned_numba_inlines_without_copies():
    pinned = re.search(r"^numba==(\S+)$", (ROOT / "requirements.lock").read_text(), re.M)
    assert pinned.group(1) == jit.INLINE_COPIES_READ_FOR
    if numba.__version__ == jit.INLINE_COPIES_READ_FOR:
        assert inline_closurecall.copy is jit._COPY_OF_FRESH_IR
        assert inline_closurecall.InlineWorker.inline_function is jit._inline_function


@pytest.mark.skipif(numba.__version__ != jit.INLINE_COPIES_READ_FOR,
                    reason="numba is left alone: not the version jit.py was read against")
def test_inlining_without_copies_gives_numba_s_own_machine_code(monkeypatch):
    a = np.zeros(5)
    uncopied = _compiled_tree()
    result = uncopied(a, 50)
    expected_a = np.zeros(5)
    assert result == outer(expected_a, 50)  # the plain Python functions: the oracle
    assert np.array_equal(a, expected_a)
    monkeypatch.setattr(inline_closurecall, "copy", copy)  # numba's inliner as shipped
    copied = _compiled_tree()
    assert copied(np.zeros(5), 50) == result
    assert _llvm(uncopied) == _llvm(copied)


def test_deepcopy_outside_an_inline_still_copies():
    block = next(iter(numba.core.compiler.run_frontend(inner).blocks.values()))
    assert jit._COPY_OF_FRESH_IR.deepcopy(block) is not block
    with jit._COPY_OF_FRESH_IR.fresh():
        assert jit._COPY_OF_FRESH_IR.deepcopy(block) is block
        assert jit._COPY_OF_FRESH_IR.deepcopy(block, {}) is not block
    assert jit._COPY_OF_FRESH_IR.deepcopy(block) is not block
