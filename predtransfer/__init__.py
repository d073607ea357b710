"""predtransfer: knowledge transfer in RL by predicting actions' consequences.

Reference implementation of Chalmers et al., "Learning to Predict Consequences as a Method of
Knowledge Transfer in Reinforcement Learning", IEEE TNNLS 2018.
"""
import os as _os
from pathlib import Path as _Path

# numba's on-disk cache must live somewhere writable for CI and joblib workers (pitfalls.md);
# a folder in the checkout keeps it out of site-packages and per-project.
_os.environ.setdefault("NUMBA_CACHE_DIR", str(_Path(__file__).resolve().parent.parent / ".numba_cache"))

__version__ = "0.1.0"
