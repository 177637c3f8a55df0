"""The ``run --json`` report (docs/architecture.md) and the simulator's verdict on a goal.

The report has exactly the fields the architecture names: ``success``, ``goal`` (as
planned, after replacement), ``replacements``, ``questions``, ``plans``, ``steps`` (action,
outcome, sim seconds, ...), ``replans``, ``failure_reason`` (for a person) with
``failure_cause`` (the same as data: kind, objects, locations), ``timings`` and ``world``. The
``world`` is the simulator's ground truth at the end, never the robot's memory, and
``success`` is the monitor's success *confirmed by that ground truth*: a run whose robot
believes it is done while the simulator shows otherwise is reported as failed, with the
literal that does not hold.

The verdict judges every part of a goal the world can decide: ground literals from the
world's fields, ``robotAt`` from the true base pose, ``handEmpty`` from ``held_by``, and
``exists``, ``forall`` and ``at-least`` over the world's entities by their classes (in
three-valued logic, so an undecidable part stays undecidable instead of passing). A goal
of which nothing could be judged is not confirmed: the robot's belief alone never makes
a reported success.
"""

from __future__ import annotations

import itertools
import logging
import math
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Protocol

from domains.errors import NotAFormula
from domains.goal.ast import (
    And,
    AtLeast,
    Atom,
    Equals,
    Exists,
    Forall,
    Formula,
    Imply,
    Not,
    Or,
    Term,
    Truth,
    TypedVar,
    Var,
    constants,
    to_text,
)
from domains.goal.parser import parse_formula
from domains.providers.base import ProviderConfig
from domains.providers.standard import content_class
from executive.monitor.outcomes import CauseKind, FailureCause

if TYPE_CHECKING:
    from executive.monitor.outcomes import RequestResult

__all__ = [
    "REPORT_FIELDS",
    "STAND_RADIUS",
    "UNJUDGED",
    "ClassTree",
    "Verdict",
    "build_report",
    "judge_goal",
    "judged_world",
]

logger = logging.getLogger(__name__)

#: The top-level fields of ``run --json``, in order.
REPORT_FIELDS = (
    "success",
    "goal",
    "replacements",
    "questions",
    "plans",
    "steps",
    "replans",
    "failure_reason",
    "failure_cause",
    "timings",
    "world",
)

#: Predicates the simulator cannot judge: fixed capabilities and scene structure
#: (``graspable``, ``hasHand``, ``behind``: nothing in the world's state to measure), and
#: ``mixed`` / ``cleaned`` where the world carries no measure of them (see :func:`_measured`:
#: judged where it does).
UNJUDGED = frozenset({"mixed", "cleaned", "graspable", "hasHand", "behind"})

#: [m] how far from a landmark's stand pose the true base may be for ``robotAt``: the same
#: radius the robot's own ``robotAt`` provider uses on its belief, so both judge one region.
STAND_RADIUS = ProviderConfig().robot_at_distance

#: Share of a location's dirt that must be wiped off for ``cleaned`` to hold.
CLEANED_SHARE = 0.9
#: Share of a container's grains that must have moved relative to it for ``mixed`` to hold.
MIXED_SHARE = 0.5

#: The class a door and a hand have in the world (the world dict gives no class for them).
DOOR_CLASS = "door"
HAND_CLASS = "hand"

Value = bool | None  # a three-valued truth: None where the simulator cannot decide


class ClassTree(Protocol):
    """What the verdict needs from the ontology (``knowledge.prior.Ontology`` fits)."""

    def has_class(self, name: str) -> bool: ...

    def is_a(self, name: str, ancestor: str) -> bool: ...


@dataclass(frozen=True)
class Verdict:
    """The simulator's verdict on a goal.

    Attributes:
        holds: at least one part of the goal was judged, and every judged part holds.
            A goal whose parts are all unjudged does not hold: the report's success is
            the simulator's confirmation, and a claim it could not check at all is not
            confirmed (it is reported as such, naming the unjudged parts).
        failed: top-level parts the ground truth contradicts.
        unjudged: top-level parts the ground truth cannot decide (``mixed`` without a
            measure, capabilities, objects the world does not list).
        judged: top-level parts the ground truth decided (held or failed).
    """

    holds: bool
    failed: tuple[str, ...]
    unjudged: tuple[str, ...]
    judged: tuple[str, ...] = ()


