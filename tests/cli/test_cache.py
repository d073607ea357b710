"""numba's cache cannot serve stale code (its folder is keyed by a hash of the sources), and
processes share it: a kernel two of them need at once is compiled once.

numba keys a cached kernel by its own file only, so a kernel that inlines a function from
another file would keep its old machine code after only that file is edited. The test edits
such a function in a copy of the package and requires the kernel's answer to follow the edit.
"""
import fcntl
import os
import shutil
import subprocess
import sys
import time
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


# Two processes that need one kernel at once: a task kernel (seconds to compile, so without
# the lock the two compiles would overlap for certain). Each names the kernel's compile lock
# as jit.call looks it up and waits for a line on stdin (the test takes the lock meanwhile),
# then runs the task and prints how often the kernel was compiled (a cache miss) and loaded
# (a hit) in it.
LOCK_SCRIPT = """
import sys
from predtransfer import jit
from predtransfer.core import algorithm as alg
from predtransfer.envs.grid import env as grid
from tests.helpers import params
looked_up = jit.compile_lock_path


def announced(dispatcher, sig):
    path = looked_up(dispatcher, sig)
    print(path, flush=True)
    sys.stdin.readline()
    return path


jit.compile_lock_path = announced
env = grid.compile_grid(grid.parse_map("#####\\n#S.G#\\n#####\\n", "tiny"),
                        dict(open=-0.01, wall=-0.1, lava=-1.0, goal=10.0), "restart")
p = params("q_learning", "no_transfer")
ek = alg.new_env_knowledge(env.next_state.shape[0], 4, 10.0, p.learner)
alg.run_task(env, ek, alg.new_agent_knowledge(env.pair.size, 2, 10.0), p, 100, 1)
stats = alg.task_kernel(*alg.kernel_key(p)).stats
print(sum(stats.cache_misses.values()), sum(stats.cache_hits.values()))
"""


def test_two_processes_needing_one_kernel_compile_it_once(tmp_path):
    """The test holds the kernel's compile lock until both processes wait on it, then lets
    them go: one compiles (one miss), the other loads its machine code (one hit). Without the
    lock both would compile."""
    env = {**os.environ, "PREDTRANSFER_NUMBA_CACHE_ROOT": str(tmp_path)}
    env.pop("NUMBA_CACHE_DIR", None)
    procs = [subprocess.Popen([sys.executable, "-c", LOCK_SCRIPT], env=env, text=True,
                              stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                              cwd=PACKAGE.parent) for _ in range(2)]
    paths = {proc.stdout.readline().strip() for proc in procs}
    assert len(paths) == 1  # one kernel, one lock, inside the fresh cache
    (path,) = paths
    assert path.startswith(str(tmp_path))
    with open(path, "a") as handle:
        fcntl.flock(handle, fcntl.LOCK_EX)
        for proc in procs:
            proc.stdin.write("go\n")
            proc.stdin.flush()
        time.sleep(1.0)  # both are in jit.call, on the lock
        assert all(proc.poll() is None for proc in procs)
        fcntl.flock(handle, fcntl.LOCK_UN)
    counts = sorted(tuple(map(int, proc.communicate(timeout=300)[0].split())) for proc in procs)
    assert counts == [(0, 1), (1, 0)]
