"""The memory as plain records, the form the RDF graph is written from and read into.

The vocabulary (:data:`MEM`, individuals under :data:`BASE`), the records of the three
memories and :func:`contents_from_parts`, which reads them from the memory's parts by
the field names of ``docs/internals/memory-api.md``.
"""

from __future__ import annotations

import logging
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol

from rdflib import Namespace, URIRef

from knowledge.errors import KnowledgeError
from knowledge.geometry import Pose, check_covariance
from knowledge.longterm.experiments import Experiment
from knowledge.longterm.observations import Observation
from knowledge.longterm.operators import OperatorSpec
from knowledge.working.instances import Relation

__all__ = [
    "BASE",
    "KINDS",
    "MEM",
    "WORKING",
    "AgentRecord",
    "LongTermLike",
    "MemoryContents",
    "MemoryLike",
    "ObjectRecord",
    "PriorClass",
    "RdfError",
    "WorkingRecords",
    "contents_from_parts",
    "prior_classes_of",
]

logger = logging.getLogger(__name__)


#: Vocabulary of taskexec's memory graph.
MEM = Namespace("https://taskexec.dev/memory#")


#: Prefix of individuals: ``BASE + "object/red_cup"``.
BASE = "https://taskexec.dev/memory/"


KINDS = ("class", "object", "agent", "relation", "observation", "operator", "experiment")


WORKING = URIRef(BASE + "working")


class RdfError(KnowledgeError):
    """Turtle that cannot be parsed or lacks what a memory export has, or a bad SPARQL query."""


@dataclass(frozen=True)
class PriorClass:
    """A class of the ontology: its name, direct parents and readable labels."""

    name: str
    parents: tuple[str, ...] = ()
    labels: tuple[str, ...] = ()


@dataclass(frozen=True)
class ObjectRecord:
    """An object instance, with the fields of the working memory's ``ObjectInstance``."""

    name: str
    class_name: str
    pose: Pose
    covariance: tuple[tuple[float, float, float], ...]
    existence: float
    motion_model: str
    attached_to: str | None
    priority: float
    last_seen: float | None
    hypothesis_source: str | None


@dataclass(frozen=True)
class AgentRecord:
    """An agent instance, with the fields of the working memory's ``AgentInstance``."""

    name: str
    kind: str
    pose: Pose
    hands: tuple[str, ...]
    joint_state: Mapping[str, float] = field(default_factory=dict)
    hand_poses: Mapping[str, Pose] = field(default_factory=dict)


@dataclass(frozen=True)
class WorkingRecords:
    """The working memory at one time; objects and agents sorted by name."""

    time: float
    objects: tuple[ObjectRecord, ...] = ()
    agents: tuple[AgentRecord, ...] = ()
    relations: tuple[Relation, ...] = ()


@dataclass(frozen=True)
class MemoryContents:
    """Everything an export holds, as plain records; what :func:`load_turtle` returns."""

    classes: tuple[PriorClass, ...] = ()
    working: WorkingRecords | None = None
    observations: tuple[Observation, ...] = ()
    operators: tuple[OperatorSpec, ...] = ()
    experiments: tuple[Experiment, ...] = ()


class LongTermLike(Protocol):
    def observations(self) -> Sequence[Observation]: ...
    def operators(self) -> Sequence[OperatorSpec]: ...
    def experiments(self) -> Sequence[Experiment]: ...


class MemoryLike(Protocol):
    """The memory facade as this module sees it (``knowledge.memory.RobotMemory``)."""

    prior: Any
    working: Any
    longterm: Any


def prior_classes_of(ontology: Any) -> tuple[PriorClass, ...]:
    """Every class of an ``Ontology`` (``class_names``, ``parents``, ``labels``), by name."""
    return tuple(
        PriorClass(name, tuple(sorted(ontology.parents(name))), tuple(sorted(ontology.labels(name))))
        for name in sorted(ontology.class_names())
    )


def _motion_name(value: Any) -> str:
    return str(getattr(value, "value", value))


def _object_record(o: Any) -> ObjectRecord:
    cov = check_covariance(o.covariance, f"covariance of {o.name}")
    return ObjectRecord(
        name=str(o.name),
        class_name=str(o.class_name),
        pose=Pose.make(o.pose.position, o.pose.orientation, what=f"pose of {o.name}"),
        covariance=tuple((float(r[0]), float(r[1]), float(r[2])) for r in cov),
        existence=float(o.existence),
        motion_model=_motion_name(o.motion_model),
        attached_to=None if o.attached_to is None else str(o.attached_to),
        priority=float(o.priority),
        last_seen=None if o.last_seen is None else float(o.last_seen),
        hypothesis_source=None if o.hypothesis_source is None else str(o.hypothesis_source),
    )


def _agent_record(a: Any) -> AgentRecord:
    return AgentRecord(
        name=str(a.name),
        kind=str(a.kind),
        pose=Pose.make(a.pose.position, a.pose.orientation, what=f"pose of {a.name}"),
        hands=tuple(str(h) for h in a.hands),
        joint_state={str(k): float(v) for k, v in dict(a.joint_state or {}).items()},
        hand_poses={
            str(h): Pose.make(p.position, p.orientation, what=f"pose of {h}")
            for h, p in dict(getattr(a, "hand_poses", None) or {}).items()
        },
    )


def _working_records(snapshot: Any) -> WorkingRecords:
    objects = sorted((_object_record(o) for o in snapshot.objects.values()), key=lambda r: r.name)
    agents = sorted((_agent_record(a) for a in snapshot.agents.values()), key=lambda r: r.name)
    relations = tuple(
        Relation(
            str(r.predicate),
            tuple(str(a) for a in r.args),
            bool(r.value),
            str(r.source),
            float(r.time),
            r.estimate,
            r.confidence,
        )
        for r in snapshot.relations
    )
    return WorkingRecords(float(snapshot.time), tuple(objects), tuple(agents), relations)


def contents_from_parts(
    prior_classes: Iterable[PriorClass | tuple[str, Iterable[str], Iterable[str]]] = (),
    working_snapshot: Any | None = None,
    longterm: LongTermLike | None = None,
) -> MemoryContents:
    """Collect the memory's parts into plain records.

    Args:
        prior_classes: ``PriorClass`` records or ``(name, parents, labels)`` triples.
        working_snapshot: a ``WorkingMemorySnapshot`` (``time``, ``objects``, ``agents``,
            ``relations``), or None to leave working memory out.
        longterm: a ``LongTermMemory`` (anything with ``observations()``, ``operators()``,
            ``experiments()``), or None.
    """
    classes = []
    for c in prior_classes:
        if isinstance(c, PriorClass):
            classes.append(PriorClass(c.name, tuple(sorted(c.parents)), tuple(sorted(c.labels))))
        else:
            name, parents, labels = c
            classes.append(PriorClass(str(name), tuple(sorted(parents)), tuple(sorted(labels))))
    classes.sort(key=lambda c: c.name)
    working = None if working_snapshot is None else _working_records(working_snapshot)
    if longterm is None:
        return MemoryContents(tuple(classes), working)
    return MemoryContents(
        tuple(classes),
        working,
        tuple(longterm.observations()),
        tuple(longterm.operators()),
        tuple(longterm.experiments()),
    )
