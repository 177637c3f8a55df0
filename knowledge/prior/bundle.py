"""The prior knowledge as one value: ontology, object models and navigation graph.

Working memory, the planning domain and the skills take a :class:`PriorKnowledge`
instead of three loose arguments; :meth:`PriorKnowledge.load` wires the object models'
ancestor fallback and the class checks to the ontology.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from knowledge.prior.navigation import NavigationGraph
from knowledge.prior.object_models import DEFAULT_OBJECT_MODELS, ObjectModelLibrary
from knowledge.prior.ontology import Ontology

__all__ = ["PriorKnowledge"]


@dataclass
class PriorKnowledge:
    """Hand-made knowledge the robot starts with (dissertation §2.4.1)."""

    ontology: Ontology
    object_models: ObjectModelLibrary
    navigation: NavigationGraph

    @classmethod
    def load(
        cls,
        store_dir: Path | str,
        navigation: NavigationGraph | None = None,
        object_models: Path | str = DEFAULT_OBJECT_MODELS,
    ) -> PriorKnowledge:
        """Open the ontology in ``store_dir`` and load the object models against it.

        ``navigation`` comes from the scenario; an empty graph (checking location classes
        against the ontology) is used when it is not given.
        """
        ontology = Ontology.open(Path(store_dir))
        models = ObjectModelLibrary.load(object_models, ontology.ancestors, ontology.check_class)
        return cls(
            ontology, models, navigation if navigation is not None else NavigationGraph(ontology.check_class)
        )
