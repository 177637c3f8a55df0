"""The whole robot memory as RDF: Turtle export and import, and SPARQL queries.

People should be able to inspect what the robot believes and has learned with standard
tools (a Turtle file in any RDF browser, a SPARQL query from the command line), without
learning taskexec's Python API. This module maps the three memories to one RDF graph:

* prior knowledge: every class as an ``owl:Class`` with ``rdfs:subClassOf`` and ``rdfs:label``;
* working memory: object instances (typed with their class, so
  ``?o a/rdfs:subClassOf* cls:container`` finds every container), agents and relations;
* long-term memory: observations, operators with their counts, experiments.

Vocabulary terms live in :data:`MEM` (``https://taskexec.dev/memory#``); individuals are
``https://taskexec.dev/memory/<kind>/<name>``. Numbers are written as ``xsd:decimal`` from
Python's shortest round-trip representation, so that an export read back gives the same
floats bit for bit (rdflib's Turtle writer shortens ``xsd:double`` to six digits). Ordered
sequences (a pose's covariance, an operator's parameters, a relation's arguments) are RDF
lists; sets (a class's parents and labels) come back sorted.

The functions work on the parts of the memory (so each part can be tested alone) or on any
object with ``.prior``, ``.working`` and ``.longterm`` attributes (the ``RobotMemory`` facade).
Working-memory records are read by the field names of ``docs/internals/memory-api.md``.
"""

from __future__ import annotations

import logging
import math
import signal
import threading
from collections.abc import Iterable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Any, Protocol, cast
from urllib.parse import quote, unquote

import numpy as np
from rdflib import RDF, RDFS, XSD, BNode, Graph, Literal, Namespace, URIRef
from rdflib.collection import Collection
from rdflib.namespace import OWL
from rdflib.plugins.sparql import prepareQuery
from rdflib.plugins.sparql.parserutils import CompValue
from rdflib.term import Node

from knowledge.errors import KnowledgeError
from knowledge.geometry import Pose, check_covariance
from knowledge.longterm.experiments import Experiment
from knowledge.longterm.observations import Observation
from knowledge.longterm.operators import EffectSpec, OperatorSpec, Parameter
from knowledge.working.instances import Relation

__all__ = [
    "BASE",
    "MEM",
    "AgentRecord",
    "MemoryContents",
    "MemoryLike",
    "ObjectRecord",
    "PriorClass",
    "RdfError",
    "WorkingRecords",
    "contents_from_parts",
    "export_turtle",
    "graph_from_contents",
    "graph_from_memory",
    "graph_of",
    "import_turtle",
    "load_turtle",
    "prior_classes_of",
    "query",
]

logger = logging.getLogger(__name__)

#: Vocabulary of taskexec's memory graph.
MEM = Namespace("https://taskexec.dev/memory#")
#: Prefix of individuals: ``BASE + "object/red_cup"``.
BASE = "https://taskexec.dev/memory/"

_KINDS = ("class", "object", "agent", "relation", "observation", "operator", "experiment")
_WORKING = URIRef(BASE + "working")


class RdfError(KnowledgeError):
    """Turtle that cannot be parsed or lacks what a memory export has, or a bad SPARQL query."""


# --- plain records of the memory's contents ------------------------------------------------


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


class _LongTermLike(Protocol):
    def observations(self) -> Sequence[Observation]: ...
    def operators(self) -> Sequence[OperatorSpec]: ...
    def experiments(self) -> Sequence[Experiment]: ...


class MemoryLike(Protocol):
    """The memory facade as this module sees it (``knowledge.memory.RobotMemory``)."""

    prior: Any
    working: Any
    longterm: Any


# --- reading the live memory -----------------------------------------------------------------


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
    longterm: _LongTermLike | None = None,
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


# --- writing the graph -----------------------------------------------------------------------


def _iri(kind: str, name: str | int) -> URIRef:
    return URIRef(f"{BASE}{kind}/{quote(str(name), safe='')}")


