"""Fixtures shared by every test package: a prior-knowledge store built once per session."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest

os.environ.setdefault("MUJOCO_GL", "egl")


@pytest.fixture(scope="session")
def prior_store(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A memory directory whose ontology store has been built from the bddl taxonomy (once)."""
    from knowledge.prior import Ontology
    from knowledge.prior.paths import PRIOR_STORE_NAME

    home = tmp_path_factory.mktemp("prior-store")
    Ontology.open(home)
    assert (home / PRIOR_STORE_NAME).is_file()
    return home


@pytest.fixture
def memory_home(prior_store: Path, tmp_path: Path) -> Path:
    """A fresh memory directory (empty long-term memory) holding a copy of the built ontology."""
    from knowledge.prior.paths import PRIOR_STORE_NAME

    home = tmp_path / "memory"
    home.mkdir()
    shutil.copy2(prior_store / PRIOR_STORE_NAME, home / PRIOR_STORE_NAME)
    return home


@pytest.fixture
def dinner_memory(memory_home: Path):  # type: ignore[no-untyped-def]
    """The robot memory with the dinner scenario's beliefs, in a fresh memory directory."""
    from knowledge.memory import RobotMemory
    from knowledge.scenario import load_scenario

    memory = RobotMemory.open(memory_home, load_scenario("dinner"))
    yield memory
    memory.close()
