"""The navigation graph: where the robot's base can stand, and what it can reach from there.

Two kinds of nodes (dissertation §2.4.1): *landmarks* are base poses the robot drives
between along weighted edges; *placement locations* are regions on furniture (a table,
a place setting on it, a fridge shelf) that the robot reaches from one landmark. A
placement may lie inside another (``placesetting_1`` on ``dining_table``), so
:meth:`NavigationGraph.placement_containing` returns the most specific (smallest) region
that contains a point; predicate providers use it to turn positions into symbols.

A landmark may carry a region of its own (the top of the sideboard it faces) and then
also serves as a placement location and as a parent location. Edges join landmarks
only; :meth:`NavigationGraph.shortest_path` accepts placements too and plans to the
landmark they are reached from.
"""

from __future__ import annotations

import itertools
import logging
import math
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Literal

from knowledge.errors import DuplicateInstance, InvalidPose, UnknownEntity
from knowledge.prior.errors import NavigationError
from knowledge.prior.naming import NAME_PATTERN

if TYPE_CHECKING:
    import networkx as nx

logger = logging.getLogger(__name__)

__all__ = ["NODE_TYPES", "NavNode", "NavigationGraph", "NodeType", "Region"]

NodeType = Literal["landmark", "placement"]
NODE_TYPES: tuple[str, ...] = ("landmark", "placement")


def _finite(values: Iterable[Any], what: str) -> tuple[float, ...]:
    try:
        out = tuple(float(v) for v in values)
    except (TypeError, ValueError):
        raise InvalidPose(f"{what}: expected numbers, got {values!r}") from None
    if not all(math.isfinite(v) for v in out):
        raise InvalidPose(f"{what}: {list(out)} contains NaN or infinity")
    return out


@dataclass(frozen=True)
class Region:
    """An axis-aligned box in the world frame: ``center`` and ``half_extents`` [m]."""

    center: tuple[float, float, float]
    half_extents: tuple[float, float, float]

    def __post_init__(self) -> None:
        center = _finite(self.center, "region center")
        half = _finite(self.half_extents, "region half extents")
        if len(center) != 3 or len(half) != 3:
            raise InvalidPose(f"region: center and half extents need 3 numbers each, got {center} and {half}")
        if any(h < 0.0 for h in half):
            raise InvalidPose(f"region half extents {list(half)} must not be negative")
        object.__setattr__(self, "center", center)
        object.__setattr__(self, "half_extents", half)

    def contains(self, point: Sequence[float]) -> bool:
        """Whether ``point`` (x, y, z) lies in the box (boundary included); (x, y) ignores z."""
        coords = _finite(point, "point")
        if len(coords) not in (2, 3):
            raise InvalidPose(f"point {list(coords)} needs 2 or 3 numbers")
        return all(abs(p - c) <= h for p, c, h in zip(coords, self.center, self.half_extents, strict=False))

    @property
    def volume(self) -> float:
        """Volume [m^3]; a flat region (zero height) is compared by its area instead."""
        hx, hy, hz = self.half_extents
        return 8.0 * hx * hy * hz

    @property
    def area(self) -> float:
        """Footprint area [m^2]."""
        return 4.0 * self.half_extents[0] * self.half_extents[1]


@dataclass(frozen=True)
class NavNode:
    """A landmark (base pose) or a placement location (a region reached from a landmark).

    Attributes:
        name: unique, PDDL-safe node name (``dining_table``, ``placesetting_1``).
        x, y, yaw: base pose for a landmark, a reference pose for a placement [m, rad].
        node_type: ``"landmark"`` or ``"placement"``.
        location_class: ontology class of the location (``table``, ``placesetting``).
        region: the placement's box, if any.
        landmark: for a placement, the landmark the robot stands at to reach it.
        parent_location: the placement this one lies on (``placesetting_1`` -> ``dining_table``).
    """

    name: str
    x: float
    y: float
    yaw: float
    node_type: NodeType
    location_class: str
    region: Region | None = None
    landmark: str | None = None
    parent_location: str | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not NAME_PATTERN.match(self.name):
            raise NavigationError(f"navigation node name {self.name!r} must match [a-z][a-z0-9_]*")
        x, y, yaw = _finite((self.x, self.y, self.yaw), f"navigation node {self.name!r} pose (x, y, yaw)")
        object.__setattr__(self, "x", x)
        object.__setattr__(self, "y", y)
        object.__setattr__(self, "yaw", yaw)
        if self.node_type not in NODE_TYPES:
            raise NavigationError(
                f"navigation node {self.name!r}: node type {self.node_type!r} is not one of {NODE_TYPES}"
            )
        if self.node_type == "landmark" and self.landmark is not None:
            raise NavigationError(f"landmark {self.name!r} cannot itself name a landmark ({self.landmark!r})")
        if self.node_type == "placement" and self.landmark is None and self.parent_location is None:
            raise NavigationError(
                f"placement {self.name!r} needs the landmark it is reached from (or a parent_location)"
            )

    @property
    def position(self) -> tuple[float, float]:
        """(x, y) [m]."""
        return (self.x, self.y)

    def to_dict(self) -> dict[str, Any]:
        """Plain data for JSON output and scenario files."""
        out: dict[str, Any] = {
            "name": self.name,
            "x": self.x,
            "y": self.y,
            "yaw": self.yaw,
            "node_type": self.node_type,
            "location_class": self.location_class,
        }
        if self.region is not None:
            out["region"] = {
                "center": list(self.region.center),
                "half_extents": list(self.region.half_extents),
            }
        if self.landmark is not None:
            out["landmark"] = self.landmark
        if self.parent_location is not None:
            out["parent_location"] = self.parent_location
        return out