def _num(value: float) -> Literal:
    x = float(value)
    if not math.isfinite(x):
        raise RdfError(f"cannot write the non-finite number {x!r} to RDF")
    return Literal(repr(x), datatype=XSD.decimal)


def _list(g: Graph, items: Iterable[Node]) -> Node:
    values = list(items)
    if not values:
        return RDF.nil
    head = BNode()
    Collection(g, head, values)
    return head


def _add_pose(g: Graph, s: URIRef | BNode, pose: Pose) -> None:
    for p, v in zip((MEM.x, MEM.y, MEM.z), pose.position, strict=True):
        g.add((s, p, _num(v)))
    for p, v in zip((MEM.qw, MEM.qx, MEM.qy, MEM.qz), pose.orientation, strict=True):
        g.add((s, p, _num(v)))


def _add_optional(g: Graph, s: URIRef, p: URIRef, value: Any, number: bool = False) -> None:
    if value is not None:
        g.add((s, p, _num(value) if number else Literal(str(value))))


def graph_from_contents(contents: MemoryContents) -> Graph:
    """Build the RDF graph of ``contents`` (see the module docstring for the vocabulary)."""
    g = Graph()
    g.bind("mem", MEM)
    g.bind("owl", OWL)
    for kind in ("class", "object", "agent", "operator"):
        g.bind("cls" if kind == "class" else kind, Namespace(f"{BASE}{kind}/"))
    for c in contents.classes:
        s = _iri("class", c.name)
        g.add((s, RDF.type, OWL.Class))
        g.add((s, MEM.name, Literal(c.name)))
        for parent in c.parents:
            g.add((s, RDFS.subClassOf, _iri("class", parent)))
        for label in c.labels:
            g.add((s, RDFS.label, Literal(label)))
    if contents.working is not None:
        _add_working(g, contents.working)
    for i, obs in enumerate(contents.observations):
        s = _iri("observation", i)
        g.add((s, RDF.type, MEM.Observation))
        g.add((s, MEM["index"], Literal(i)))
        g.add((s, MEM.className, Literal(obs.class_name)))
        g.add((s, MEM.instance, Literal(obs.instance)))
        for p, v in zip((MEM.x, MEM.y, MEM.z), obs.position, strict=True):
            g.add((s, p, _num(v)))
        g.add((s, MEM.time, _num(obs.time)))
    for op in contents.operators:
        _add_operator(g, op)
    for i, e in enumerate(contents.experiments):
        s = _iri("experiment", i)
        g.add((s, RDF.type, MEM.Experiment))
        g.add((s, MEM["index"], Literal(i)))
        g.add((s, MEM.operator, _iri("operator", e.operator)))
        g.add((s, MEM.arguments, _list(g, (Literal(a) for a in e.arguments))))
        g.add((s, MEM.stateBefore, _list(g, (Literal(x) for x in e.state_before))))
        g.add((s, MEM.predicted, _list(g, (Literal(x) for x in e.predicted))))
        g.add((s, MEM.perceived, _list(g, (Literal(x) for x in e.perceived))))
        g.add((s, MEM.outcome, Literal(e.outcome)))
        g.add((s, MEM.time, _num(e.time)))
    return g


