"""Errors of the prior knowledge: taxonomy sources, object-model files, the navigation graph.

Lookups of unknown names use the shared :class:`knowledge.errors.UnknownClass` and
:class:`knowledge.errors.UnknownEntity`; these subclasses cover the data files the prior
knowledge is built from, so that a bad file is reported with its path and field.
"""

from __future__ import annotations

from knowledge.errors import DuplicateInstance, InvalidPose, KnowledgeError, UnknownClass, UnknownEntity

__all__ = [
    "DuplicateInstance",
    "InvalidPose",
    "NavigationError",
    "ObjectModelError",
    "PriorKnowledgeError",
    "TaxonomyError",
    "UnknownClass",
    "UnknownEntity",
]


class PriorKnowledgeError(KnowledgeError):
    """Prior knowledge cannot be built or loaded from what it was given."""


class TaxonomyError(PriorKnowledgeError):
    """The taxonomy sources (bddl data, ``prior_taxonomy.yaml``) are inconsistent."""


class ObjectModelError(PriorKnowledgeError):
    """An object-model file breaks its format; the message names the file and the field."""

    def __init__(self, source: str, field: str, message: str) -> None:
        self.source = source
        self.field = field
        super().__init__(f"{source}: {field}: {message}")


class NavigationError(PriorKnowledgeError):
    """A navigation graph request that cannot be met: a bad node, edge or an unreachable goal."""