class NavigationGraph:
    """Landmarks joined by weighted edges, and the placement locations reached from them.

    Args:
        classes: checks a location class name and returns it, raising for unknown ones
            (``Ontology.check_class``); ``None`` accepts any PDDL-safe name.
    """

    def __init__(self, classes: Callable[[str], str] | None = None) -> None:
        self._classes = classes
        # Edges are kept here and handed to networkx only for a path search: importing
        # networkx costs a fifth of a second that commands which plan no route need not pay.
        self._weights: dict[tuple[str, str], float] = {}
        self._landmarks: list[str] = []
        self._searched: nx.Graph | None = None
        self._nodes: dict[str, NavNode] = {}

    # -- building -------------------------------------------------------------------

    def add_node(self, node: NavNode) -> None:
        """Add a node; its landmark and parent location must already be in the graph.

        Raises:
            DuplicateInstance: a node of that name exists.
            UnknownEntity: the landmark or parent location is not a node (segment "location").
            NavigationError: the landmark is a placement, or the parent has no region
                (neither a placement nor a landmark with a region).
            UnknownClass: the location class is unknown to ``classes``.
        """
        if node.name in self._nodes:
            raise DuplicateInstance(node.name, "navigation node")
        if self._classes is not None:
            self._classes(node.location_class)
        elif not NAME_PATTERN.match(node.location_class):
            raise NavigationError(
                f"node {node.name!r}: location class {node.location_class!r} is not a class name"
            )
        if node.landmark is not None:
            ref = self.node(node.landmark)
            if ref.node_type != "landmark":
                raise NavigationError(
                    f"placement {node.name!r}: {node.landmark!r} is a placement, not a landmark"
                )
        if node.parent_location is not None:
            parent = self.node(node.parent_location)
            if parent.node_type != "placement" and parent.region is None:
                raise NavigationError(
                    f"node {node.name!r}: parent location {node.parent_location!r} has no placement region; "
                    "a placement lies on another placement"
                )
        self._nodes[node.name] = node
        if node.node_type == "landmark":
            self._landmarks.append(node.name)
            self._searched = None

    def add_edge(self, a: str, b: str, weight: float | None = None) -> None:
        """Join two landmarks; ``weight`` defaults to their Euclidean distance [m].

        Raises:
            UnknownEntity: ``a`` or ``b`` is not a node.
            NavigationError: an end is a placement, or the weight is negative or not finite.
        """
        na, nb = self.node(a), self.node(b)
        for n in (na, nb):
            if n.node_type != "landmark":
                raise NavigationError(
                    f"edge {a!r}-{b!r}: {n.name!r} is a placement; edges join landmarks "
                    f"({', '.join(x.name for x in self.landmarks())})"
                )
        if a == b:
            raise NavigationError(f"edge {a!r}-{b!r}: an edge needs two different landmarks")
        if weight is None:
            weight = math.hypot(na.x - nb.x, na.y - nb.y)
        else:
            weight = float(weight)
            if not math.isfinite(weight) or weight < 0.0:
                raise NavigationError(f"edge {a!r}-{b!r}: weight {weight} must be finite and not negative")
        self._weights[(min(a, b), max(a, b))] = weight
        self._searched = None

    @classmethod
    def from_dict(
        cls, data: Mapping[str, Any], classes: Callable[[str], str] | None = None
    ) -> NavigationGraph:
        """Build from ``{"nodes": [node dicts as in NavNode.to_dict], "edges": [[a, b] or [a, b, w]]}``.

        Nodes may come in any order: landmarks are added first, then placements whose
        references are present. Nothing is returned half-built: errors propagate.
        """
        graph = cls(classes)
        pending = [_node_from_dict(d) for d in data.get("nodes", [])]
        names = [n.name for n in pending]
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            raise DuplicateInstance(dup[0], "navigation node")
        while pending:
            ready = [
                n
                for n in pending
                if (n.landmark is None or n.landmark in graph._nodes)
                and (n.parent_location is None or n.parent_location in graph._nodes)
            ]
            if not ready:
                graph.add_node(pending[0])  # raises UnknownEntity for the missing reference
            for n in ready:
                graph.add_node(n)
            pending = [n for n in pending if n.name not in graph._nodes]
        for edge in data.get("edges", []):
            if not isinstance(edge, Sequence) or isinstance(edge, str) or len(edge) not in (2, 3):
                raise NavigationError(f"edge {edge!r}: expected [a, b] or [a, b, weight]")
            graph.add_edge(str(edge[0]), str(edge[1]), None if len(edge) == 2 else float(edge[2]))
        return graph

    def to_dict(self) -> dict[str, Any]:
        """Plain data (inverse of :meth:`from_dict`)."""
        return {
            "nodes": [n.to_dict() for n in self._nodes.values()],
            "edges": [[a, b, w] for a, b, w in self.edges()],
        }

    # -- queries --------------------------------------------------------------------

    def node(self, name: str) -> NavNode:
        """The node ``name``; raises :class:`UnknownEntity` (segment "location") with close matches."""
        try:
            return self._nodes[name]
        except KeyError:
            raise UnknownEntity(name, "location", self._nodes) from None

    def has_node(self, name: str) -> bool:
        """Whether a node ``name`` exists."""
        return name in self._nodes

    def nodes(self) -> tuple[NavNode, ...]:
        """All nodes in the order they were added."""
        return tuple(self._nodes.values())

    def landmarks(self) -> tuple[NavNode, ...]:
        """The landmark nodes."""
        return tuple(n for n in self._nodes.values() if n.node_type == "landmark")

    def placements(self) -> tuple[NavNode, ...]:
        """The nodes objects can be placed at: placements, and landmarks with a region (the sideboard)."""
        return tuple(n for n in self._nodes.values() if n.node_type == "placement" or n.region is not None)

    def edges(self) -> tuple[tuple[str, str, float], ...]:
        """Edges as (a, b, weight) with ``a < b``, sorted."""
        return tuple(sorted((a, b, float(w)) for (a, b), w in self._weights.items()))

    def landmark_for(self, name: str) -> str:
        """The landmark the robot stands at for ``name`` (itself for a landmark)."""
        node = self.node(name)
        while node.node_type == "placement":
            node = (
                self.node(node.landmark)
                if node.landmark is not None
                else self.node(str(node.parent_location))
            )
        return node.name

    def shortest_path(self, a: str, b: str) -> list[str]:
        """Landmarks from ``a`` to ``b`` (both included) by least total weight.

        Placements stand for the landmark they are reached from.

        Raises:
            UnknownEntity: an end is not a node.
            NavigationError: no path joins them.
        """
        import networkx as nx

        start, goal = self.landmark_for(a), self.landmark_for(b)
        if self._searched is None:
            graph = nx.Graph()
            graph.add_nodes_from(self._landmarks)
            graph.add_weighted_edges_from((u, v, w) for (u, v), w in self._weights.items())
            self._searched = graph
        try:
            return list(nx.shortest_path(self._searched, start, goal, weight="weight"))
        except nx.NetworkXNoPath:
            raise NavigationError(f"no path from {a!r} to {b!r} in the navigation graph") from None

    def path_length(self, a: str, b: str) -> float:
        """Total weight of :meth:`shortest_path` [m for Euclidean weights]."""
        path = self.shortest_path(a, b)
        return float(sum(self._weights[(min(u, v), max(u, v))] for u, v in itertools.pairwise(path)))

    def placement_containing(self, point: Sequence[float]) -> NavNode | None:
        """The most specific location whose region contains ``point``, or ``None``.

        Every node with a region counts: placements, and landmarks that carry the region
        of the furniture they face (``sideboard``). Most specific = smallest footprint
        area, then smallest volume, then name.
        """
        best: tuple[float, float, str] | None = None
        found: NavNode | None = None
        for node in self._nodes.values():
            region = node.region
            if region is None or not region.contains(point):
                continue
            key = (region.area, region.volume, node.name)
            if best is None or key < best:
                best, found = key, node
        return found