def _add_working(g: Graph, w: WorkingRecords) -> None:
    g.add((_WORKING, RDF.type, MEM.WorkingMemory))
    g.add((_WORKING, MEM.time, _num(w.time)))
    for o in w.objects:
        s = _iri("object", o.name)
        g.add((s, RDF.type, MEM.ObjectInstance))
        g.add((s, RDF.type, _iri("class", o.class_name)))
        g.add((s, MEM.name, Literal(o.name)))
        g.add((s, MEM.className, Literal(o.class_name)))
        _add_pose(g, s, o.pose)
        g.add((s, MEM.covariance, _list(g, (_num(v) for row in o.covariance for v in row))))
        g.add((s, MEM.covarianceTrace, _num(sum(o.covariance[i][i] for i in range(3)))))
        g.add((s, MEM.existence, _num(o.existence)))
        g.add((s, MEM.motionModel, Literal(o.motion_model)))
        g.add((s, MEM.priority, _num(o.priority)))
        _add_optional(g, s, MEM.attachedTo, o.attached_to)
        _add_optional(g, s, MEM.lastSeen, o.last_seen, number=True)
        _add_optional(g, s, MEM.hypothesisSource, o.hypothesis_source)
    for a in w.agents:
        s = _iri("agent", a.name)
        g.add((s, RDF.type, MEM.Agent))
        g.add((s, MEM.name, Literal(a.name)))
        g.add((s, MEM.kind, Literal(a.kind)))
        _add_pose(g, s, a.pose)
        g.add((s, MEM.hands, _list(g, (Literal(h) for h in a.hands))))
        for joint, value in sorted(a.joint_state.items()):
            j = BNode()
            g.add((s, MEM.joint, j))
            g.add((j, MEM.jointName, Literal(joint)))
            g.add((j, MEM.jointValue, _num(value)))
        for hand, hand_pose in sorted(a.hand_poses.items()):
            h = BNode()
            g.add((s, MEM.handPose, h))
            g.add((h, MEM.hand, Literal(hand)))
            _add_pose(g, h, hand_pose)
    for i, r in enumerate(w.relations):
        s = _iri("relation", i)
        g.add((s, RDF.type, MEM.Relation))
        g.add((s, MEM["index"], Literal(i)))
        g.add((s, MEM.predicate, Literal(r.predicate)))
        g.add((s, MEM.arguments, _list(g, (Literal(a) for a in r.args))))
        g.add((s, MEM.value, Literal(r.value)))
        g.add((s, MEM.source, Literal(r.source)))
        g.add((s, MEM.time, _num(r.time)))
        _add_optional(g, s, MEM.estimate, r.estimate, number=True)
        _add_optional(g, s, MEM.confidence, r.confidence, number=True)


def _add_operator(g: Graph, op: OperatorSpec) -> None:
    s = _iri("operator", op.name)
    g.add((s, RDF.type, MEM.Operator))
    g.add((s, MEM.name, Literal(op.name)))
    params = []
    for p in op.parameters:
        node = BNode()
        g.add((node, MEM.parameterName, Literal(p.name)))
        g.add((node, MEM.parameterType, Literal(p.type)))
        params.append(node)
    g.add((s, MEM.parameters, _list(g, params)))
    g.add((s, MEM.precondition, Literal(op.precondition)))
    effects = []
    for e in op.effects:
        node = BNode()
        g.add((node, MEM.expression, Literal(e.expression)))
        g.add((node, MEM.observable, Literal(e.observable)))
        effects.append(node)
    g.add((s, MEM.effects, _list(g, effects)))
    g.add((s, MEM.statechart, Literal(op.statechart)))
    inputs = []
    for param, key in op.inputs:
        node = BNode()
        g.add((node, MEM.parameterName, Literal(param)))
        g.add((node, MEM.chartInput, Literal(key)))
        inputs.append(node)
    g.add((s, MEM.chartInputs, _list(g, inputs)))
    g.add((s, MEM.trials, Literal(op.trials)))
    g.add((s, MEM.successes, Literal(op.successes)))
    g.add((s, MEM.cost, _num(op.cost)))


def graph_from_memory(
    prior_classes: Iterable[PriorClass | tuple[str, Iterable[str], Iterable[str]]] = (),
    working_snapshot: Any | None = None,
    longterm: _LongTermLike | None = None,
) -> Graph:
    """The RDF graph of the memory's parts (arguments as in :func:`contents_from_parts`)."""
    return graph_from_contents(contents_from_parts(prior_classes, working_snapshot, longterm))


def graph_of(memory: MemoryLike) -> Graph:
    """The RDF graph of a ``RobotMemory``: its ontology, a working-memory snapshot, its long-term store."""
    return graph_from_memory(
        prior_classes_of(memory.prior.ontology), memory.working.snapshot(), memory.longterm
    )


