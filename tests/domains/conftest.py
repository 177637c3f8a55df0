"""Fixtures of the domain tests: the dinner memory, with the corn and oil hypotheses when asked."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import pytest

from tests.domains.cases import add_hypotheses


@pytest.fixture
def hypothesis_memory(dinner_memory: Any) -> Iterator[Any]:
    """The dinner memory with corn and oil as hypotheses in the fridge."""
    add_hypotheses(dinner_memory)
    yield dinner_memory


@pytest.fixture
def dinner_inputs(dinner_memory: Any) -> Any:
    from domains.generate import inputs_from_memory

    return inputs_from_memory(dinner_memory)
