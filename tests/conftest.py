"""Fixtures shared by the tiers, and the tiers' markers: every test under tests/cli/ runs the
command line in a process of its own (``cli``); ``slow`` marks the tests of the regression tier
and those that take more than a few seconds on their own."""
from pathlib import Path

import pytest

from predtransfer.envs.grid import env as grid
from tests.helpers import REWARDS

TIERS = Path(__file__).resolve().parent


def pytest_collection_modifyitems(items):
    for item in items:
        tier = Path(item.fspath).resolve().relative_to(TIERS).parts[0]
        if tier == "cli":
            item.add_marker(pytest.mark.cli)
        if tier == "regression":
            item.add_marker(pytest.mark.slow)


@pytest.fixture(scope="session")
def test1():
    return grid.compile_grid(grid.load_map("test1"), REWARDS)


@pytest.fixture(scope="session")
def train_env():
    return grid.compile_grid(grid.load_map("train"), REWARDS)