def export_turtle(source: MemoryLike | Graph | MemoryContents) -> str:
    """Turtle text of a ``RobotMemory``, of a graph built by this module, or of plain contents."""
    if isinstance(source, Graph):
        graph = source
    elif isinstance(source, MemoryContents):
        graph = graph_from_contents(source)
    else:
        graph = graph_of(source)
    return graph.serialize(format="turtle")


# --- reading the graph back ------------------------------------------------------------------


def _one(g: Graph, s: Node, p: URIRef, what: str) -> Node:
    values = list(g.objects(s, p))
    if len(values) != 1:
        raise RdfError(f"{s} needs exactly one {p.n3(g.namespace_manager)} ({what}), found {len(values)}")
    return values[0]


def _opt(g: Graph, s: Node, p: URIRef) -> Node | None:
    values = list(g.objects(s, p))
    if len(values) > 1:
        raise RdfError(f"{s} has {len(values)} values of {p.n3(g.namespace_manager)}; at most one allowed")
    return values[0] if values else None


def _opt_float(g: Graph, s: Node, p: URIRef, what: str) -> float | None:
    node = _opt(g, s, p)
    return None if node is None else _float(node, what)


def _float(node: Node, what: str) -> float:
    if not isinstance(node, Literal):
        raise RdfError(f"{what} must be a number literal, got {node}")
    try:
        value = float(str(node))
    except ValueError:
        raise RdfError(f"{what} must be a number, got {str(node)!r}") from None
    if not math.isfinite(value):
        raise RdfError(f"{what} must be finite, got {value!r}")
    return value


def _int(node: Node, what: str) -> int:
    try:
        return int(str(node))
    except ValueError:
        raise RdfError(f"{what} must be an integer, got {str(node)!r}") from None


def _bool(node: Node, what: str) -> bool:
    text = str(node).strip().lower()
    if text not in ("true", "false", "1", "0"):
        raise RdfError(f"{what} must be true or false, got {str(node)!r}")
    return text in ("true", "1")


def _str(g: Graph, s: Node, p: URIRef, what: str) -> str:
    return str(_one(g, s, p, what))


def _items(g: Graph, node: Node) -> list[Node]:
    if node == RDF.nil:
        return []
    return list(Collection(g, node))


def _subjects(g: Graph, rdf_type: URIRef) -> list[Node]:
    return list(g.subjects(RDF.type, rdf_type))


def _indexed(g: Graph, rdf_type: URIRef) -> list[Node]:
    return sorted(_subjects(g, rdf_type), key=lambda s: _int(_one(g, s, MEM["index"], "index"), f"{s} index"))


def _pose(g: Graph, s: Node) -> Pose:
    position = [_float(_one(g, s, p, "position"), f"{s} {p}") for p in (MEM.x, MEM.y, MEM.z)]
    orientation = [_float(_one(g, s, p, "orientation"), f"{s} {p}") for p in (MEM.qw, MEM.qx, MEM.qy, MEM.qz)]
    return Pose.make(position, orientation, what=str(s))


