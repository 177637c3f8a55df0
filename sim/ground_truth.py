"""The simulator's ground truth, computed from the physics state only (never from memory).

For each object: ``on`` (the support surface it rests on, found from contacts and
followed down through stacked objects), ``region`` (the most specific placement
location containing its centre), ``held_by`` (a hand whose two fingers both touch it),
``contains`` (ingredients whose particles lie inside an open container), ``position``
and ``class`` (from the simulator's object list); for each door: ``open`` (hinge angle
beyond a threshold) and its angle; the robot's true base pose, the hands, and the
scenario's locations with their classes and stand poses (what the verdict needs to
judge ``robotAt`` and quantified goals); where the world measures itself, each dirt
field's share wiped off (:mod:`sim.dirt`) and each stirred container's grain movement
(:mod:`sim.stirring`). This is what ``run --json`` reports as ``world``
and what tests judge the robot by.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass, field
from typing import Any

import mujoco
import numpy as np

from sim.dirt import dirt_fields
from sim.robot import HANDS, finger_joint_names
from sim.stirring import stir_trackers
from sim.world import DOOR_OPEN_THRESHOLD, HUMAN_HAND, KitchenWorld

__all__ = [
    "MIN_PARTICLES",
    "DirtTruth",
    "DoorTruth",
    "GroundTruth",
    "ObjectTruth",
    "StirTruth",
    "ground_truth",
]

logger = logging.getLogger(__name__)

#: Particles of an ingredient that must lie in a container for ``contains`` to hold.
MIN_PARTICLES = 3
FLOOR = "floor"


@dataclass(frozen=True)
class ObjectTruth:
    """One object's true state."""

    on: str | None
    region: str | None
    held_by: str | None
    contains: tuple[str, ...]
    position: tuple[float, float, float]
    upright: bool
    class_name: str = "object"  #: the class the simulator's object list gives it

    def to_dict(self) -> dict[str, Any]:
        """Plain data for JSON."""
        return {
            "on": self.on,
            "region": self.region,
            "held_by": self.held_by,
            "contains": list(self.contains),
            "position": list(self.position),
            "upright": self.upright,
            "class": self.class_name,
        }


@dataclass(frozen=True)
class DoorTruth:
    """One door's true state."""

    open: bool
    angle: float

    def to_dict(self) -> dict[str, Any]:
        """Plain data for JSON."""
        return {"open": self.open, "angle": self.angle}


@dataclass(frozen=True)
class DirtTruth:
    """The dirt on one location's surface (:mod:`sim.dirt`)."""

    spots: int
    removed: int
    share_removed: float
    area_removed: float  #: [m^2]

    def to_dict(self) -> dict[str, Any]:
        """Plain data for JSON."""
        return {
            "spots": self.spots,
            "removed": self.removed,
            "share_removed": self.share_removed,
            "area_removed": self.area_removed,
        }


@dataclass(frozen=True)
class StirTruth:
    """How the grains in one container moved relative to it since tracking began (:mod:`sim.stirring`)."""

    grains: int
    moved_share: float
    mean_path: float  #: [m]

    def to_dict(self) -> dict[str, Any]:
        """Plain data for JSON."""
        return {"grains": self.grains, "moved_share": self.moved_share, "mean_path": self.mean_path}


@dataclass(frozen=True)
class GroundTruth:
    """The world as it is at ``time``."""

    time: float
    objects: dict[str, ObjectTruth]
    doors: dict[str, DoorTruth]
    robot_pose: tuple[float, float, float]
    #: the scene's fixed facts the verdict judges against: location -> its class, stand
    #: pose (``stand_at``, None for a placement) and enclosing location; the hands
    #: (robot's and person's) and the robot agent's name
    locations: dict[str, dict[str, Any]] = field(default_factory=dict)
    hands: tuple[str, ...] = ()
    robot_name: str = "robot"
    dirt: dict[str, DirtTruth] = field(default_factory=dict)
    stirring: dict[str, StirTruth] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        """Plain data for JSON (``run --json``'s ``world``)."""
        return {
            "time": self.time,
            "objects": {n: o.to_dict() for n, o in self.objects.items()},
            "doors": {n: d.to_dict() for n, d in self.doors.items()},
            "robot": {"name": self.robot_name, "pose": list(self.robot_pose)},
            "hands": list(self.hands),
            "locations": {n: dict(v) for n, v in self.locations.items()},
            "dirt": {n: v.to_dict() for n, v in self.dirt.items()},
            "stirring": {n: v.to_dict() for n, v in self.stirring.items()},
        }


