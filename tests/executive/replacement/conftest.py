"""Fixtures of the replacement tests: the dinner memory, a manager with a private trust table."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest

from executive.replacement import SymbolReplacementManager, TrustTable, default_registry
from knowledge.memory import RobotMemory
from knowledge.scenario import load_scenario


@pytest.fixture
def memory(memory_home: Path) -> Iterator[RobotMemory]:
    """The real robot memory with the dinner scenario's beliefs, in a fresh directory."""
    mem = RobotMemory.open(memory_home, load_scenario("dinner"))
    yield mem
    mem.close()


@pytest.fixture
def manager(memory: RobotMemory) -> SymbolReplacementManager:
    """A manager with the shipped strategies and the trust table of the test's memory home."""
    return SymbolReplacementManager(
        default_registry(entry_points=False), trust=TrustTable.in_home(memory.home)
    )


@pytest.fixture(scope="session")
def shared_memory(prior_store: Path, tmp_path_factory: pytest.TempPathFactory) -> Iterator[RobotMemory]:
    """One dinner memory for the whole session, for tests that only read it (do not modify)."""
    import shutil

    from knowledge.prior.paths import PRIOR_STORE_NAME

    home = tmp_path_factory.mktemp("replacement-shared")
    shutil.copy2(prior_store / PRIOR_STORE_NAME, home / PRIOR_STORE_NAME)
    mem = RobotMemory.open(home, load_scenario("dinner"))
    yield mem
    mem.close()