def _contents_from_graph(g: Graph) -> MemoryContents:
    classes = []
    for s in _subjects(g, OWL.Class):
        name = _str(g, s, MEM.name, "class name")
        parents = sorted(_last_segment(p) for p in g.objects(s, RDFS.subClassOf))
        labels = sorted(str(v) for v in g.objects(s, RDFS.label))
        classes.append(PriorClass(name, tuple(parents), tuple(labels)))
    classes.sort(key=lambda c: c.name)

    working = None
    if (_WORKING, RDF.type, MEM.WorkingMemory) in g:
        working = _working_from_graph(g)

    observations = tuple(
        Observation(
            _str(g, s, MEM.className, "class name"),
            _str(g, s, MEM.instance, "instance name"),
            (
                _float(_one(g, s, MEM.x, "x"), f"{s} x"),
                _float(_one(g, s, MEM.y, "y"), f"{s} y"),
                _float(_one(g, s, MEM.z, "z"), f"{s} z"),
            ),
            _float(_one(g, s, MEM.time, "time"), f"{s} time"),
        )
        for s in _indexed(g, MEM.Observation)
    )
    operators = tuple(
        sorted((_operator_from_graph(g, s) for s in _subjects(g, MEM.Operator)), key=lambda o: o.name)
    )
    experiments = []
    for s in _indexed(g, MEM.Experiment):
        op = _one(g, s, MEM.operator, "operator")
        experiments.append(
            Experiment(
                operator=_last_segment(op),
                arguments=tuple(str(a) for a in _items(g, _one(g, s, MEM.arguments, "arguments"))),
                state_before=tuple(str(a) for a in _items(g, _one(g, s, MEM.stateBefore, "state before"))),
                predicted=tuple(str(a) for a in _items(g, _one(g, s, MEM.predicted, "predicted state"))),
                perceived=tuple(str(a) for a in _items(g, _one(g, s, MEM.perceived, "perceived state"))),
                outcome=_str(g, s, MEM.outcome, "outcome"),
                time=_float(_one(g, s, MEM.time, "time"), f"{s} time"),
            )
        )
    return MemoryContents(tuple(classes), working, observations, operators, tuple(experiments))


def _last_segment(node: Node) -> str:
    return unquote(str(node).rsplit("/", 1)[-1])


def _working_from_graph(g: Graph) -> WorkingRecords:
    objects = []
    for s in _subjects(g, MEM.ObjectInstance):
        cov = [_float(v, f"{s} covariance") for v in _items(g, _one(g, s, MEM.covariance, "covariance"))]
        if len(cov) != 9:
            raise RdfError(f"{s} covariance needs 9 numbers (3x3, row by row), found {len(cov)}")
        last_seen = _opt(g, s, MEM.lastSeen)
        attached = _opt(g, s, MEM.attachedTo)
        source = _opt(g, s, MEM.hypothesisSource)
        objects.append(
            ObjectRecord(
                name=_str(g, s, MEM.name, "name"),
                class_name=_str(g, s, MEM.className, "class name"),
                pose=_pose(g, s),
                covariance=(
                    (cov[0], cov[1], cov[2]),
                    (cov[3], cov[4], cov[5]),
                    (cov[6], cov[7], cov[8]),
                ),
                existence=_float(_one(g, s, MEM.existence, "existence"), f"{s} existence"),
                motion_model=_str(g, s, MEM.motionModel, "motion model"),
                attached_to=None if attached is None else str(attached),
                priority=_float(_one(g, s, MEM.priority, "priority"), f"{s} priority"),
                last_seen=None if last_seen is None else _float(last_seen, f"{s} last seen"),
                hypothesis_source=None if source is None else str(source),
            )
        )
    agents = []
    for s in _subjects(g, MEM.Agent):
        joints = {
            _str(g, j, MEM.jointName, "joint name"): _float(
                _one(g, j, MEM.jointValue, "joint value"), f"{s} joint"
            )
            for j in g.objects(s, MEM.joint)
        }
        hand_poses = {_str(g, h, MEM.hand, "hand name"): _pose(g, h) for h in g.objects(s, MEM.handPose)}
        agents.append(
            AgentRecord(
                name=_str(g, s, MEM.name, "name"),
                kind=_str(g, s, MEM.kind, "kind"),
                pose=_pose(g, s),
                hands=tuple(str(h) for h in _items(g, _one(g, s, MEM.hands, "hands"))),
                joint_state=joints,
                hand_poses=hand_poses,
            )
        )
    relations = tuple(
        Relation(
            predicate=_str(g, s, MEM.predicate, "predicate"),
            args=tuple(str(a) for a in _items(g, _one(g, s, MEM.arguments, "arguments"))),
            value=_bool(_one(g, s, MEM.value, "value"), f"{s} value"),
            source=_str(g, s, MEM.source, "source"),
            time=_float(_one(g, s, MEM.time, "time"), f"{s} time"),
            estimate=_opt_float(g, s, MEM.estimate, f"{s} estimate"),
            confidence=_opt_float(g, s, MEM.confidence, f"{s} confidence"),
        )
        for s in _indexed(g, MEM.Relation)
    )
    return WorkingRecords(
        time=_float(_one(g, _WORKING, MEM.time, "working-memory time"), "working-memory time"),
        objects=tuple(sorted(objects, key=lambda o: o.name)),
        agents=tuple(sorted(agents, key=lambda a: a.name)),
        relations=relations,
    )


