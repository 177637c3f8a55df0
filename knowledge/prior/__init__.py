"""Prior knowledge of the robot memory: ontology, object models, navigation graph.

The contract is ``docs/internals/memory-api.md``; class names the dinner scenario uses
are listed in ``knowledge/data/README.md``.
"""

from knowledge.prior.bundle import PriorKnowledge
from knowledge.prior.errors import NavigationError, ObjectModelError, PriorKnowledgeError, TaxonomyError
from knowledge.prior.naming import NAME_PATTERN, assign_names, mangle
from knowledge.prior.navigation import NavigationGraph, NavNode, Region
from knowledge.prior.object_models import (
    DEFAULT_OBJECT_MODELS,
    GraspDefinition,
    ObjectModel,
    ObjectModelLibrary,
    Shape,
    load_object_models,
)
from knowledge.prior.ontology import BASE_IRI, CAPABILITY_CLASSES, Ontology
from knowledge.prior.paths import default_home, prior_store_path

__all__ = [
    "BASE_IRI",
    "CAPABILITY_CLASSES",
    "DEFAULT_OBJECT_MODELS",
    "NAME_PATTERN",
    "GraspDefinition",
    "NavNode",
    "NavigationError",
    "NavigationGraph",
    "ObjectModel",
    "ObjectModelError",
    "ObjectModelLibrary",
    "Ontology",
    "PriorKnowledge",
    "PriorKnowledgeError",
    "Region",
    "Shape",
    "TaxonomyError",
    "assign_names",
    "default_home",
    "load_object_models",
    "mangle",
    "prior_store_path",
]
