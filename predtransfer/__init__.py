"""predtransfer: knowledge transfer in RL by predicting actions' consequences.

Reference implementation of Chalmers et al., "Learning to Predict Consequences as a Method of
Knowledge Transfer in Reinforcement Learning", IEEE TNNLS 2018.
"""
import hashlib as _hashlib
import os as _os
import shutil as _shutil
import sys as _sys
import time as _time
from pathlib import Path as _Path

_PACKAGE = _Path(__file__).resolve().parent
# The Hydra configs: shipped inside the package when it is installed (pyproject.toml maps the
# checkout's top-level conf/ to predtransfer/conf), beside it in a checkout.
CONF_DIR = str(_PACKAGE / "conf" if (_PACKAGE / "conf" / "config.yaml").is_file()
               else _PACKAGE.parent / "conf")
# The studies (experiments/NAME.yaml): the config group ``experiment``, as files on Hydra's
# search path (conf/experiment is a link to the top-level experiments/; installed, the files
# themselves), so Hydra reads one only when it is chosen.
EXPERIMENTS_DIR = _Path(CONF_DIR) / "experiment"
# Compiled kernels older than this, of sources that no longer exist, are removed.
_STALE_CACHE_SECONDS = 7 * 24 * 3600


def source_key() -> str:
    """A hash of every Python source of the package and of the package's place: the name of
    its numba cache folder. numba keys a cached kernel by its source file's absolute path too,
    so a checkout elsewhere finds none of this one's kernels: with its own folder it also
    finds none of runner._warm_up's markers, and says that it compiles."""
    h = _hashlib.sha1(str(_PACKAGE).encode() + b"\0")
    for path in sorted(_PACKAGE.rglob("*.py")):
        h.update(str(path.relative_to(_PACKAGE)).encode() + b"\0" + path.read_bytes() + b"\0")
    return h.hexdigest()[:16]


def _numba_cache_dir() -> str:
    """numba's on-disk cache, one folder per version of the package's sources.

    numba keys a cached kernel by its own file only: a kernel that inlines a function from
    another file is not recompiled when only that file changes, and would run stale machine
    code. A folder per hash of all the sources cannot serve code compiled from other sources.
    The root must be writable for CI and joblib workers: PREDTRANSFER_NUMBA_CACHE_ROOT, else
    NUMBA_CACHE_DIR as the user set it, else .numba_cache beside the package; it is recorded in
    the environment so worker processes (which inherit it) use the very same folder.
    """
    root = (_os.environ.get("PREDTRANSFER_NUMBA_CACHE_ROOT") or _os.environ.get("NUMBA_CACHE_DIR")
            or str(_PACKAGE.parent / ".numba_cache"))
    _os.environ["PREDTRANSFER_NUMBA_CACHE_ROOT"] = root
    here = _Path(root) / f"src-{source_key()}"
    try:
        here.mkdir(parents=True, exist_ok=True)
        _os.utime(here)  # in use: not stale
        for other in _Path(root).glob("src-*"):
            if other != here and _time.time() - other.stat().st_mtime > _STALE_CACHE_SECONDS:
                _shutil.rmtree(other, ignore_errors=True)
    except OSError:
        pass  # a read-only root: numba then compiles in memory, which is slower, never wrong
    return str(here)


_os.environ["NUMBA_CACHE_DIR"] = _numba_cache_dir()
if "numba" in _sys.modules:  # imported before us: it has read its config already
    from numba.core import config as _numba_config
    _numba_config.CACHE_DIR = _os.environ["NUMBA_CACHE_DIR"]

__version__ = "0.1.0"
