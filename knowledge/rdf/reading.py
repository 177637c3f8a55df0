"""Reading a Turtle file back into records, and into a memory.

Every value is checked as it is read (a missing field, a number that is none, a pose that
is no pose is an :class:`~knowledge.rdf.records.RdfError` naming the subject), and an
import checks the whole file against the memory before it writes anything, so a rejected
file changes nothing. Sets (a class's parents and labels) come back sorted.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Sequence
from typing import Any
from urllib.parse import unquote

import numpy as np
from rdflib import RDF, RDFS, Graph, Literal, URIRef
from rdflib.collection import Collection
from rdflib.namespace import OWL
from rdflib.term import Node

from knowledge.geometry import Pose
from knowledge.longterm.experiments import Experiment
from knowledge.longterm.observations import Observation
from knowledge.longterm.operators import EffectSpec, OperatorSpec, Parameter
from knowledge.rdf.records import (
    MEM,
    WORKING,
    AgentRecord,
    MemoryContents,
    MemoryLike,
    ObjectRecord,
    PriorClass,
    RdfError,
    WorkingRecords,
)
from knowledge.working.instances import Relation

__all__ = ["import_turtle", "load_turtle"]

logger = logging.getLogger(__name__)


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
    if (WORKING, RDF.type, MEM.WorkingMemory) in g:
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
        time=_float(_one(g, WORKING, MEM.time, "working-memory time"), "working-memory time"),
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