def _human_hand_geoms(world: KitchenWorld) -> set[int]:
    m = world.model
    bid = int(mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, HUMAN_HAND))
    return {g for g in range(m.ngeom) if int(m.geom_bodyid[g]) == bid} if bid >= 0 else set()


def _hand_pads(world: KitchenWorld) -> dict[str, tuple[int, int]]:
    m = world.model
    out = {}
    for hand in HANDS:
        ids = tuple(
            int(mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, f"{n}_pad")) for n in finger_joint_names(hand)
        )
        if all(i >= 0 for i in ids):
            out[hand] = (ids[0], ids[1])
    return out


def ground_truth(world: KitchenWorld, min_particles: int = MIN_PARTICLES) -> GroundTruth:
    """Compute the ground truth of ``world`` now."""
    m, d = world.model, world.data
    pads = _hand_pads(world)
    pad_hand = {g: hand for hand, ids in pads.items() for g in ids}
    cradle = _human_hand_geoms(world)
    in_human_hand: set[str] = set()
    touching: dict[str, set[str]] = {
        name: set() for name in world.objects
    }  # object -> supports/objects touched
    gripped: dict[str, dict[str, set[int]]] = {name: {} for name in world.objects}
    floor = int(mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "floor"))
    for i in range(d.ncon):
        c = d.contact[i]
        g1, g2 = int(c.geom1), int(c.geom2)
        for mine, other in ((g1, g2), (g2, g1)):
            owner = world.body_owner(int(m.geom_bodyid[mine]))
            if owner not in world.objects:
                continue
            if other in pad_hand:
                gripped[owner].setdefault(pad_hand[other], set()).add(other)
            elif other in cradle:
                in_human_hand.add(owner)
            elif other in world.surfaces:
                touching[owner].add(world.surfaces[other])
            elif other == floor:
                touching[owner].add(FLOOR)
            else:
                other_owner = world.body_owner(int(m.geom_bodyid[other]))
                if other_owner in world.objects and other_owner != owner:
                    touching[owner].add("object:" + other_owner)
                elif other in world.furniture_geoms:
                    touching[owner].add(world.furniture_geoms[other])
    held: dict[str, str | None] = {}
    for name in world.objects:
        held[name] = next((hand for hand, got in gripped[name].items() if len(got) == 2), None)
        if held[name] is None and name in in_human_hand:
            held[name] = HUMAN_HAND
    positions = {name: np.array(d.xpos[info.body_id]) for name, info in world.objects.items()}

    def support(name: str, depth: int = 0) -> str | None:
        if held[name] is not None or depth > 5:
            return None
        if not touching[name]:  # asleep (sleeping islands skip collision) or in the air
            touching[name] = _resting_on(world, name, positions)
        direct = [t for t in touching[name] if not t.startswith("object:")]
        if direct:
            return sorted(direct)[0]
        below = [t[7:] for t in touching[name] if t.startswith("object:")]
        below = [o for o in below if positions[o][2] < positions[name][2]]
        if below:
            return support(min(below, key=lambda o: positions[o][2]), depth + 1)
        return None

    objects: dict[str, ObjectTruth] = {}
    for name, info in world.objects.items():
        pos = positions[name]
        region = None
        if held[name] is None:
            inside = [r for r in world.regions.values() if r.contains(pos)]
            if inside:
                region = min(inside, key=lambda r: r.volume).name
        contains: tuple[str, ...] = ()
        if info.geometry.is_open_container:
            contains = _contents(world, name, min_particles)
        upright = _upright(world, name)
        objects[name] = ObjectTruth(
            support(name),
            region,
            held[name],
            contains,
            (float(pos[0]), float(pos[1]), float(pos[2])),
            upright,
            info.class_name,
        )
    doors = {
        name: DoorTruth(bool(d.qpos[info.qpos_adr] > DOOR_OPEN_THRESHOLD), float(d.qpos[info.qpos_adr]))
        for name, info in world.doors.items()
    }
    base = tuple(float(d.qpos[world.joint_qpos_adr(j)]) for j in ("base_x", "base_y", "base_yaw"))
    dirt = {
        n: DirtTruth(f.count, f.removed, f.share_removed, f.area_removed)
        for n, f in dirt_fields(world).items()
    }
    stirring = {n: StirTruth(t.grains, t.moved_share, t.mean_path) for n, t in stir_trackers(world).items()}
    return GroundTruth(
        world.time, objects, doors, (base[0], base[1], base[2]), *_scene_facts(world), dirt, stirring
    )