def _operator_from_graph(g: Graph, s: Node) -> OperatorSpec:
    params = tuple(
        Parameter(
            _str(g, p, MEM.parameterName, "parameter name"), _str(g, p, MEM.parameterType, "parameter type")
        )
        for p in _items(g, _one(g, s, MEM.parameters, "parameters"))
    )
    effects = tuple(
        EffectSpec(
            _str(g, e, MEM.expression, "effect"),
            _bool(_one(g, e, MEM.observable, "observable"), f"{s} effect"),
        )
        for e in _items(g, _one(g, s, MEM.effects, "effects"))
    )
    # an export from before chart inputs were kept has none: the operator passes no arguments
    mapped = _opt(g, s, MEM.chartInputs)
    inputs = tuple(
        (_str(g, i, MEM.parameterName, "mapped parameter"), _str(g, i, MEM.chartInput, "chart input"))
        for i in ([] if mapped is None else _items(g, mapped))
    )
    return OperatorSpec(
        name=_str(g, s, MEM.name, "operator name"),
        parameters=params,
        precondition=_str(g, s, MEM.precondition, "precondition"),
        effects=effects,
        statechart=_str(g, s, MEM.statechart, "statechart"),
        trials=_int(_one(g, s, MEM.trials, "trials"), f"{s} trials"),
        successes=_int(_one(g, s, MEM.successes, "successes"), f"{s} successes"),
        cost=_float(_one(g, s, MEM.cost, "cost"), f"{s} cost"),
        inputs=inputs,
    )


def load_turtle(text: str) -> MemoryContents:
    """Parse a Turtle export back into plain records.

    Raises:
        RdfError: the text is not Turtle, or a resource lacks a field an export writes.
        KnowledgeError: a record breaks its own rules (a pose with a non-unit quaternion,
            an operator with undeclared variables, ...).
    """
    g = Graph()
    try:
        g.parse(data=text, format="turtle")
    except Exception as exc:  # rdflib raises parser-specific exception classes
        raise RdfError(f"not valid Turtle: {exc}") from None
    return _contents_from_graph(g)


