"""Who answers the manager's questions: a person, a script, or a fixed ``--yes``/``--no``.

Object replacements need the person's consent ("May I bring you the juice instead of the
soda?"), and the human-feedback strategy asks open questions ("Where is the corn?").
The manager only sees this Protocol, so ``taskexec session`` (a person typing), the
simulated human (answers from what the scenario says it believes) and tests (a script)
are interchangeable.
"""

from __future__ import annotations

import logging
from collections import deque
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any, Literal, Protocol, runtime_checkable

from executive.replacement.errors import ScriptExhausted

__all__ = ["Answer", "FixedResponder", "Question", "Responder", "ScriptedResponder"]

logger = logging.getLogger(__name__)

QuestionKind = Literal["confirm", "where"]
_UNKNOWN = {"", "unknown", "i don't know", "dont know", "don't know", "none", "null"}


@dataclass(frozen=True)
class Question:
    """A question to the person.

    Attributes:
        kind: ``"confirm"`` (yes/no on an object replacement) or ``"where"`` (open question).
        text: the sentence shown to the person.
        symbol: the goal word the question is about (``soda``, ``corn``).
        proposal: for ``confirm``, the proposed replacement (class or instance name).
    """

    kind: QuestionKind
    text: str
    symbol: str
    proposal: str | None = None


@dataclass(frozen=True)
class Answer:
    """A question with the answer it got (``None``: "I don't know"), for the run report."""

    question: Question
    answer: bool | str | None


@runtime_checkable
class Responder(Protocol):
    """Answers yes/no confirmations and open "where is it?" questions."""

    def confirm(self, question: Question) -> bool:
        """True when the person accepts the replacement in ``question``."""
        ...

    def where(self, question: Question) -> str | None:
        """The person's answer to "where is the X?" (free text or a location name), or None."""
        ...


class ScriptedResponder:
    """Answers from a script, in order; for tests and for reproducible runs.

    Args:
        confirmations: answers to the yes/no questions, used in order.
        locations: answers to "where is X?" by symbol (None: "I don't know"); symbols not
            listed are answered with None.
        strict: raise :class:`ScriptExhausted` when a confirmation is asked beyond the
            script (a test that expected fewer questions fails loudly); otherwise say no.
    """

    def __init__(
        self,
        confirmations: Iterable[bool] = (),
        locations: Mapping[str, str | None] | None = None,
        *,
        strict: bool = True,
    ) -> None:
        self._confirmations = deque(bool(c) for c in confirmations)
        self._locations = dict(locations or {})
        self._strict = strict
        self.asked: list[Question] = []

    def confirm(self, question: Question) -> bool:
        self.asked.append(question)
        if not self._confirmations:
            if self._strict:
                raise ScriptExhausted(question.text)
            return False
        return self._confirmations.popleft()

    def where(self, question: Question) -> str | None:
        self.asked.append(question)
        return self._locations.get(question.symbol)

    @property
    def remaining(self) -> int:
        """Confirmations not used yet."""
        return len(self._confirmations)


class FixedResponder:
    """The command line's ``--yes`` / ``--no``: every confirmation gets the same answer.

    Open questions are answered from ``locations`` (what the simulated human believes)
    or with "I don't know".
    """

    def __init__(self, yes: bool, locations: Mapping[str, str | None] | None = None) -> None:
        self.yes = yes
        self._locations = dict(locations or {})

    @classmethod
    def from_scenario(cls, scenario: Any, yes: bool) -> FixedResponder:
        """Answers as the scenario's simulated human believes (``agents[].knows``; may be wrong).

        A belief written as ``null``, ``unknown`` or ``"I don't know"`` answers "I don't know".
        """
        beliefs: dict[str, str | None] = {}
        for agent in getattr(getattr(scenario, "world", None), "agents", ()):
            if getattr(agent, "kind", None) != "human":
                continue
            for thing, place in dict(getattr(agent, "knows", {}) or {}).items():
                text = None if place is None else str(place)
                beliefs[str(thing)] = None if text is None or text.lower() in _UNKNOWN else text
        return cls(yes, beliefs)

    def confirm(self, question: Question) -> bool:
        logger.info("answering %r with %s (fixed)", question.text, "yes" if self.yes else "no")
        return self.yes

    def where(self, question: Question) -> str | None:
        return self._locations.get(question.symbol)
