"""Common-places strategy: where the robot itself has seen objects of this class before.

Long-term memory clusters past sightings into places (dissertation §6.3.2, after Kozlov
2013); a cluster's share of the sightings is its weight. Grounded in the robot's own
experience, this strategy has the highest prior confidence. A cluster's proposal
confidence is its weight shrunk by the number of sightings, ``w * n / (n + 1)``, so one
sighting is not certainty.
"""

from __future__ import annotations

import logging
from typing import Literal

from executive.replacement.context import ReplacementContext, SymbolQuery
from executive.replacement.places import place_at
from executive.replacement.proposals import Proposal, StrategyResult

__all__ = ["CommonPlacesStrategy"]

logger = logging.getLogger(__name__)


class CommonPlacesStrategy:
    """Location strategy over long-term memory's common places (classes and their subclasses)."""

    name = "common_places"
    kind: Literal["location"] = "location"

    def __init__(self, confidence: float = 0.9) -> None:
        self.confidence = confidence

    def propose(self, query: SymbolQuery, context: ReplacementContext) -> StrategyResult:
        classes = list(dict.fromkeys([c for c in (query.class_name, *query.classes) if c]))
        if context.longterm is None:
            return StrategyResult((), "no long-term memory to look in")
        if not classes:
            return StrategyResult((), f"no class for {query.symbol}")
        best: dict[str, Proposal] = {}
        outside = 0
        for cls in classes:
            if not context.ontology.has_class(cls):
                continue
            places = context.longterm.common_places(
                cls, context.navigation, descendants=context.ontology.descendants
            )
            for place in places:
                location = place.location or place_at(context.navigation, place.center)
                if location is None:
                    outside += place.count
                    continue
                conf = float(place.weight) * place.count / (place.count + 1)
                text = (
                    f"{cls} was seen at {location} {place.count} time(s) "
                    f"({place.weight:.0%} of its sightings)"
                )
                old = best.get(location)
                if old is None or conf > old.confidence:
                    best[location] = Proposal(location, round(min(conf, 1.0), 4), self.name, text)
        if not best:
            extra = f" ({outside} sighting(s) outside every placement)" if outside else ""
            return StrategyResult((), f"no cluster for class {', '.join(classes)}{extra}")
        note = f"{len(best)} common place(s) of {', '.join(classes)}: " + ", ".join(sorted(best))
        return StrategyResult(tuple(best.values()), note)
