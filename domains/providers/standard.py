"""The providers of the kitchen vocabulary (docs/architecture.md, dissertation Table 7.7).

Distance rules use :class:`~domains.providers.base.ProviderConfig` thresholds; facts that
no sensor observes (``mixed``, ``cleaned``, a door state told by a person) come from the
relations in working memory.

Where the robot is: it stands at *landmarks* only (``robotAt`` names the one landmark its
base is at); what it can reach from there is the static ``reachableFrom(place,
landmark)`` (a placement and the landmark it is reached from; a landmark with a surface
reaches itself). ``move`` goes to landmarks (``isLandmark``), and manipulation operators
ask for a landmark that reaches their location, so there is exactly one ``robotAt`` fact
before and after every step, and ``plan`` and the monitor see the same thing.
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from typing import Any

from domains.goal.ast import Atom, Const, Exists, Forall, Not, Var, lower_counts, nnf
from domains.providers.base import (
    PredicateProvider,
    PredicateSignature,
    ProviderContext,
    ProviderRegistry,
    distance_xy,
)
from knowledge.prior.naming import package_content_words

__all__ = [
    "STANDARD_SIGNATURES",
    "AbilityProvider",
    "BehindProvider",
    "ContainsProvider",
    "GraspableProvider",
    "HandEmptyProvider",
    "HasHandProvider",
    "HumanAtProvider",
    "InHandProvider",
    "IsLandmarkProvider",
    "ObjectAtProvider",
    "OpenProvider",
    "OutOfReachProvider",
    "ReachableFromProvider",
    "RelationProvider",
    "RequestedProvider",
    "RobotAtProvider",
    "content_class",
    "default_registry",
]

logger = logging.getLogger(__name__)


STANDARD_SIGNATURES: dict[str, PredicateSignature] = {
    s.name: s
    for s in (
        PredicateSignature("robotAt", ("robot", "location")),
        PredicateSignature("objectAt", ("graspable", "location")),
        PredicateSignature("inHand", ("graspable", "hand")),
        PredicateSignature("handEmpty", ("hand",)),
        PredicateSignature("graspable", ("graspable", "hand")),
        PredicateSignature("open", ("door",)),
        PredicateSignature("behind", ("location", "door")),
        PredicateSignature("contains", ("container", "ingredient")),
        PredicateSignature("mixed", ("container",)),
        PredicateSignature("cleaned", ("location",)),
        PredicateSignature("hasHand", ("agent", "hand")),
        PredicateSignature("outOfReach", ("hand", "location")),
        PredicateSignature("isLandmark", ("location",)),
        PredicateSignature("reachableFrom", ("location", "location")),
        PredicateSignature("humanAt", ("human", "location")),
        PredicateSignature("requested", ("graspable", "hand")),
        PredicateSignature("mixingTool", ("graspable",)),
        PredicateSignature("particleRemover", ("graspable",)),
    )
}


def _held(context: ProviderContext) -> dict[str, str]:
    """Object name -> hand holding it: attached to a hand, or within the in-hand distance."""
    hands = context.hands()
    held: dict[str, str] = {}
    hand_positions = {}
    for agent in context.snapshot.agents.values():
        for hand, pose in getattr(agent, "hand_poses", {}).items():
            hand_positions[hand] = tuple(float(x) for x in pose.position)
    limit = context.config.in_hand_distance
    for obj in context.snapshot.objects.values():
        if obj.attached_to in hands:
            held[obj.name] = str(obj.attached_to)
        elif obj.attached_to is None and hand_positions:
            p = tuple(float(x) for x in obj.pose.position)
            hand, hp = min(
                hand_positions.items(),
                key=lambda kv: sum((a - b) ** 2 for a, b in zip(kv[1], p, strict=True)),
            )
            if sum((a - b) ** 2 for a, b in zip(hp, p, strict=True)) ** 0.5 <= limit:
                held[obj.name] = hand
    return held


def content_class(class_name: str, has_class: Callable[[str], bool]) -> str | None:
    """The class a packaged grocery stands for: ``can_of_corn`` -> ``corn``,
    ``cooking_oil_bottle`` -> ``cooking_oil`` (when that is a class of the ontology)."""
    return next((word for word in package_content_words(class_name) if has_class(word)), None)


@dataclass(frozen=True)
class RobotAtProvider:
    """``robotAt(r, l)``: the robot base is within ``robot_at_distance`` of landmark l.

    Only landmarks, and only the nearest: at most one fact per robot, which is what lets
    ``move`` delete just the landmark it leaves.
    """

    signature: PredicateSignature = STANDARD_SIGNATURES["robotAt"]

    def facts(self, context: ProviderContext) -> Iterable[tuple[str, ...]]:
        limit = context.config.robot_at_distance
        landmarks = context.prior.navigation.landmarks()
        for agent in context.snapshot.agents.values():
            if agent.kind != "robot" or not landmarks:
                continue
            p = agent.pose.position
            best = min(landmarks, key=lambda n: distance_xy((n.x, n.y), (p[0], p[1])))
            if distance_xy((best.x, best.y), (p[0], p[1])) <= limit:
                yield (agent.name, best.name)


@dataclass(frozen=True)
class ObjectAtProvider:
    """``objectAt(o, l)``: o lies in the most specific placement region containing it.

    An object outside every region is at the nearest placement location whose region
    boundary is within ``object_at_distance``; held objects are at no location.
    """

    signature: PredicateSignature = STANDARD_SIGNATURES["objectAt"]

    def facts(self, context: ProviderContext) -> Iterable[tuple[str, ...]]:
        nav = context.prior.navigation
        held = _held(context)
        regions = [n for n in nav.nodes() if n.region is not None]
        limit = context.config.object_at_distance
        for obj in context.snapshot.objects.values():
            if obj.name in held or obj.attached_to is not None:
                continue
            point = tuple(float(x) for x in obj.pose.position)
            node = nav.placement_containing(point)
            if node is None and regions:
                nearest = min(regions, key=lambda n, q=point: _gap(n, q))  # type: ignore[misc]
                node = nearest if _gap(nearest, point) <= limit else None
            if node is not None:
                yield (obj.name, node.name)


def _gap(node: Any, point: tuple[float, ...]) -> float:
    """Distance [m] from ``point`` to the node's region box (0 inside).

    Height counts: a bowl that fell to the floor beside the table is not at the table,
    however close it lies in x and y.
    """
    r = node.region
    gaps = [max(abs(point[i] - r.center[i]) - r.half_extents[i], 0.0) for i in range(min(len(point), 3))]
    return float(sum(g * g for g in gaps) ** 0.5)


@dataclass(frozen=True)
class InHandProvider:
    """``inHand(o, h)``: o is attached to hand h (the motion model follows the hand)."""

    signature: PredicateSignature = STANDARD_SIGNATURES["inHand"]

    def facts(self, context: ProviderContext) -> Iterable[tuple[str, ...]]:
        yield from _held(context).items()


@dataclass(frozen=True)
class HandEmptyProvider:
    """``handEmpty(h)``: no object is held by hand h (robot's or human's)."""

    signature: PredicateSignature = STANDARD_SIGNATURES["handEmpty"]

    def facts(self, context: ProviderContext) -> Iterable[tuple[str, ...]]:
        busy = set(_held(context).values())
        for hand in context.hands():
            if hand not in busy:
                yield (hand,)


@dataclass(frozen=True)
class GraspableProvider:
    """``graspable(o, h)``: the object model of o's class has a grasp for robot hand h's side."""

    signature: PredicateSignature = STANDARD_SIGNATURES["graspable"]
    #: (object model library, {(class, side): known}): grasp look-ups are slow and the library is fixed
    _cache: list[Any] = field(default_factory=lambda: [None, {}], compare=False, repr=False)

    def facts(self, context: ProviderContext) -> Iterable[tuple[str, ...]]:
        models = context.prior.object_models
        sides = context.robot_hands()
        if self._cache[0] is not models:
            self._cache[:] = [models, {}]
        cache: dict[tuple[str, str], bool] = self._cache[1]
        for obj in context.snapshot.objects.values():
            for hand, side in sides.items():
                key = (obj.class_name, side)
                if key not in cache:
                    cache[key] = models.has(obj.class_name) and models.grasp(obj.class_name, side) is not None
                if cache[key]:
                    yield (obj.name, hand)


@dataclass(frozen=True)
class RelationProvider:
    """A predicate whose facts are the relations told to working memory (latest value wins)."""

    signature: PredicateSignature

    def facts(self, context: ProviderContext) -> Iterable[tuple[str, ...]]:
        for args, value in context.relation_values(self.signature.name):
            if value:
                yield args


@dataclass(frozen=True)
class OpenProvider:
    """``open(d)``: the door's state as last told or tracked (the hinge angle is not observed)."""

    signature: PredicateSignature = STANDARD_SIGNATURES["open"]

    def facts(self, context: ProviderContext) -> Iterable[tuple[str, ...]]:
        for args, value in context.relation_values("open"):
            if value:
                yield args