def _and(values: Iterable[Value]) -> Value:
    """Kleene conjunction: False wins, then unknown."""
    out: Value = True
    for v in values:
        if v is False:
            return False
        if v is None:
            out = None
    return out


def _or(values: Iterable[Value]) -> Value:
    """Kleene disjunction: True wins, then unknown."""
    out: Value = False
    for v in values:
        if v is True:
            return True
        if v is None:
            out = None
    return out


def _not(v: Value) -> Value:
    return None if v is None else not v


class _Judge:
    """Evaluates a goal over the world dict in three-valued logic.

    Quantified variables range over the world's entities (objects, locations, doors,
    hands) whose class is the variable's type or a subclass of it in the ontology; a
    packaged grocery also belongs to the class it stands for (``can_of_corn`` is
    ``corn``), as in planning. Where an entity's class is unknown (no ``class`` in the
    world dict, no ontology for a class that is not the type itself), membership is
    unknown and so is every quantifier over it.
    """

    def __init__(
        self, world: Mapping[str, Any], aliases: Mapping[str, str], classes: ClassTree | None
    ) -> None:
        self.world = world
        self.aliases = aliases
        self.classes = classes
        self.objects: Mapping[str, Any] = world.get("objects", {})
        self.doors: Mapping[str, Any] = world.get("doors", {})
        self.locations: Mapping[str, Any] = world.get("locations", {})
        entity_class: dict[str, str | None] = {}
        for n in world.get("hands", ()):
            entity_class[n] = HAND_CLASS
        for n in self.doors:
            entity_class[n] = DOOR_CLASS
        for n, loc in self.locations.items():
            entity_class[n] = loc.get("class")
        for n, o in self.objects.items():
            entity_class[n] = o.get("class")
        self.entities = entity_class

    # -- classes
    def member(self, cls: str | None, type_name: str) -> Value:
        """Whether an entity of class ``cls`` is of ``type_name`` (None: cannot tell)."""
        if type_name == "object":  # an untyped variable ranges over every entity
            return True
        if cls is None:
            return None
        if cls == type_name:
            return True
        tree = self.classes
        if tree is None or not tree.has_class(type_name):
            return None if tree is None else False
        if tree.has_class(cls) and tree.is_a(cls, type_name):
            return True
        content = content_class(cls, tree.has_class)
        return content is not None and tree.is_a(content, type_name)

    def domain(self, type_name: str) -> list[tuple[str, Value]]:
        """The world's entities with whether each is of ``type_name`` (definitely not: left out)."""
        out: list[tuple[str, Value]] = []
        for name, cls in self.entities.items():
            m = self.member(cls, type_name)
            if m is not False:
                out.append((name, m))
        return out

    # -- formulas
    def value(self, f: Formula, env: Mapping[str, str]) -> Value:
        if isinstance(f, Truth):
            return f.value
        if isinstance(f, Atom):
            names = [self.term(t, env) for t in f.args]
            if any(n is None for n in names):
                return None
            return self.atom(f.predicate, [n for n in names if n is not None])
        if isinstance(f, Equals):
            a, b = self.term(f.left, env), self.term(f.right, env)
            return None if a is None or b is None else a == b
        if isinstance(f, Not):
            return _not(self.value(f.arg, env))
        if isinstance(f, And):
            return _and(self.value(a, env) for a in f.args)
        if isinstance(f, Or):
            return _or(self.value(a, env) for a in f.args)
        if isinstance(f, Imply):
            return _or((_not(self.value(f.left, env)), self.value(f.right, env)))
        if isinstance(f, Exists | Forall):
            if isinstance(f, Exists):
                return _or(_and((m, self.value(f.body, {**env, **b}))) for b, m in self.bindings(f.vars))
            # forall: a binding of unknown membership matters only where the body fails
            return _and(_or((_not(m), self.value(f.body, {**env, **b}))) for b, m in self.bindings(f.vars))
        if isinstance(f, AtLeast):
            sure = maybe = 0
            for name, m in self.domain(f.var.type):
                v = _and((m, self.value(f.body, {**env, f.var.name: name})))
                sure += v is True
                maybe += v is None
            if sure >= f.count:
                return True
            return False if sure + maybe < f.count else None
        raise NotAFormula(f)

    def bindings(self, variables: tuple[TypedVar, ...]) -> Iterator[tuple[dict[str, str], Value]]:
        """Every assignment of world entities to ``variables``, with whether all memberships hold."""
        domains = [self.domain(v.type) for v in variables]
        for combo in itertools.product(*domains):
            yield (
                {v.name: name for v, (name, _) in zip(variables, combo, strict=True)},
                _and(m for _, m in combo),
            )

    def term(self, t: Term, env: Mapping[str, str]) -> str | None:
        if isinstance(t, Var):
            return env.get(t.name)  # a free variable: nothing to judge
        return self.aliases.get(t.name, t.name)

    def atom(self, predicate: str, args: list[str]) -> Value:
        objects = self.objects
        measured = _measured(predicate, args, self.world)
        if measured is not None or predicate in UNJUDGED:
            return measured
        if predicate == "objectAt" and len(args) == 2 and args[0] in objects:
            o = objects[args[0]]
            return args[1] in (o.get("on"), o.get("region")) and o.get("held_by") is None
        if predicate == "inHand" and len(args) == 2 and args[0] in objects:
            return bool(objects[args[0]].get("held_by") == args[1])
        if predicate == "open" and len(args) == 1 and args[0] in self.doors:
            return bool(self.doors[args[0]].get("open"))
        if predicate == "contains" and len(args) == 2 and args[0] in objects:
            return args[1] in objects[args[0]].get("contains", ())
        if predicate == "handEmpty" and len(args) == 1:
            hands = self.world.get("hands")
            if hands is not None and args[0] not in hands:
                return None
            return not any(o.get("held_by") == args[0] for o in objects.values())
        if predicate == "robotAt" and len(args) == 2:
            return self.robot_at(args[0], args[1])
        return None

    def robot_at(self, robot: str, location: str) -> Value:
        """The robot's true base within :data:`STAND_RADIUS` of the landmark's stand pose."""
        truth = self.world.get("robot") or {}
        pose, loc = truth.get("pose"), self.locations.get(location)
        if pose is None or loc is None or robot != truth.get("name", robot):
            return None
        stand = loc.get("stand_at")
        if stand is None:  # a placement: the base stands at its landmark, never "at" it
            return False
        return math.hypot(float(pose[0]) - float(stand[0]), float(pose[1]) - float(stand[1])) <= STAND_RADIUS


