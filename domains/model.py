"""The typed planning model generated from memory, before it becomes a UP ``Problem``.

Relevance pruning, existential binding, plan clean-up and explanations all work on this
plain model (sets of ground facts, operator schemas as syntax trees), which is cheap to
copy and restrict; :func:`domains.generate.to_up` turns it into a unified-planning
problem.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field, replace

from domains.goal.ast import Effect, Formula, TypedVar
from domains.providers.base import Fact, PredicateSignature
from domains.types import TypeSystem

__all__ = ["DomainModel", "Entity", "NameMap", "Operator"]


@dataclass(frozen=True)
class Entity:
    """A memory entity that became a PDDL constant.

    Attributes:
        name: the entity's name in memory.
        pddl: its PDDL constant name.
        class_name: its own ontology class.
        kind: "object", "agent", "hand", "location" or "door".
        existence: existence certainty [0, 1] (1 for agents, hands, locations, doors).
        hypothesis: proposed by a replacement strategy, never seen.
    """

    name: str
    pddl: str
    class_name: str
    kind: str
    existence: float = 1.0
    hypothesis: bool = False
    source: str = ""


@dataclass(frozen=True)
class Operator:
    """A planning operator from the long-term memory, parsed."""

    name: str
    params: tuple[TypedVar, ...]
    precondition: Formula
    effects: tuple[Effect, ...]
    cost: float = 1.0
    statechart: str = ""


@dataclass(frozen=True)
class NameMap:
    """Two-way maps between memory names and PDDL names (constants, types, actions)."""

    entity_to_pddl: Mapping[str, str]
    pddl_to_entity: Mapping[str, str]
    type_to_pddl: Mapping[str, str] = field(default_factory=dict)
    action_to_pddl: Mapping[str, str] = field(default_factory=dict)

    def pddl(self, entity: str) -> str:
        return self.entity_to_pddl[entity]

    def entity(self, pddl: str) -> str:
        return self.pddl_to_entity[pddl]

    def pddl_type(self, class_name: str) -> str:
        return self.type_to_pddl.get(class_name, class_name)

    def operator_of_action(self, action: str) -> str:
        for op, name in self.action_to_pddl.items():
            if name == action:
                return op
        return action


@dataclass(frozen=True)
class DomainModel:
    """Everything a planning problem needs, in PDDL names.

    Attributes:
        entities: PDDL constant name -> entity.
        types: the type tree and class memberships (keys are PDDL constant names).
        predicates: predicate name -> signature.
        operators: the operator schemas.
        init: ground facts true in the initial state (predicate first).
        goal: the goal formula (constants are PDDL names; may still hold ``at-least``).
        names: name maps to and from memory.
    """

    entities: Mapping[str, Entity]
    types: TypeSystem
    predicates: Mapping[str, PredicateSignature]
    operators: tuple[Operator, ...]
    init: frozenset[Fact]
    goal: Formula
    names: NameMap

    def with_goal(self, goal: Formula) -> DomainModel:
        return replace(self, goal=goal)

    def constants_of(self, type_name: str) -> list[str]:
        """Constants that belong to class ``type_name`` (ontology membership)."""
        return self.types.members(type_name)

    def restrict(self, keep: Iterable[str]) -> DomainModel:
        """The model over the constants in ``keep`` only (facts about others dropped)."""
        kept = set(keep) & set(self.entities)
        entities = {k: v for k, v in self.entities.items() if k in kept}
        init = frozenset(f for f in self.init if all(a in kept for a in f[1:]))
        types = TypeSystem(
            self.types.parent,
            {k: v for k, v in self.types.classes.items() if k in kept},
            {k: v for k, v in self.types.leaf.items() if k in kept},
            self.types.guarded,
        )
        return replace(self, entities=entities, init=init, types=types)

    def hypotheses(self) -> dict[str, float]:
        """Hypothesis constants -> their existence certainty."""
        return {k: e.existence for k, e in self.entities.items() if e.hypothesis}