def _node_from_dict(data: Any) -> NavNode:
    if not isinstance(data, Mapping):
        raise NavigationError(f"navigation node {data!r}: expected a mapping")
    known = {"name", "x", "y", "yaw", "node_type", "location_class", "region", "landmark", "parent_location"}
    unknown = sorted(set(data) - known)
    name = data.get("name")
    if unknown:
        raise NavigationError(
            f"navigation node {name!r}: unknown field {unknown[0]!r}; valid: {sorted(known)}"
        )
    missing = [k for k in ("name", "x", "y", "node_type", "location_class") if k not in data]
    if missing:
        raise NavigationError(f"navigation node {name!r}: missing field {missing[0]!r}")
    region = data.get("region")
    reg = None
    if region is not None:
        if not isinstance(region, Mapping) or set(region) != {"center", "half_extents"}:
            raise NavigationError(f"navigation node {name!r}: region needs exactly center and half_extents")
        reg = Region(tuple(region["center"]), tuple(region["half_extents"]))
    return NavNode(
        name=str(name),
        x=data["x"],
        y=data["y"],
        yaw=data.get("yaw", 0.0),
        node_type=data["node_type"],
        location_class=str(data["location_class"]),
        region=reg,
        landmark=data.get("landmark"),
        parent_location=data.get("parent_location"),
    )