def _measured(predicate: str, args: list[str], world: Mapping[str, Any]) -> Value:
    """``cleaned`` / ``mixed`` where the world measures them (its dirt fields, its stir
    trackers: :mod:`sim.dirt`, :mod:`sim.stirring`); None otherwise."""
    if predicate == "cleaned" and len(args) == 1:
        dirt = (world.get("dirt") or {}).get(args[0])
        return None if dirt is None else float(dirt["share_removed"]) >= CLEANED_SHARE
    if predicate == "mixed" and len(args) == 1:
        stir = (world.get("stirring") or {}).get(args[0])
        if stir is None or not stir.get("grains"):
            return None  # not followed, or nothing in it to mix
        return float(stir["moved_share"]) >= MIXED_SHARE
    return None


def judged_world(robot: Any) -> dict[str, Any]:
    """The simulated world's ground truth now (JSON-ready), for the verdict: what the
    simulator says, not what the robot believes. ``robot`` is a
    :class:`sim.robot_interface.SimRobot`; the robot's side never calls this."""
    from sim.ground_truth import ground_truth

    return ground_truth(robot.world).to_dict()


def judge_goal(
    goal: Formula | str,
    world: Mapping[str, Any],
    aliases: Mapping[str, str] | None = None,
    classes: ClassTree | None = None,
) -> Verdict:
    """Judge ``goal`` against the simulator's ground truth ``world``.

    Ground literals are read from the world's fields; ``exists``, ``forall`` and
    ``at-least`` range over the world's entities by class (see :class:`_Judge`). Each
    top-level conjunct is reported as failed, unjudged or judged.

    Args:
        goal: the goal as planned (memory names).
        world: ``GroundTruth.to_dict()``.
        aliases: memory name -> simulator name, where they differ; default: the world's
            ``aliases`` entry (what :func:`build_report` records there).
        classes: the ontology, for quantified variables' types (without it only an
            entity whose class is the type itself is known to be of it).
    """
    if aliases is None:
        aliases = world.get("aliases") or {}
    formula = parse_formula(goal) if isinstance(goal, str) else goal
    parts = list(formula.args) if isinstance(formula, And) else [formula]
    judge = _Judge(world, aliases or {}, classes)
    failed: list[str] = []
    unjudged: list[str] = []
    judged: list[str] = []
    for part in parts:
        value = judge.value(part, {})
        text = to_text(part)
        if value is None:
            unjudged.append(text)
            continue
        judged.append(text)
        if not value:
            failed.append(text)
    return Verdict(bool(judged) and not failed, tuple(failed), tuple(unjudged), tuple(judged))


