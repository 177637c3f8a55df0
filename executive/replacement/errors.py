"""Exceptions of the symbol replacement manager and its strategies.

``ReplacementFailed`` is an expected end of a request (nothing fits, the person said no,
every place was refuted), so its message is written for the person: it lists every
strategy that was asked and what each one answered. The monitor copies that text into the
report's ``failure_reason``.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from executive.errors import ExecutiveError
from knowledge.errors import InternalError, close_matches

__all__ = [
    "ActivityFileError",
    "CommonSenseTableError",
    "DuplicateStrategy",
    "InvalidProposal",
    "InvalidStrategy",
    "InvalidTrustWeight",
    "ReplacementError",
    "ReplacementFailed",
    "ScriptExhausted",
    "StrategyOutcome",
    "TooManyUnseen",
    "TrustFileError",
    "UnknownHypothesis",
    "UnknownStrategy",
    "UnknownSymbol",
]


def _hint(name: str, known: Iterable[str]) -> str:
    matches = close_matches(name, known)
    return f"; did you mean {', '.join(repr(m) for m in matches)}?" if matches else ""


class ReplacementError(ExecutiveError):
    """The replacement manager was given something it cannot work with."""


class UnknownStrategy(ReplacementError):
    """A strategy name that the registry does not hold."""

    def __init__(self, name: str, known: Iterable[str]) -> None:
        self.name = name
        known = sorted(known)
        super().__init__(
            f"unknown replacement strategy {name!r}{_hint(name, known)}; "
            f"registered: {', '.join(known) or 'none'}"
        )


class DuplicateStrategy(ReplacementError):
    """A second strategy registered under a name already taken."""

    def __init__(self, name: str) -> None:
        self.name = name
        super().__init__(
            f"a replacement strategy named {name!r} is already registered; "
            "unregister it first or pick another name"
        )


class InvalidStrategy(ReplacementError):
    """An object offered as a strategy that lacks the declared attributes or has bad values."""


class InvalidProposal(ReplacementError):
    """A proposal with an empty symbol or a confidence outside [0, 1]."""


class UnknownSymbol(ReplacementError):
    """A goal names something that is no entity in memory, no class and no known word."""

    def __init__(self, name: str, known: Iterable[str]) -> None:
        self.name = name
        super().__init__(
            f"{name!r} in the goal is neither an entity in memory nor an object class{_hint(name, known)}; "
            "name an instance, a location or a class the ontology holds"
        )


class UnknownHypothesis(ReplacementError):
    """``refute``/``confirm`` named an instance that is not a live hypothesis of this manager."""

    def __init__(self, name: str, known: Iterable[str]) -> None:
        self.name = name
        known = sorted(known)
        super().__init__(
            f"{name!r} is not a location hypothesis made by the replacement manager{_hint(name, known)}; "
            f"live hypotheses: {', '.join(known) or 'none'}"
        )


class ScriptExhausted(ReplacementError):
    """A scripted responder was asked more questions than it has answers for."""

    def __init__(self, question: str) -> None:
        self.question = question
        super().__init__(f"the scripted responder has no answer left for the question {question!r}")


class CommonSenseTableError(ReplacementError):
    """The mined common-sense location table is missing or malformed."""


class TrustFileError(ReplacementError):
    """The persistent trust table cannot be read (not JSON, or the wrong shape)."""


class InvalidTrustWeight(ReplacementError, InternalError, ValueError):
    """A trust table made with a prior weight (``pseudo_count``) that is not positive (a bug
    of the code making it: no setting reaches it)."""


class ActivityFileError(ReplacementError, ValueError):
    """A bddl activity file whose parentheses do not balance; mining skips the file and
    names it in a warning (a ValueError, as the reading errors it is caught with)."""


@dataclass(frozen=True)
class StrategyOutcome:
    """What one strategy answered for one symbol, in words (practice 9: say why for every candidate).

    Attributes:
        strategy: the strategy's registered name.
        symbol: the goal symbol it was asked about.
        note: why it proposed what it did, or why nothing ("no cluster for class corn").
        proposed: symbols it proposed (before filtering).
        rejected: symbol -> why it was not used (refuted earlier, too few instances, declined).
    """

    strategy: str
    symbol: str
    note: str
    proposed: tuple[str, ...] = ()
    rejected: tuple[tuple[str, str], ...] = ()

    def text(self) -> str:
        """One line: ``strategy: note (rejected: x: why, ...)``."""
        parts = [f"{self.strategy}: {self.note}"]
        if self.rejected:
            parts.append("rejected " + ", ".join(f"{s} ({why})" for s, why in self.rejected))
        return "; ".join(parts)


class TooManyUnseen(ReplacementError):
    """A count in the goal beyond what memory holds by more than the robot will guess at."""

    def __init__(self, type_name: str, needed: int, known: int, most: int) -> None:
        self.type_name, self.needed, self.known = type_name, needed, known
        super().__init__(
            f"the goal needs {needed} of {type_name!r}; memory knows {known}, and the robot guesses "
            f"where unseen ones may be for at most {most} at a time"
        )


class ReplacementFailed(ReplacementError):
    """No strategy left a usable proposal for ``symbol``; ``outcomes`` lists every strategy asked."""

    def __init__(self, symbol: str, outcomes: Sequence[StrategyOutcome], *, needed: str = "") -> None:
        self.symbol = symbol
        self.outcomes = tuple(outcomes)
        what = f" ({needed})" if needed else ""
        tried = "; ".join(o.text() for o in self.outcomes) if self.outcomes else "no strategy is registered"
        super().__init__(f"found no replacement for {symbol!r}{what}. Tried: {tried}")

    @property
    def reason(self) -> str:
        """The message, for ``failure_reason`` in the run report."""
        return str(self)
