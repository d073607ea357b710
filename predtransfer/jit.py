"""The one way kernels are compiled.

cache=True: compiled once per machine, not once per run or per worker (NUMBA_CACHE_DIR is set
in predtransfer/__init__.py). error_model="numpy": no Python ZeroDivisionError checks in the
loops (they cost the model-based learner about half its speed); every division in the kernels
has a denominator known to be positive.
"""
import functools

from numba import njit

kernel = functools.partial(njit, cache=True, error_model="numpy")
# Small kernels called in the inner loop are inlined into it at numba's IR level.
inline_kernel = functools.partial(njit, cache=True, error_model="numpy", inline="always")