@dataclass(frozen=True)
class BehindProvider:
    """``behind(l, d)``: reaching location l needs door d open (static scene facts).

    Read from the static scene (which door a location lies behind) and from ``behind``
    relations; a placement whose parent location lies behind a door inherits that door.
    """

    signature: PredicateSignature = STANDARD_SIGNATURES["behind"]

    def facts(self, context: ProviderContext) -> Iterable[tuple[str, ...]]:
        told = [args for args, value in context.relation_values("behind") if value]
        told += [(loc, door) for loc, door in context.scene.behind.items()]
        told = list(dict.fromkeys(told))
        yield from told
        doors_of: dict[str, set[str]] = {}
        for loc, door in told:
            doors_of.setdefault(loc, set()).add(door)
        for node in context.prior.navigation.nodes():
            parent = getattr(node, "parent_location", None)
            if parent in doors_of and node.name not in doors_of:
                for door in sorted(doors_of[parent]):
                    yield (node.name, door)


@dataclass(frozen=True)
class OutOfReachProvider:
    """``outOfReach(h, l)``: robot hand h cannot work at location l.

    Behind a hinged door the open panel stands on the hinge side, where the base would
    have to step for the other hand to get in front of the shelf, so only the hand on the
    hinge side reaches in (measured in the skills benchmark: right-hand grasps from the
    left-hinged fridge's shelf fail, left-hand ones succeed). A hand's side is read from
    its name (``left_hand``, ``right_hand``); a hand named otherwise is never ruled out.
    The facts are the exceptions, so operators ask for ``(not (outOfReach ?h ?l))``.
    """

    signature: PredicateSignature = STANDARD_SIGNATURES["outOfReach"]

    def facts(self, context: ProviderContext) -> Iterable[tuple[str, ...]]:
        # what lies behind which door, as the planner sees it (inherited by placements)
        behind = sorted(set(BehindProvider().facts(context)))
        hands = [h for a in context.snapshot.agents.values() if a.kind == "robot" for h in a.hands]
        for location, door in behind:
            hinge = context.scene.hinges.get(door)
            for hand in hands:
                side = "left" if hand.startswith("left") else "right" if hand.startswith("right") else None
                if hinge is not None and side is not None and side != hinge:
                    yield (hand, location)