def _not_confirmed(parts: Iterable[str], world: Mapping[str, Any]) -> FailureCause:
    """The cause of a success the simulator did not confirm: the entities of ``parts``, split
    into locations (the world's) and objects (the rest, without hands and the robot)."""
    actors = set(world.get("hands", ())) | {str((world.get("robot") or {}).get("name", "robot"))}
    locations = world.get("locations", {})
    names = [n for p in parts for n in sorted(constants(parse_formula(p))) if n not in actors]
    unique = list(dict.fromkeys(names))
    return FailureCause(
        CauseKind.NOT_CONFIRMED,
        tuple(n for n in unique if n not in locations),
        tuple(n for n in unique if n in locations),
    )


def build_report(
    result: RequestResult,
    world: Mapping[str, Any] | None,
    *,
    aliases: Mapping[str, str] | None = None,
    classes: ClassTree | None = None,
) -> dict[str, Any]:
    """The ``run --json`` object for one request.

    Args:
        result: what the monitor did.
        world: the simulator's ground truth at the end (``GroundTruth.to_dict()``); None
            when there is no simulator (then ``success`` is the monitor's alone).
        aliases: memory name -> simulator name for the verdict.
        classes: the ontology, for the verdict's quantified parts.
    """
    success = result.success
    failure_reason = result.failure_reason
    cause = result.cause
    if world is not None and aliases:
        # memory names its instances itself: the judge's map of them onto the world's
        # objects travels with the world, so the report can be judged again
        world = {**world, "aliases": dict(aliases)}
    if world is not None and success:
        verdict = judge_goal(result.goal, world, aliases, classes)
        if not verdict.holds:
            cause = _not_confirmed(verdict.failed or verdict.unjudged, world)
        if verdict.failed:
            success = False
            failure_reason = (
                "the robot believed the goal was reached, but the simulator shows that "
                f"{', '.join(verdict.failed)} does not hold"
            )
        elif not verdict.holds:  # nothing judged: no success on the robot's belief alone
            success = False
            failure_reason = (
                "the robot believed the goal was reached, but the simulator could not confirm "
                f"any part of it: {', '.join(verdict.unjudged)} cannot be judged from the world"
            )
    timings = {k: round(float(v), 4) for k, v in result.timings.items()}
    return {
        "success": success,
        "goal": result.goal,
        "replacements": [dict(r) for r in result.replacements],
        "questions": [dict(q) for q in result.questions],
        "plans": [p.to_dict() for p in result.plans],
        "steps": [s.to_dict() for s in result.steps],
        "replans": [r.to_dict() for r in result.replans],
        "failure_reason": failure_reason,
        "failure_cause": cause.to_dict() if cause is not None and not success else None,
        "timings": timings,
        "world": dict(world) if world is not None else None,
    }
