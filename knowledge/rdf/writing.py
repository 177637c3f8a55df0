"""Writing the memory as one RDF graph, and as Turtle.

Numbers are written as ``xsd:decimal`` from Python's shortest round-trip representation,
so that an export read back gives the same floats bit for bit (rdflib's Turtle writer
shortens ``xsd:double`` to six digits). Ordered sequences (a pose's covariance, an
operator's parameters, a relation's arguments) are RDF lists.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Iterable
from typing import Any
from urllib.parse import quote

from rdflib import RDF, RDFS, XSD, BNode, Graph, Literal, Namespace, URIRef
from rdflib.collection import Collection
from rdflib.namespace import OWL
from rdflib.term import Node

from knowledge.geometry import Pose
from knowledge.longterm.operators import OperatorSpec
from knowledge.rdf.records import (
    BASE,
    MEM,
    WORKING,
    LongTermLike,
    MemoryContents,
    MemoryLike,
    PriorClass,
    RdfError,
    WorkingRecords,
    contents_from_parts,
    prior_classes_of,
)

__all__ = ["export_turtle", "graph_from_contents", "graph_from_memory", "graph_of"]

logger = logging.getLogger(__name__)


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
    g.add((WORKING, RDF.type, MEM.WorkingMemory))
    g.add((WORKING, MEM.time, _num(w.time)))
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
    longterm: LongTermLike | None = None,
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
