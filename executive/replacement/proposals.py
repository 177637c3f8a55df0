"""What a replacement strategy answers: scored proposals, each with the reason behind it.

A proposal is a value, not an action: the manager decides which one to use (after
filtering out refuted places, classes with too few instances and what the person
declined), so strategies stay side-effect free and can be tested alone.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from executive.replacement.errors import InvalidProposal

__all__ = ["Proposal", "StrategyResult"]


@dataclass(frozen=True)
class Proposal:
    """One candidate replacement.

    Attributes:
        symbol: for object strategies, the class (or instance) to use instead of the goal's
            word; for location strategies, the name of a placement location of the scenario.
        confidence: how sure the strategy is, in [0, 1] (not yet weighted by trust).
        source: the registered name of the strategy that made it.
        explanation: one sentence for the person ("corn was seen in the fridge 3 times").
    """

    symbol: str
    confidence: float
    source: str
    explanation: str

    def __post_init__(self) -> None:
        if not isinstance(self.symbol, str) or not self.symbol:
            raise InvalidProposal(
                f"proposal from {self.source!r}: symbol must be a non-empty string, got {self.symbol!r}"
            )
        if (
            not isinstance(self.confidence, int | float)
            or not math.isfinite(self.confidence)
            or not (0.0 <= self.confidence <= 1.0)
        ):
            raise InvalidProposal(
                f"proposal {self.symbol!r} from {self.source!r}: "
                f"confidence {self.confidence!r} must be in [0, 1]"
            )
        if not isinstance(self.source, str) or not self.source:
            raise InvalidProposal(f"proposal {self.symbol!r}: source must name the strategy")


@dataclass(frozen=True)
class StrategyResult:
    """A strategy's answer for one symbol: proposals, best first, and a note saying why.

    ``note`` is required even when there are proposals: it is what the failure message and
    the report show ("common_sense: 0 hits for corn, vegetable, food").
    """

    proposals: tuple[Proposal, ...] = field(default=())
    note: str = ""

    def __post_init__(self) -> None:
        ordered = tuple(sorted(self.proposals, key=lambda p: -p.confidence))
        object.__setattr__(self, "proposals", ordered)