def import_turtle(text: str, memory: MemoryLike) -> MemoryContents:
    """Load a Turtle export into a memory's working and long-term parts.

    Prior knowledge is not written (the ontology is built from its sources). Order:

    1. checks that need no change: object and agent names not yet in working memory,
       object classes known to ``memory.prior.ontology`` (when it has ``check_class``);
    2. relations, in time order (the working memory's clock only moves forward; a relation
       older than the target's clock is told at the current time); their arguments need
       not exist;
    3. the clock is advanced to the export's time; agents (their hands may hold objects),
       then objects, holders before what they hold;
    4. observations, operators (with their counts) and experiments in one transaction.

    If a step after 1 fails, what was added is taken out again (a relation that existed
    before is told back with its old value and source), then the error propagates. Agents
    can only be taken out where the working memory has ``remove_agent``.

    Returns:
        What was imported.

    Raises:
        RdfError, KnowledgeError: bad text, a name already in working memory, an unknown
            class, a store error.
    """
    contents = load_turtle(text)
    working = memory.working
    existing = {o.name for o in working.objects()}
    before = {(r.predicate, tuple(r.args)): r for r in working.relations()}
    added_agents: list[str] = []
    added_objects: list[str] = []
    told: list[Relation] = []
    try:
        if contents.working is not None:
            w = contents.working
            _precheck(w, memory, existing)
            motion = _motion_factory()
            for r in sorted(w.relations, key=lambda r: r.time):
                working.tell(
                    r.predicate,
                    r.args,
                    r.value,
                    source=r.source,
                    time=max(r.time, working.time),
                    estimate=r.estimate,
                    confidence=r.confidence,
                )
                told.append(r)
            if working.time < w.time:
                working.advance(w.time)
            for a in w.agents:
                extra = {"hand_poses": dict(a.hand_poses)} if a.hand_poses else {}
                working.add_agent(a.name, a.kind, a.pose, a.hands, dict(a.joint_state), working.time, **extra)
                added_agents.append(a.name)
            for o in _holders_first(w.objects):
                working.add_object(
                    o.name,
                    o.class_name,
                    o.pose,
                    np.array(o.covariance, dtype=np.float64),
                    existence=o.existence,
                    motion_model=motion(o.motion_model),
                    attached_to=o.attached_to,
                    priority=o.priority,
                    time=working.time,
                    last_seen=o.last_seen,
                    hypothesis_source=o.hypothesis_source,
                )
                added_objects.append(o.name)
        memory.longterm.restore(contents.observations, contents.operators, contents.experiments)
    except BaseException:
        for name in reversed(added_objects):
            working.remove_object(name)
        remove_agent = getattr(working, "remove_agent", None)
        for name in reversed(added_agents):
            if remove_agent is not None:
                remove_agent(name)
            else:
                logger.warning("import failed; agent %s stays in working memory (no remove_agent)", name)
        for r in reversed(told):
            old = before.get((r.predicate, r.args))
            if old is None:
                working.retract(r.predicate, r.args)
            else:
                working.tell(
                    old.predicate,
                    old.args,
                    old.value,
                    source=old.source,
                    time=working.time,
                    estimate=old.estimate,
                    confidence=old.confidence,
                )
        raise
    return contents


def _precheck(w: WorkingRecords, memory: MemoryLike, existing: set[str]) -> None:
    """Reject, before anything changes, what the working memory would refuse half-way."""
    clash = sorted(existing & {o.name for o in w.objects})
    if clash:
        raise RdfError(f"cannot import: working memory already has objects {', '.join(clash)}")
    agents = {a.name for a in memory.working.agents()} if hasattr(memory.working, "agents") else set()
    clash = sorted(agents & {a.name for a in w.agents})
    if clash:
        raise RdfError(f"cannot import: working memory already has agents {', '.join(clash)}")
    check_class = getattr(getattr(memory.prior, "ontology", None), "check_class", None)
    if check_class is not None:
        for o in w.objects:
            check_class(o.class_name)


def _motion_factory() -> Any:
    try:
        from knowledge.working import MotionModel
    except ImportError:  # working memory not installed: pass the names through
        return lambda name: name
    return MotionModel


def _holders_first(objects: Sequence[ObjectRecord]) -> list[ObjectRecord]:
    by_name = {o.name: o for o in objects}
    done: set[str] = set()
    order: list[ObjectRecord] = []

    def visit(o: ObjectRecord, path: tuple[str, ...]) -> None:
        if o.name in done:
            return
        if o.name in path:
            raise RdfError(f"objects attached to each other in a cycle: {' -> '.join((*path, o.name))}")
        holder = by_name.get(o.attached_to or "")
        if holder is not None:
            visit(holder, (*path, o.name))
        done.add(o.name)
        order.append(o)

    for o in objects:
        visit(o, ())
    return order


# --- SPARQL ----------------------------------------------------------------------------------

_PREFIXES = {
    "mem": MEM,
    "rdf": RDF,
    "rdfs": RDFS,
    "owl": OWL,
    "xsd": XSD,
    **{("cls" if k == "class" else k): Namespace(f"{BASE}{k}/") for k in _KINDS},
}


#: limits of :func:`query` unless the caller gives others: a three-way cross join over the
#: memory graph ran without end, and a person's query must not hang the robot's tools
QUERY_SECONDS = 10.0
QUERY_ROWS = 10_000