def _scene_facts(world: KitchenWorld) -> tuple[dict[str, dict[str, Any]], tuple[str, ...], str]:
    """The scenario's locations (class, stand pose, enclosing location), the hands and the robot's
    name: fixed facts of the world, read from the scenario the simulator was built from."""
    spec = world.world
    locations = {
        loc.name: {
            "class": loc.class_name,
            "stand_at": list(loc.stand_at) if loc.stand_at is not None else None,
            "part_of": loc.part_of,
        }
        for loc in spec.locations
    }
    robot = next((a for a in spec.agents if a.kind == "robot"), None)
    hands = tuple(HANDS) + ((HUMAN_HAND,) if _has_human_hand(world) else ())
    return locations, hands, robot.name if robot is not None else "robot"


def _has_human_hand(world: KitchenWorld) -> bool:
    return int(mujoco.mj_name2id(world.model, mujoco.mjtObj.mjOBJ_BODY, HUMAN_HAND)) >= 0


def _upright(world: KitchenWorld, name: str, tolerance_deg: float = 20.0) -> bool:
    """Whether an object stands as it is meant to rest (its place orientation, any heading)."""
    info = world.objects[name]
    body = np.array(world.data.xmat[info.body_id]).reshape(3, 3)
    place = np.zeros(9)
    mujoco.mju_quat2Mat(place, np.asarray(info.geometry.place_quat, dtype=float))
    rest = body @ place.reshape(3, 3).T
    return bool(rest[2, 2] > math.cos(math.radians(tolerance_deg)))


def _bottom(world: KitchenWorld, name: str, pos: np.ndarray) -> float:
    g = world.objects[name].geometry
    half = g.rest_half_height() if _upright(world, name) else min(g.radius, g.height / 2)
    return float(pos[2] - half)


def _resting_on(
    world: KitchenWorld, name: str, positions: dict[str, np.ndarray], tol: float = 0.015
) -> set[str]:
    """Supports found from geometry alone: the surface (or object top) just under the object's bottom."""
    pos = positions[name]
    bottom = _bottom(world, name, pos)
    out: set[str] = set()
    for region in world.regions.values():
        if region.support != region.name:
            continue
        top = region.center[2] - region.half_extents[2] + 0.02
        if abs(bottom - top) < tol and all(
            abs(pos[i] - region.center[i]) <= region.half_extents[i] for i in range(2)
        ):
            out.add(region.name)
    if abs(bottom) < tol:
        out.add(FLOOR)
    for other, opos in positions.items():
        if other == name:
            continue
        g = world.objects[other].geometry
        if (
            abs(bottom - (opos[2] + g.rest_half_height())) < tol
            and math.hypot(*(pos[:2] - opos[:2])) < g.radius
        ):
            out.add("object:" + other)
    return out


def particles_inside(world: KitchenWorld, container: str) -> dict[str, int]:
    """How many particles of each ingredient lie inside the open container ``container``."""
    info = world.object_info(container)
    d = world.data
    center = np.array(d.xpos[info.body_id])
    rot = np.array(d.xmat[info.body_id]).reshape(3, 3)
    r, h = info.geometry.dims[0], info.geometry.dims[1]
    counts: dict[str, int] = {}
    for source in world.objects.values():
        for bid in source.particle_body_ids:
            local = rot.T @ (np.array(d.xpos[bid]) - center)
            if math.hypot(local[0], local[1]) < r and -h < local[2] < h + 0.01:
                counts[source.name] = counts.get(source.name, 0) + 1
    return counts


def _contents(world: KitchenWorld, container: str, min_particles: int) -> tuple[str, ...]:
    counts = particles_inside(world, container)
    return tuple(sorted(n for n, k in counts.items() if k >= min_particles))
