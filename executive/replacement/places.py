"""Where a hypothesis can go: the scenario's locations with a region, and words that name them.

Strategies speak of location *classes* (bddl's ``electric_refrigerator``, ``countertop``)
or of free text ("in the fridge"); hypotheses need a placement region of the scenario,
since only a pose inside a region makes ``objectAt`` hold for the planner. This module
maps both onto nodes of the navigation graph. A landmark without a region (the fridge,
where the robot stands) stands for the regions reached from it (the fridge shelf).
"""

from __future__ import annotations

import itertools
import re
from collections.abc import Sequence
from typing import Protocol

from executive.replacement.classes import OntologyView
from knowledge.prior import NavNode

__all__ = ["NavigationView", "place_for_text", "places", "places_for_class"]


class NavigationView(Protocol):
    """What replacement needs from the navigation graph (``knowledge.prior.NavigationGraph`` fits)."""

    def nodes(self) -> tuple[NavNode, ...]: ...

    def node(self, name: str) -> NavNode: ...

    def has_node(self, name: str) -> bool: ...

    def placement_containing(self, point: Sequence[float]) -> NavNode | None: ...


def places(navigation: NavigationView) -> tuple[NavNode, ...]:
    """Nodes with a region an object can stand in, in graph order."""
    return tuple(n for n in navigation.nodes() if n.region is not None)


def place_at(navigation: NavigationView, point: Sequence[float]) -> str | None:
    """The most specific place whose region contains ``point``, or None."""
    node = navigation.placement_containing(point)
    return None if node is None else node.name


def _regions_of(navigation: NavigationView, node: NavNode) -> list[str]:
    if node.region is not None:
        return [node.name]
    return [
        n.name
        for n in places(navigation)
        if n.parent_location == node.name or (n.node_type == "placement" and n.landmark == node.name)
    ]


def places_for_class(ontology: OntologyView, navigation: NavigationView, location_class: str) -> list[str]:
    """Scenario places of class ``location_class`` or below it, else of its nearest superclass.

    The scenario's classes are coarser than bddl's, so a bddl place maps onto the
    scenario places whose class is its *nearest* ancestor among the scenario's classes
    (``countertop`` onto ``counter``, not also onto ``table`` above it;
    ``breakfast_table`` onto ``table``).
    """
    if not ontology.has_class(location_class):
        return []
    exact: list[str] = []
    loose: dict[int, list[str]] = {}
    ancestors = ontology.ancestors(location_class)
    for node in navigation.nodes():
        cls = node.location_class
        if not ontology.has_class(cls):
            continue
        if ontology.is_a(cls, location_class):
            exact.extend(_regions_of(navigation, node))
        elif cls in ancestors and not _generic(ontology, cls):
            loose.setdefault(ancestors.index(cls), []).extend(_regions_of(navigation, node))
    found = exact or (loose[min(loose)] if loose else [])
    return list(dict.fromkeys(found))


def _generic(ontology: OntologyView, cls: str) -> bool:
    """Classes too broad to stand for a specific bddl place (``location`` itself)."""
    return cls in {"location", "furniture", "object", "entity", "physical_entity"}


_WORD = re.compile(r"[a-z][a-z0-9_]*")
_STOP = {
    "the",
    "a",
    "an",
    "in",
    "on",
    "at",
    "it",
    "is",
    "its",
    "inside",
    "into",
    "of",
    "top",
    "think",
    "i",
    "maybe",
}


def place_for_text(ontology: OntologyView, navigation: NavigationView, text: str) -> str | None:
    """The place a free-text answer names ("in the fridge" -> ``fridge_shelf``), or None.

    Tries, in order: a node name in the text (also with spaces for underscores), then each
    word (and word pair) as a class word mapped with :func:`places_for_class`.
    """
    lowered = text.strip().lower()
    if not lowered:
        return None
    by_length: Sequence[NavNode] = sorted(navigation.nodes(), key=lambda n: -len(n.name))
    for node in by_length:
        spoken = node.name.replace("_", " ")
        if re.search(rf"\b{re.escape(node.name)}\b", lowered) or re.search(
            rf"\b{re.escape(spoken)}\b", lowered
        ):
            regions = _regions_of(navigation, node)
            if regions:
                return regions[0]
    words = [w for w in _WORD.findall(lowered) if w not in _STOP]
    phrases = [f"{a}_{b}" for a, b in itertools.pairwise(words)] + words
    for phrase in phrases:
        for cls in (phrase, *ontology.classes_for_word(phrase)):
            if ontology.has_class(cls):
                found = places_for_class(ontology, navigation, cls)
                if found:
                    return found[0]
    return None
