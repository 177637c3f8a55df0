"""A request as the verbs that execute one take it: its goal, affordance hints and source.

``run``, ``plan`` and ``session`` read requests the same way (an English sentence through
``executive.language``, or a goal given directly); the names live here so that those
verbs import this module and not each other.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

from executive.errors import UsageError

if TYPE_CHECKING:
    from knowledge.memory import RobotMemory

__all__ = ["Request", "understand"]


@dataclass(frozen=True)
class Request:
    """What to do: the goal text (person's words), affordance hints, and where it came from."""

    goal: str
    affordances: Mapping[str, Sequence[str]]
    source: str
    notes: tuple[str, ...] = ()


def understand(sentence: str, memory: RobotMemory) -> Request:
    """The goal and affordances of an English request (through ``executive.language``).

    Raises:
        NotUnderstood: the sentence is no request the grammar knows.
        UsageError: the sentence is a statement, a direct command or a question, not a goal.
    """
    from executive.language import Lexicon, parse_request

    req = parse_request(sentence, Lexicon.from_memory(memory))
    if req.goal is None:
        what = "a direct command; use taskexec do OPERATOR ARG..." if req.direct else f"a {req.intent.value}"
        raise UsageError(f"{sentence!r} is {what}, not a goal to reach")
    affordances: dict[str, list[str]] = {}
    for symbol, affordance in req.affordances:
        affordances.setdefault(symbol, []).append(affordance)
    return Request(req.goal, affordances, "sentence", tuple(req.notes))
