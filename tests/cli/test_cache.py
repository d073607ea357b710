"""numba's cache cannot serve stale code: its folder is keyed by a hash of the sources.

numba keys a cached kernel by its own file only, so a kernel that inlines a function from
another file would keep its old machine code after only that file is edited. The test edits
such a function in a copy of the package and requires the kernel's answer to follow the edit.
"""
import os
import shutil
import subprocess
import sys
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[2] / "predtransfer"


# One real transition into the goal, then one prioritized sweep from the state it left:
# Q[s, a] = r + gamma * V(goal), V(goal) from q_learning.state_value (inlined into the sweep,
# which lives in model_based.py), and whether the sweep came from numba's cache.
SCRIPT = """
import numpy as np
from predtransfer.core import algorithm
from predtransfer.envs.grid import env as grid
from predtransfer.learners import model_based as mb
env = grid.compile_grid(grid.parse_map("####\\n#SG#\\n####\\n", "tiny"),
                        dict(open=-0.01, wall=-0.1, lava=-1.0, goal=10.0), "absorbing")
ek = algorithm.new_env_knowledge(12, 4, 0.0, algorithm.MODEL_BASED)
s, goal = 5, 6
mb.model_add(ek, s, 3, goal, 10.0, False)
mb.prioritized_sweep(env, ek, s, 0.5, 200, 1e-5, 0)
print(ek.Q[s, 3], sum(mb.prioritized_sweep.stats.cache_hits.values()))
"""


def _run(root, cache):
    env = {**os.environ, "PYTHONPATH": str(root), "PREDTRANSFER_NUMBA_CACHE_ROOT": str(cache)}
    env.pop("NUMBA_CACHE_DIR", None)
    out = subprocess.run([sys.executable, "-c", SCRIPT], cwd=root, env=env, check=True,
                         capture_output=True, text=True).stdout.split()
    return float(out[0]), int(out[1])


def test_editing_an_inlined_function_in_another_file_recompiles(tmp_path):
    root, cache = tmp_path / "copy", tmp_path / "cache"
    shutil.copytree(PACKAGE, root / "predtransfer",
                    ignore=shutil.ignore_patterns("__pycache__"))
    assert _run(root, cache) == (10.0, 0)          # r + 0.5 * 0: compiled
    assert _run(root, cache) == (10.0, 1)          # the same sources: loaded from the cache
    q_learning = root / "predtransfer" / "learners" / "q_learning.py"
    text = q_learning.read_text()
    old = "    if terminal[s]:\n        return 0.0\n"
    assert text.count(old) == 1
    q_learning.write_text(text.replace(old, "    if terminal[s]:\n        return 4.0\n"))
    assert _run(root, cache) == (12.0, 0)          # r + 0.5 * 4: the edit is compiled in
    assert len(list(cache.glob("src-*"))) == 2