def query(
    source: MemoryLike | Graph,
    sparql: str,
    *,
    timeout: float | None = QUERY_SECONDS,
    max_rows: int | None = QUERY_ROWS,
) -> list[dict[str, str]]:
    """Run a SPARQL query over the memory graph; each result row as ``{variable: text}``.

    The prefixes ``mem:``, ``cls:`` (classes), ``object:``, ``agent:``, ``operator:``,
    ``rdf:``, ``rdfs:``, ``owl:`` and ``xsd:`` are predefined. SELECT rows leave out
    unbound variables; ASK gives ``[{"ask": "true"|"false"}]``; CONSTRUCT and DESCRIBE
    give one row per triple (``subject``, ``predicate``, ``object``). The query reads the
    memory graph only: ``SERVICE`` (a query sent to another endpoint, or a file) is refused,
    and updates (``LOAD``, ``INSERT``, ...) do not parse as queries.

    Args:
        timeout: wall-clock limit [s] on evaluating it (None: none); enforced by a timer
            signal, so only in the main thread.
        max_rows: the most result rows (None: any number).

    Raises:
        RdfError: the query does not parse, uses SERVICE, runs past ``timeout``, has more
            than ``max_rows`` rows, or cannot be evaluated (the message quotes the reason).
    """
    graph = source if isinstance(source, Graph) else graph_of(source)
    try:
        prepared = prepareQuery(sparql, initNs=_PREFIXES)
    except Exception as exc:  # pyparsing's errors have no common base with rdflib's
        raise _query_error(exc, sparql) from None
    if _uses_service(prepared.algebra):
        raise RdfError("SPARQL SERVICE is refused: a query reads the robot's memory only")
    try:
        with _time_limit(timeout, sparql):
            return _rows(graph.query(prepared), max_rows)
    except RdfError:
        raise
    except Exception as exc:  # rdflib's evaluation errors have no common base
        raise _query_error(exc, sparql) from None


def _rows(result: Any, max_rows: int | None) -> list[dict[str, str]]:
    if result.type == "ASK":
        return [{"ask": "true" if result.askAnswer else "false"}]
    rows: list[dict[str, str]] = []
    names = [str(v) for v in result.vars or ()] if result.type == "SELECT" else []
    for row in result:
        if max_rows is not None and len(rows) >= max_rows:
            raise RdfError(f"the query has more than {max_rows} result rows; add a LIMIT")
        values = tuple(cast(Any, row))
        if result.type == "SELECT":
            rows.append({n: str(v) for n, v in zip(names, values, strict=True) if v is not None})
        else:
            s, p, o = values
            rows.append({"subject": str(s), "predicate": str(p), "object": str(o)})
    return rows


def _uses_service(node: Any) -> bool:
    if isinstance(node, CompValue):
        return node.name == "ServiceGraphPattern" or any(_uses_service(v) for v in node.values())
    if isinstance(node, (list, tuple)):
        return any(_uses_service(v) for v in node)
    return False


class _QueryTimeout(Exception):
    pass


@contextmanager
def _time_limit(seconds: float | None, sparql: str) -> Iterator[None]:
    """Raise RdfError when the block runs past ``seconds`` (main thread only: a timer signal)."""
    if seconds is None or threading.current_thread() is not threading.main_thread():
        yield
        return

    def expire(_signum: int, _frame: object) -> None:
        raise _QueryTimeout

    previous = signal.signal(signal.SIGALRM, expire)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    except _QueryTimeout:
        raise RdfError(
            f"the query ran past {seconds:g} s and was stopped; query was: {sparql.strip()[:200]!r}"
        ) from None
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0.0)
        signal.signal(signal.SIGALRM, previous)


def _query_error(exc: Exception, sparql: str) -> RdfError:
    first_line = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
    return RdfError(f"SPARQL query failed: {first_line}; query was: {sparql.strip()[:200]!r}")
