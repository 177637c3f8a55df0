"""Fixtures for the working-memory tests: a small class checker and a fresh memory."""

from __future__ import annotations

from collections.abc import Callable

import pytest

from knowledge.errors import UnknownClass
from knowledge.working import WorkingMemory

CLASSES = frozenset({"cup", "plate", "bowl", "bottle", "tray", "table", "hand_marker"})


def _check_class(name: str) -> str:
    if name in CLASSES:
        return name
    raise UnknownClass(name, CLASSES)


@pytest.fixture
def check_class() -> Callable[[str], str]:
    """Stands in for ``Ontology.check_class`` over a few kitchen classes."""
    return _check_class


@pytest.fixture
def memory() -> WorkingMemory:
    """An empty working memory with default configuration."""
    return WorkingMemory(_check_class)
