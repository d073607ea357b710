"""``make mutants``: plant each mutant of tests/mutants.yaml in a copy of the project, one at a
time, with a fresh numba cache, and run the unit tests it names; report each mutant's fate and
the kill rate, and exit non-zero below MIN_KILL_RATE.

A mutant is killed when its tests fail (or run past TIMEOUT_S: a mutant that loops forever is
caught too). First the unmutated copy must pass every test the mutants name (else a kill
would mean nothing); it may use the checkout's numba cache, which is keyed by the sources.

    python tests/mutation.py [--jobs N] [--only ID ...]
"""
import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parent.parent
MUTANTS = Path(__file__).resolve().parent / "mutants.yaml"
COPIED = ("predtransfer", "conf", "experiments", "tests", "benchmarks", "results/reference",
          "pyproject.toml")
MIN_KILL_RATE = 0.95
TIMEOUT_S = 600


def load(path=MUTANTS) -> list:
    """The mutants, each checked to apply: its file exists and ``find`` occurs exactly once."""
    mutants = yaml.safe_load(path.read_text())
    seen = set()
    for m in mutants:
        where = f"{path.name}: mutant {m.get('id')!r}"
        missing = {"id", "file", "find", "replace", "tests"} - set(m)
        if missing:
            sys.exit(f"{where}: missing {', '.join(sorted(missing))}")
        if m["id"] in seen:
            sys.exit(f"{where}: id used twice")
        seen.add(m["id"])
        source = ROOT / m["file"]
        if not source.is_file():
            sys.exit(f"{where}: no file {m['file']}")
        count = source.read_text().count(m["find"])
        if count != 1:
            sys.exit(f"{where}: its text occurs {count} times in {m['file']} (must be once)")
    return mutants


def copy_project(dest: Path) -> None:
    """The checkout's files the tests read, and a .git marker: the copy is a checkout to the
    code under test (store.is_showcase guards its results/ as the checkout's; git_commit
    reads 'unknown' there), so a test of that guard passes unmutated as in the checkout."""
    (dest / ".git").write_text("")
    for name in COPIED:
        if (ROOT / name).is_file():
            shutil.copy2(ROOT / name, dest / name)
        else:
            shutil.copytree(ROOT / name, dest / name, ignore=shutil.ignore_patterns(
                "__pycache__", "*.pyc", ".numba_cache", "*.egg-info"))


def checkout_cache_root() -> Path:
    """The checkout's numba cache root (as predtransfer/__init__.py chooses it)."""
    return Path(os.environ.get("PREDTRANSFER_NUMBA_CACHE_ROOT")
                or os.environ.get("NUMBA_CACHE_DIR") or ROOT / ".numba_cache")


def run_tests(copy: Path, tests: list, cache_root: Path) -> tuple:
    """(passed, seconds, last lines of output) of pytest over ``tests`` in the copy."""
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    env.update(PYTHONPATH=str(copy), PREDTRANSFER_NUMBA_CACHE_ROOT=str(cache_root),
               PYTHONDONTWRITEBYTECODE="1")
    t0 = time.perf_counter()
    try:
        proc = subprocess.run([sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider",
                               *tests], cwd=copy, env=env, capture_output=True, text=True,
                              timeout=TIMEOUT_S)
    except subprocess.TimeoutExpired:
        return False, time.perf_counter() - t0, f"timed out after {TIMEOUT_S} s"
    tail = [ln for ln in proc.stdout.splitlines() if ln.startswith(("FAILED", "ERROR"))]
    tail = tail[:1] or proc.stdout.strip().splitlines()[-1:]
    return proc.returncode == 0, time.perf_counter() - t0, " ".join(tail)


def mutate(m: dict) -> tuple:
    """Run one mutant; returns (killed, seconds, what killed it)."""
    with tempfile.TemporaryDirectory(prefix=f"mutant-{m['id']}-") as tmp:
        copy = Path(tmp)
        copy_project(copy)
        path = copy / m["file"]
        path.write_text(path.read_text().replace(m["find"], m["replace"]))
        passed, seconds, why = run_tests(copy, m["tests"], copy / ".numba_cache")
        return not passed, seconds, why


def baseline(mutants: list) -> None:
    """The unmutated copy passes every test named (one pytest run per distinct selection)."""
    selections = []
    for m in mutants:
        if m["tests"] not in selections:
            selections.append(m["tests"])
    with tempfile.TemporaryDirectory(prefix="mutant-baseline-") as tmp:
        copy = Path(tmp)
        copy_project(copy)
        for tests in selections:  # the same sources: the checkout's cache is the right one
            passed, _, why = run_tests(copy, tests, checkout_cache_root())
            if not passed:
                sys.exit(f"baseline: the unmutated project fails {' '.join(tests)}: {why}")
    print(f"baseline: the unmutated project passes all {len(selections)} test selections",
          flush=True)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--only", nargs="*", help="mutant ids to run (default: all)")
    ap.add_argument("--no-baseline", action="store_true")
    args = ap.parse_args()
    mutants = load()
    if args.only:
        unknown = set(args.only) - {m["id"] for m in mutants}
        if unknown:
            sys.exit(f"unknown mutant ids: {', '.join(sorted(unknown))}")
        mutants = [m for m in mutants if m["id"] in args.only]
    live = [m for m in mutants if "equivalent" not in m]
    for m in mutants:
        if "equivalent" in m:
            print(f"  equivalent  {m['id']}: {m['equivalent']}")
    t0 = time.perf_counter()
    if not args.no_baseline:
        baseline(live)
    killed = 0
    with ThreadPoolExecutor(max_workers=max(args.jobs, 1)) as pool:
        futures = [(m, pool.submit(mutate, m)) for m in live]
        for k, (m, future) in enumerate(futures, start=1):
            dead, seconds, why = future.result()
            killed += dead
            fate = "killed  " if dead else "SURVIVED"
            print(f"[{k:>2}/{len(live)}] {fate} {m['id']} ({m['file']}, {seconds:.0f} s)"
                  + (f": {why}" if dead else ""), flush=True)
    rate = killed / len(live) if live else 1.0
    print(f"{len(live)} mutants in {time.perf_counter() - t0:.0f} s "
          f"({len(mutants) - len(live)} equivalent, not counted)")
    print(f"kill rate: {killed}/{len(live)} ({100 * rate:.0f}%)")
    return 0 if rate >= MIN_KILL_RATE else 1


if __name__ == "__main__":
    sys.exit(main())