@dataclass(frozen=True)
class HasHandProvider:
    """``hasHand(a, h)``: hand h belongs to agent a (so the robot never plans with the human's hand)."""

    signature: PredicateSignature = STANDARD_SIGNATURES["hasHand"]

    def facts(self, context: ProviderContext) -> Iterable[tuple[str, ...]]:
        for agent in context.snapshot.agents.values():
            for hand in agent.hands:
                yield (agent.name, hand)


@dataclass(frozen=True)
class ContainsProvider:
    """``contains(c, x)``: told relations, plus: a packaged grocery holds what it is named after.

    A can of corn stands for its contents (``contains(corn, corn)``) until memory is told
    otherwise (``contains(corn, corn)`` false once it has been emptied).
    """

    signature: PredicateSignature = STANDARD_SIGNATURES["contains"]

    def facts(self, context: ProviderContext) -> Iterable[tuple[str, ...]]:
        told = dict(context.relation_values("contains"))
        for args, value in told.items():
            if value:
                yield args
        has_class = context.prior.ontology.has_class
        for obj in context.snapshot.objects.values():
            key = (obj.name, obj.name)
            if key not in told and content_class(obj.class_name, has_class) is not None:
                yield key


@dataclass(frozen=True)
class IsLandmarkProvider:
    """``isLandmark(l)``: l is a base pose of the navigation graph (where ``move`` may go)."""

    signature: PredicateSignature = STANDARD_SIGNATURES["isLandmark"]

    def facts(self, context: ProviderContext) -> Iterable[tuple[str, ...]]:
        for node in context.prior.navigation.landmarks():
            yield (node.name,)


@dataclass(frozen=True)
class ReachableFromProvider:
    """``reachableFrom(p, l)``: standing at landmark l the robot reaches location p.

    A placement is reached from its landmark (through its parent location when it names
    none); a landmark with a surface of its own reaches itself.
    """

    signature: PredicateSignature = STANDARD_SIGNATURES["reachableFrom"]

    def facts(self, context: ProviderContext) -> Iterable[tuple[str, ...]]:
        nav = context.prior.navigation
        for node in nav.nodes():
            if node.node_type == "landmark":
                if node.region is not None:
                    yield (node.name, node.name)
            else:
                yield (node.name, nav.landmark_for(node.name))


