"""Human-feedback strategy: ask the person where the object is (the last resort).

The dissertation's fall-back (§6.3.2): generate a question, take the answer as a
location. Its prior confidence is the lowest, so the manager asks only when every other
location strategy has nothing left; the answer itself, once given, is trusted highly.
A free-text answer ("in the fridge") is mapped onto a scenario place.
"""

from __future__ import annotations

import logging
from typing import Literal

from executive.replacement.context import ReplacementContext, SymbolQuery
from executive.replacement.places import place_for_text
from executive.replacement.proposals import Proposal, StrategyResult
from executive.replacement.responder import Question
from knowledge.prior.naming import spoken

__all__ = ["HumanFeedbackStrategy"]

logger = logging.getLogger(__name__)


class HumanFeedbackStrategy:
    """Location strategy: one open question to the responder per call."""

    name = "human_feedback"
    kind: Literal["location"] = "location"
    #: Ordered after every strategy that does not ask (see ``StrategyRegistry.ordered``).
    asks_person = True

    def __init__(self, confidence: float = 0.2, answer_confidence: float = 0.95) -> None:
        self.confidence = confidence
        self.answer_confidence = answer_confidence

    def propose(self, query: SymbolQuery, context: ReplacementContext) -> StrategyResult:
        word = spoken(query.symbol)
        if query.refuted:
            where = ", ".join(sorted(spoken(r) for r in query.refuted))
            text = f"The {word} is not at {where}. Where is the {word}?"
        else:
            text = f"Where is the {word}?"
        answer = context.responder.where(Question("where", text, query.symbol))
        if answer is None or not answer.strip():
            return StrategyResult((), f"the person does not know where the {word} is")
        place = place_for_text(context.ontology, context.navigation, answer)
        if place is None:
            return StrategyResult((), f"the answer {answer!r} names no place of this scenario")
        explanation = f"the person said the {word} is at {answer!r}"
        return StrategyResult(
            (Proposal(place, self.answer_confidence, self.name, explanation),),
            f"the person answered {answer!r} ({place})",
        )
