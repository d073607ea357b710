"""The project's own promises about its files: comments point nowhere outside it, and every
mutant of tests/mutants.yaml still applies."""
import importlib.util
import re
import subprocess
import sys
from pathlib import Path

import pytest
from importlinter.cli import lint_imports

from tests import mutation
from tests.helpers import ROOT


def test_comments_name_no_file_outside_the_repository():
    """Docstrings and comments say the fact in place: no pointer to notes outside this
    repository (a .md that is not one of ours). The authors' C# files may be named: as the
    source of a value stated beside them (conf/variant/authors_code.yaml gives the commit)."""
    ours = {"README.md", "CLAIMS.md", "summary.md", "BENCH.md", "EXPERIMENTS.md",
            "CHANGELOG.md", "AUTHORS_CSHARP.md", *(p.name for p in (ROOT / "docs").glob("*.md")),
            *(f"{p.stem.upper()}.md" for p in (ROOT / "experiments").glob("*.yaml"))}  # reports
    for folder in ("predtransfer", "conf", "tests", "experiments", "benchmarks"):
        for path in (ROOT / folder).rglob("*"):
            if path.suffix not in (".py", ".yaml") or "__pycache__" in path.parts:
                continue
            for name in re.findall(r"[\w.-]+\.md\b", path.read_text()):
                assert name in ours, f"{path.relative_to(ROOT)} names {name}"


def test_every_source_path_named_exists():
    """A path into the source tree named in a docstring, comment or document (say
    ``tests/unit/test_gym.py``) is a file that exists: moving a module leaves no pointer at its
    old place. Placeholders (``conf/env/NAME.yaml``) and outputs under results/ are not paths."""
    named = re.compile(r"(?<![\w/.])((?:predtransfer|tests|benchmarks|docs|conf|experiments)"
                       r"/[\w/.-]*\w\.(?:py|yaml|md|txt))")
    files = [p for folder in ("predtransfer", "conf", "tests", "experiments", "benchmarks", "docs")
             for p in (ROOT / folder).rglob("*")
             if p.suffix in (".py", ".yaml", ".md") and "__pycache__" not in p.parts]
    files += [ROOT / "README.md", ROOT / "Makefile", ROOT / "pyproject.toml"]
    for path in files:
        for name in named.findall(path.read_text()):
            if "NAME" in name or (path.is_relative_to(ROOT / "tests") and
                                  name.startswith("experiments/")):  # a test's own study file
                continue
            assert (ROOT / name).exists(), f"{path.relative_to(ROOT)} names {name}"


def test_every_mutant_still_applies():
    """Each mutant of tests/mutants.yaml names text that occurs exactly once in its file, so a
    refactoring that moves code cannot quietly leave `make mutants` unable to start."""
    try:
        mutants = mutation.load()
    except SystemExit as e:  # load reports a stale mutant and exits
        pytest.fail(str(e))
    assert len({m["id"] for m in mutants}) == len(mutants)


def test_the_layers_keep_their_contracts():
    """pyproject.toml's import-linter contracts: each layer imports only those below it, the
    core nothing of running or judging, the analysis nothing of the studies, and no import
    circle anywhere in the package."""
    assert lint_imports(config_filename=str(ROOT / "pyproject.toml"), no_cache=True) == 0


def test_the_mutation_harness_copy_is_a_checkout_to_the_code(tmp_path):
    """The harness runs the tests in a copy of the project: the copy must look to the code as
    the checkout does (its results/ the guarded showcase), or the unmutated baseline fails
    on the guard's own test before the first mutant."""
    import subprocess
    import sys
    mutation.copy_project(tmp_path)
    probe = ("from predtransfer.run import store; "
             "print(store.CHECKOUT, store.is_showcase(store.CHECKOUT / 'results'))")
    out = subprocess.run([sys.executable, "-c", probe], cwd=tmp_path, capture_output=True,
                         text=True, env={"PYTHONPATH": str(tmp_path), "PATH": "/usr/bin:/bin"})
    assert out.stdout.split() == [str(tmp_path), "True"], out.stderr


def _pins(path) -> dict:
    """A lock file's pins, {normalised name: version}."""
    pins = {}
    for line in Path(path).read_text().splitlines():
        match = re.match(r"^([A-Za-z0-9._-]+)==(\S+)", line)
        if match:
            pins[re.sub(r"[-_.]+", "-", match.group(1)).lower()] = match.group(2)
    return pins


def test_the_locks_are_closed_and_agree():
    """Each lock is cut from the widest (requirements-ray.lock): the same version of every
    package in all three, and the narrower ones inside the wider."""
    runtime, test, everything = (_pins(ROOT / f) for f in (
        "requirements.lock", "requirements-test.lock", "requirements-ray.lock"))
    assert {"pip", "setuptools", "numpy", "numba"} <= set(runtime)
    assert {"pytest", "distributed", "hydra-optuna-sweeper"} <= set(test) - set(runtime)
    assert set(runtime) <= set(test) <= set(everything)
    for name, version in test.items():
        assert everything[name] == version, name


@pytest.mark.skipif(not (Path(sys.prefix) / ".installed-test").exists(),
                    reason="only in the venv `make test` builds")
def test_the_venv_holds_nothing_its_lock_does_not_pin():
    installed = subprocess.run([sys.executable, "-m", "pip", "freeze", "--all",
                                "--exclude-editable"], capture_output=True, text=True,
                               check=True).stdout
    pins = {**_pins(ROOT / "requirements-test.lock"), **(
        _pins(ROOT / "requirements-ray.lock") if importlib.util.find_spec("ray") else {})}
    got = {}
    for line in installed.splitlines():
        name, _, version = line.partition("==")
        got[re.sub(r"[-_.]+", "-", name).lower()] = version
    unpinned = {n: v for n, v in got.items() if pins.get(n) != v and n != "predtransfer"}
    assert not unpinned