@dataclass(frozen=True)
class HumanAtProvider:
    """``humanAt(p, l)``: person p is at landmark l, the robot meets them there for a handover.

    The landmark nearest to the person's pose in memory, measured to its base pose or to
    the nearest surface reached from it (a person sits across the table from where the
    robot stands), if within ``human_at_distance``.
    """

    signature: PredicateSignature = STANDARD_SIGNATURES["humanAt"]

    def facts(self, context: ProviderContext) -> Iterable[tuple[str, ...]]:
        nav = context.prior.navigation
        landmarks = nav.landmarks()
        if not landmarks:
            return
        surfaces: dict[str, list[Any]] = {n.name: [] for n in landmarks}
        for node in nav.nodes():
            if node.region is not None:
                surfaces[nav.landmark_for(node.name)].append(node)
        limit = context.config.human_at_distance
        for agent in context.snapshot.agents.values():
            if agent.kind != "human":
                continue
            p = (float(agent.pose.position[0]), float(agent.pose.position[1]), 0.0)

            def gap(landmark: Any, p: tuple[float, float, float] = p) -> float:
                own = distance_xy((landmark.x, landmark.y), (p[0], p[1]))
                return min([own, *(_gap(n, p) for n in surfaces[landmark.name])])

            best = min(landmarks, key=gap)
            if gap(best) <= limit:
                yield (agent.name, best.name)


@dataclass(frozen=True)
class RequestedProvider:
    """``requested(o, h)``: the request wants object o in hand h of a person.

    A handover gives the person something; it is only legitimate for what they asked
    for, never as a way to free a robot hand. Read from the goal's positive ``inHand``
    atoms on hands that are no robot's (a quantified object stands for every instance of
    its type). Without a goal (facts for no particular request: the monitor checking a
    step of a plan already made for one) nothing is known to be unwanted, so every object
    may go to every person's hand.
    """

    signature: PredicateSignature = STANDARD_SIGNATURES["requested"]

    def facts(self, context: ProviderContext) -> Iterable[tuple[str, ...]]:
        robot_hands = set(context.robot_hands())
        person_hands = [h for h in context.hands() if h not in robot_hands]
        objects = list(context.snapshot.objects.values())
        if context.goal is None:
            for obj in objects:
                for hand in person_hands:
                    yield (obj.name, hand)
            return
        onto = context.prior.ontology

        def members(type_name: str) -> list[str]:
            out = []
            for obj in objects:
                classes = [obj.class_name]
                content = content_class(obj.class_name, onto.has_class)
                if content is not None:
                    classes.append(content)
                if any(
                    c == type_name
                    or (onto.has_class(c) and onto.has_class(type_name) and onto.is_a(c, type_name))
                    for c in classes
                ):
                    out.append(obj.name)
            return out

        stack: list[tuple[Any, dict[str, str]]] = [(nnf(lower_counts(context.goal)), {})]
        while stack:
            node, scope = stack.pop()
            if isinstance(node, Atom):
                if node.predicate != "inHand" or len(node.args) != 2:
                    continue
                what, holder = node.args
                if not isinstance(holder, Const) or holder.name not in person_hands:
                    continue
                if isinstance(what, Const):
                    yield (what.name, holder.name)
                elif isinstance(what, Var) and what.name in scope:
                    for name in members(scope[what.name]):
                        yield (name, holder.name)
            elif isinstance(node, Not):
                continue
            elif isinstance(node, Exists | Forall):
                stack.append((node.body, {**scope, **{v.name: v.type for v in node.vars}}))
            else:
                stack.extend((child, scope) for child in getattr(node, "args", ()))


@dataclass(frozen=True)
class AbilityProvider:
    """A unary predicate over objects whose class has a bddl ability (``mixingTool``).

    The same annotation the replacement manager's affordance table reads for "what can
    one stir with": the object's class (or an ancestor, as the taxonomy import gives every
    class its synset's abilities) has ``ability`` and is under none of ``not_under``.
    """

    signature: PredicateSignature
    ability: str
    not_under: tuple[str, ...] = ()

    def facts(self, context: ProviderContext) -> Iterable[tuple[str, ...]]:
        onto = context.prior.ontology
        for obj in context.snapshot.objects.values():
            cls = obj.class_name
            if not onto.has_class(cls) or self.ability not in onto.properties(cls):
                continue
            if any(onto.has_class(n) and onto.is_a(cls, n) for n in self.not_under):
                continue
            yield (obj.name,)


def default_registry() -> ProviderRegistry:
    """A fresh registry holding the providers of the kitchen vocabulary."""
    providers: list[PredicateProvider] = [
        RobotAtProvider(),
        ObjectAtProvider(),
        InHandProvider(),
        HandEmptyProvider(),
        GraspableProvider(),
        OpenProvider(),
        BehindProvider(),
        ContainsProvider(),
        HasHandProvider(),
        OutOfReachProvider(),
        IsLandmarkProvider(),
        ReachableFromProvider(),
        HumanAtProvider(),
        RequestedProvider(),
        AbilityProvider(STANDARD_SIGNATURES["mixingTool"], "mixingTool", ("knife",)),
        AbilityProvider(STANDARD_SIGNATURES["particleRemover"], "particleRemover"),
        RelationProvider(STANDARD_SIGNATURES["mixed"]),
        RelationProvider(STANDARD_SIGNATURES["cleaned"]),
    ]
    return ProviderRegistry(providers)
