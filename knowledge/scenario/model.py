"""The scenario as typed, frozen records: the world for the simulator, the beliefs for memory.

A scenario holds two separate descriptions on purpose: what *is* (the world, which only the
simulator reads) and what the robot *believes* at the start (which loads into memory).
Beliefs may be stale or wrong; keeping them apart is what lets a variant test recovery.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

from knowledge.errors import NoSurface
from knowledge.geometry import Footprint

__all__ = [
    "TABLE_LEG_HALF",
    "TABLE_LEG_INSET",
    "AgentSpec",
    "BeliefObject",
    "BeliefSpec",
    "DoorSpec",
    "FurnitureSpec",
    "LocationSpec",
    "ObjectSpec",
    "ObservationSpec",
    "RelationSpec",
    "Scenario",
    "Source",
    "SurfaceSpec",
    "WorldSpec",
    "floor_footprints",
    "stands_on_legs",
]

#: [m] a table's legs: square, this half side, their centres this far inside its corners
TABLE_LEG_HALF = 0.025
TABLE_LEG_INSET = 0.06


@dataclass(frozen=True)
class Source:
    """Where an entry was written: file and 1-based line."""

    file: str
    line: int | None

    def __str__(self) -> str:
        return self.file if self.line is None else f"{self.file}:{self.line}"


@dataclass(frozen=True)
class FurnitureSpec:
    """A piece of furniture: a static (or movable) body standing on the floor."""

    name: str
    class_name: str
    position: tuple[float, float]  #: centre of the footprint [m]
    yaw: float  #: [rad]
    size: tuple[float, float, float]  #: full extents along x, y, z [m]
    movable: bool = False
    source: Source | None = None


def stands_on_legs(f: FurnitureSpec) -> bool:
    """Whether ``f`` is a top on four legs (a table: the robot's base fits under its top)."""
    return "table" in f.class_name


def floor_footprints(f: FurnitureSpec) -> tuple[Footprint, ...]:
    """What of ``f`` stands on the floor, as rectangles ((x, y), yaw, (half x, half y)) in
    the map: a table's four legs (:data:`TABLE_LEG_INSET`, :data:`TABLE_LEG_HALF`), any
    other piece's whole footprint. The simulator builds the furniture to the same numbers."""
    w, d = f.size[0] / 2, f.size[1] / 2
    if not stands_on_legs(f):
        return ((f.position, f.yaw, (w, d)),)
    c, s = math.cos(f.yaw), math.sin(f.yaw)
    out = []
    for sx in (-1, 1):
        for sy in (-1, 1):
            lx, ly = sx * (w - TABLE_LEG_INSET), sy * (d - TABLE_LEG_INSET)
            at = (f.position[0] + c * lx - s * ly, f.position[1] + s * lx + c * ly)
            out.append((at, f.yaw, (TABLE_LEG_HALF, TABLE_LEG_HALF)))
    return tuple(out)


@dataclass(frozen=True)
class DoorSpec:
    """A hinged door on the front of a piece of furniture (the fridge door)."""

    name: str
    of: str
    side: str = "front"
    hinge: str = "left"
    open: bool = False
    source: Source | None = None


@dataclass(frozen=True)
class SurfaceSpec:
    """A horizontal support surface: footprint centre and size [m] at a height [m]."""

    center: tuple[float, float]
    size: tuple[float, float]
    height: float

    def contains_xy(self, x: float, y: float, margin: float = 0.0) -> bool:
        """Whether (x, y) lies on the footprint, shrunk by ``margin`` [m] on each side."""
        hx, hy = self.size[0] / 2 - margin, self.size[1] / 2 - margin
        return abs(x - self.center[0]) <= hx and abs(y - self.center[1]) <= hy


@dataclass(frozen=True)
class LocationSpec:
    """A navigation landmark (``stand_at``) and/or a placement region (``surface``)."""

    name: str
    class_name: str
    stand_at: tuple[float, float, float] | None = None  #: base pose x, y, yaw
    surface: SurfaceSpec | None = None
    reached_from: str | None = None  #: the landmark to stand at to reach this placement
    part_of: str | None = None  #: the enclosing location (placesetting_1 -> dining_table)
    behind: str | None = None  #: the door that must be open to reach it
    source: Source | None = None

    @property
    def is_landmark(self) -> bool:
        """Whether the robot can stand at this location."""
        return self.stand_at is not None

    @property
    def landmark(self) -> str:
        """The landmark the robot stands at to act on this location."""
        return self.name if self.stand_at is not None else str(self.reached_from)


@dataclass(frozen=True)
class AgentSpec:
    """The robot or a human in the world."""

    name: str
    kind: str  #: "robot" or "human"
    at: str | None
    pose: tuple[float, float, float] | None  #: x, y, yaw; None: stand at ``at``'s landmark
    hands: tuple[str, ...]
    knows: Mapping[str, str] = field(default_factory=dict)  #: a human's answers: object -> location
    source: Source | None = None


@dataclass(frozen=True)
class ObjectSpec:
    """An object as it is in the world: resting on a support at (x, y)."""

    name: str
    class_name: str
    on: str
    xy: tuple[float, float]
    yaw: float = 0.0
    particles: int = 0  #: poured contents (corn, oil): number of simulated particles
    source: Source | None = None
    #: colour of the particles (red, green, blue, alpha in 0..1); None: the simulator's grain colour
    particle_rgba: tuple[float, float, float, float] | None = None


@dataclass(frozen=True)
class WorldSpec:
    """Everything the simulator builds."""

    furniture: tuple[FurnitureSpec, ...]
    doors: tuple[DoorSpec, ...]
    locations: tuple[LocationSpec, ...]
    paths: tuple[tuple[str, str, float | None], ...]
    agents: tuple[AgentSpec, ...]
    objects: tuple[ObjectSpec, ...]

    def location(self, name: str) -> LocationSpec:
        """The location named ``name`` (the loader has checked every reference)."""
        return next(loc for loc in self.locations if loc.name == name)

    def object(self, name: str) -> ObjectSpec:
        """The world object named ``name``."""
        return next(obj for obj in self.objects if obj.name == name)

    def agent(self, name: str) -> AgentSpec:
        """The agent named ``name``."""
        return next(a for a in self.agents if a.name == name)

    def agent_pose(self, name: str) -> tuple[float, float, float]:
        """Where an agent stands: its explicit pose, or the landmark of its location."""
        agent = self.agent(name)
        if agent.pose is not None:
            return agent.pose
        stand = self.location(self.location(str(agent.at)).landmark).stand_at
        assert stand is not None  # checked by the loader
        return stand


@dataclass(frozen=True)
class BeliefObject:
    """An object the robot has seen before: where it believes it is, how long ago, how sure."""

    name: str
    class_name: str
    on: str
    xy: tuple[float, float]
    yaw: float
    seen_ago: float  #: [s] before the scenario's start time
    sigma: float  #: position standard deviation when it was seen [m]
    existence: float
    source: Source | None = None
    #: where its class was written: the belief's entry, or the world's object it takes the
    #: class from (in a variant, the variant's line that changed it)
    class_source: Source | None = None


@dataclass(frozen=True)
class ObservationSpec:
    """A past sighting, for the long-term memory's common places."""

    class_name: str
    instance: str
    on: str
    xy: tuple[float, float]
    time: float
    source: Source | None = None


@dataclass(frozen=True)
class RelationSpec:
    """A fact the robot was told before the start."""

    predicate: str
    args: tuple[str, ...]
    value: bool = True
    source: Source | None = None


@dataclass(frozen=True)
class BeliefSpec:
    """What the robot believes at the start."""

    time: float
    robot_at: str | None
    doors: Mapping[str, bool]
    objects: tuple[BeliefObject, ...]
    relations: tuple[RelationSpec, ...]
    observations: tuple[ObservationSpec, ...]


@dataclass(frozen=True)
class Scenario:
    """A loaded, checked scenario file."""

    name: str
    description: str
    source: str
    world: WorldSpec
    beliefs: BeliefSpec

    def support_height(self, location: str) -> float:
        """Height [m] of the surface objects rest on at ``location``; :class:`NoSurface` where
        the location has none."""
        loc = self.world.location(location)
        if loc.surface is None:
            raise NoSurface(location, (s.name for s in self.world.locations if s.surface is not None))
        return loc.surface.height
