"""Common-sense locations strategy: where things usually are, mined from bddl's activities.

The dissertation mined ``<object, location, score>`` from text corpora (Kaiser et al.,
2014) and queried it for the object's class and every ancestor of it. Our table is mined
once from the initial states of bddl's ~1,000 activity definitions
(:mod:`executive.replacement.common_sense_mining`) and shipped as ``data/common_sense_locations.json``.

For a class C, each class A in ``C``, its content (a can of corn holds corn) and every
ancestor, at taxonomy distance ``d``, gets the counts of A and all its descendants,
normalised over A's sightings; a scenario place P scores::

    score(P) = max over A of  0.5**d * (counts of A at locations that map onto P) / (all counts of A + 1)

Locations map onto the scenario by class (``countertop`` is a ``counter``; ``inside
electric_refrigerator`` is the fridge's shelf, reached from the fridge landmark).
"""

from __future__ import annotations

import logging
from collections import Counter
from collections.abc import Iterable
from pathlib import Path
from typing import Literal

from executive.replacement.classes import OntologyView, package_content
from executive.replacement.common_sense_mining import TABLE_PATH, read_table
from executive.replacement.context import ReplacementContext, SymbolQuery
from executive.replacement.places import places_for_class
from executive.replacement.proposals import Proposal, StrategyResult

__all__ = ["LEVEL_DISCOUNT", "CommonSenseLocationsStrategy"]

logger = logging.getLogger(__name__)

#: Factor per step up the taxonomy (a parent's evidence counts half).
LEVEL_DISCOUNT = 0.5
#: Added to a class's total count, so that one sighting is not certainty (1 of 1 scores 0.5).
SAMPLE_PRIOR = 1.0

_Loc = tuple[str, str]  # (relation, location class name)


class CommonSenseLocationsStrategy:
    """Location strategy over the mined (object, relation, location) counts.

    Args:
        confidence: prior confidence (below common places: mined, not experienced).
        table: the mined table file.
        min_score: places scoring below this are not proposed.
    """

    name = "common_sense_locations"
    kind: Literal["location"] = "location"

    def __init__(self, confidence: float = 0.6, table: Path = TABLE_PATH, min_score: float = 0.02) -> None:
        self.confidence = confidence
        self.table_path = table
        self.min_score = min_score
        self._raw: Counter[tuple[str, str, str]] | None = None
        self._index_for: int | None = None
        self._by_class: dict[str, Counter[_Loc]] = {}
        self._agg: dict[str, Counter[_Loc]] = {}

    def _index(self, ontology: OntologyView) -> dict[str, Counter[_Loc]]:
        """Counts by ontology class name (built once per ontology)."""
        if self._index_for == id(ontology):
            return self._by_class
        if self._raw is None:
            self._raw = read_table(self.table_path)
        by_synset: dict[str, str] = {}
        for cls in ontology.class_names():
            synset = ontology.synset(cls)
            if synset:
                by_synset.setdefault(synset, cls)

        def name(synset: str) -> str | None:
            return by_synset.get(synset)

        by_class: dict[str, Counter[_Loc]] = {}
        for (obj, rel, loc), n in self._raw.items():
            obj_name = name(obj)
            if obj_name is None:
                continue
            loc_name = name(loc) or loc  # unmapped places still count towards the total
            by_class.setdefault(obj_name, Counter())[(rel, loc_name)] += n
        self._by_class, self._agg, self._index_for = by_class, {}, id(ontology)
        return by_class

    def _aggregate(self, ontology: OntologyView, cls: str) -> Counter[_Loc]:
        if cls not in self._agg:
            index = self._index(ontology)
            total: Counter[_Loc] = Counter()
            for name in (cls, *ontology.descendants(cls)):
                total.update(index.get(name, Counter()))
            self._agg[cls] = total
        return self._agg[cls]

    @staticmethod
    def _levels(ontology: OntologyView, start: Iterable[str]) -> list[tuple[str, int]]:
        """The start classes at distance 0, then every ancestor at its distance (BFS over parents)."""
        seen: dict[str, int] = {}
        frontier = [c for c in dict.fromkeys(start) if ontology.has_class(c)]
        for c in frontier:
            seen[c] = 0
        depth = 0
        while frontier:
            depth += 1
            nxt: list[str] = []
            for c in frontier:
                for p in ontology.parents(c):
                    if p not in seen:
                        seen[p] = depth
                        nxt.append(p)
            frontier = nxt
        return list(seen.items())

    def propose(self, query: SymbolQuery, context: ReplacementContext) -> StrategyResult:
        ontology, navigation = context.ontology, context.navigation
        start = [c for c in (query.class_name, *query.classes) if c]
        for c in list(start):
            content = package_content(ontology, c)
            if content is not None:
                start.append(content)
        levels = self._levels(ontology, start)
        if not levels:
            return StrategyResult((), f"no known class for {query.symbol}")
        best: dict[str, tuple[float, str]] = {}
        zero: list[str] = []
        mapping: dict[str, list[str]] = {}
        for cls, depth in levels:
            counts = self._aggregate(ontology, cls)
            total = sum(counts.values())
            if total == 0:
                zero.append(cls)
                continue
            per_place: Counter[str] = Counter()
            detail: dict[str, tuple[str, str, int]] = {}
            for (rel, loc), n in counts.items():
                if loc not in mapping:
                    mapping[loc] = (
                        places_for_class(ontology, navigation, loc) if ontology.has_class(loc) else []
                    )
                for place in mapping[loc]:
                    per_place[place] += n
                    if place not in detail or detail[place][2] < n:
                        detail[place] = (rel, loc, n)
            for place, n in per_place.items():
                score = LEVEL_DISCOUNT**depth * n / (total + SAMPLE_PRIOR)
                if score < self.min_score or score <= best.get(place, (0.0, ""))[0]:
                    continue
                rel, loc, _ = detail[place]
                via = "" if depth == 0 else f" (ancestor of {query.class_name or query.symbol}, {depth} up)"
                best[place] = (
                    score,
                    f"{n} of {total} bddl starting states put a {cls}{via} at {place} (mostly {rel} {loc})",
                )
        zero_note = f"0 hits for {', '.join(zero[:6])}{' ...' if len(zero) > 6 else ''}" if zero else ""
        if not best:
            searched = ", ".join(c for c, _ in levels[:6])
            return StrategyResult((), zero_note or f"no mined location of {searched} maps onto this scenario")
        proposals = tuple(Proposal(p, round(min(s, 1.0), 4), self.name, why) for p, (s, why) in best.items())
        note = f"{len(proposals)} place(s) from {len(levels)} class(es) searched"
        if zero_note:
            note += f"; {zero_note}"
        return StrategyResult(proposals, note)
