"""Fixtures of the memory tests: the prior-knowledge ontology, built once per session."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest

from knowledge.prior import Ontology


@pytest.fixture(scope="session")
def ontology(prior_store: Path) -> Iterator[Ontology]:
    """The ontology built from bddl (``tests/conftest.py: prior_store``); do not modify it.

    Tests that add classes open their own copy (``memory_home``).
    """
    onto = Ontology.open(prior_store)
    yield onto
    onto.close()
