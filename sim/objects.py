"""Shapes and masses of the simulated objects, and how each becomes MuJoCo geoms.

Sizes and masses come from the prior knowledge's object models when a library is given
(``knowledge.prior.ObjectModelLibrary``: the robot and the simulator then agree on what a
mug is); classes the library lacks fall back to the table here, which holds measured
sizes of ordinary kitchen objects. Open containers (bowls, the corn can, the oil bottle)
are built hollow from a disc and a ring of wall boxes so that particles can sit in them
and pour out over the rim; the narrow ones (the can, the bottle), which a hand holds around
the body, also get a solid grip shell for everything but the particles.
"""

from __future__ import annotations

import functools
import logging
import math
from dataclasses import dataclass
from typing import Any, Protocol

import mujoco
import numpy as np

from sim.errors import UnknownGeometryKind

__all__ = [
    "FALLBACK_GEOMETRY",
    "GRIP_SHELL_MAX_RADIUS",
    "INNER_CONAFFINITY",
    "INNER_CONTYPE",
    "PARTICLE_CONAFFINITY",
    "PARTICLE_CONTYPE",
    "PARTICLE_DENSITY",
    "PARTICLE_MASS",
    "PARTICLE_RADIUS",
    "PARTICLE_RADIUS_MIN",
    "ROLLING_FRICTION",
    "SHELL_CONAFFINITY",
    "SHELL_CONTYPE",
    "SHELL_GEOM_GROUP",
    "ModelSource",
    "ObjectGeometry",
    "add_object_geoms",
    "colour_word",
    "default_models",
    "geometry_for",
]

logger = logging.getLogger(__name__)

#: [m] radius of a poured particle: a 2 cm grain stands for a few corn kernels or a gulp of oil.
#: Few large grains instead of many small ones: a held can's island costs about its particle count
#: in contacts and six dofs per particle, and the pour's speed is set by that island (12 grains
#: of 1 cm pour at about twice the real-time factor of 24 grains of 7.5 mm).
PARTICLE_RADIUS = 0.01
PARTICLE_RADIUS_MIN = 0.0075  #: [m] smallest grain: used when a scenario asks for more than fit at full size
PARTICLE_DENSITY = 1100.0  #: [kg/m^3] between oil and wet corn
PARTICLE_MASS = PARTICLE_DENSITY * 4.0 / 3.0 * math.pi * PARTICLE_RADIUS**3  #: [kg] of a full-size grain
WALL = 0.004  #: [m] wall thickness of hollow containers
#: Containers up to this radius [m] are held around their body, not by the rim: they get a grip shell.
GRIP_SHELL_MAX_RADIUS = 0.06

# Collision layers (MuJoCo's contype/conaffinity bits; two geoms touch when either one's contype
# shares a bit with the other's conaffinity). Everything else in the world is 1/1 and the robot 2/1.
# A narrow container's wall ring and bottom disc (its inner layer) touch only grains; a solid
# cylinder around it (its grip shell) touches everything but grains. Fingers, tables and other
# objects then meet one convex shape instead of a ring of twelve boxes: a held can was 16 of a
# pour's 35 contacts and 64 of its 99 constraint rows, and box-box pairs are the dearest to collide.
PARTICLE_CONTYPE = 4
PARTICLE_CONAFFINITY = 1 | 2 | 4  #: grains touch the world, the robot and the inner layers
INNER_CONTYPE = 4
INNER_CONAFFINITY = 4
SHELL_CONTYPE = 8
SHELL_CONAFFINITY = 1 | 2 | 8  #: the world, the robot and other shells, never a grain
SHELL_GEOM_GROUP = 3  #: not drawn: the walls show where the shell is
FRICTION = (1.0, 0.01, 0.001)
ROLLING_FRICTION = 0.01  #: [m] of round objects that lie on their side (the whisk)


def _world_up_in_object_axes(quat: tuple[float, float, float, float] | np.ndarray) -> np.ndarray:
    """World z expressed in the axes of an object turned by ``quat`` (w, x, y, z)."""
    mat = np.zeros(9)
    mujoco.mju_quat2Mat(mat, np.asarray(quat, dtype=float))
    return mat.reshape(3, 3)[2]


@dataclass(frozen=True)
class ObjectGeometry:
    """One object's collision shape.

    kind: ``box`` (dims: half extents), ``cylinder`` (radius, half height), ``capsule``
    (radius, half length, lying along x), ``open_cylinder`` (radius, half height: a cup,
    can or bowl without a lid). ``height`` is the full standing height [m].
    """

    kind: str
    dims: tuple[float, ...]
    mass: float  #: [kg] of the empty object
    rgba: tuple[float, float, float, float] = (0.7, 0.7, 0.7, 1.0)
    place_quat: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0)  #: resting orientation (w, x, y, z)

    def rest_half_height(self) -> float:
        """Half the vertical extent [m] of the object resting in its place orientation."""
        return self.half_height(self.place_quat)

    def half_height(self, quat: tuple[float, float, float, float] | np.ndarray) -> float:
        """Half the vertical extent [m] of the object turned by ``quat`` (w, x, y, z)."""
        rz = _world_up_in_object_axes(quat)
        if self.kind == "box":
            return float(sum(abs(rz[i]) * self.dims[i] for i in range(3)))
        if self.kind == "capsule":
            r, half = self.dims
            return float(abs(rz[0]) * half + r)
        r, h = self.dims
        return float(abs(rz[2]) * h + math.sqrt(max(0.0, 1.0 - rz[2] ** 2)) * r)

    @property
    def height(self) -> float:
        """Full height of the object resting upright [m]."""
        if self.kind == "box":
            return 2.0 * self.dims[2]
        if self.kind == "capsule":
            return 2.0 * self.dims[0]
        return 2.0 * self.dims[1]

    @property
    def radius(self) -> float:
        """Horizontal half-width [m] (radius for round objects)."""
        if self.kind == "box":
            return max(self.dims[0], self.dims[1])
        if self.kind == "capsule":
            return self.dims[1] + self.dims[0]
        return self.dims[0]

    @property
    def rolls(self) -> bool:
        """Whether the object rests on a round side: a capsule, or a cylinder placed lying."""
        if self.kind == "capsule":
            return True
        if self.kind not in ("cylinder", "open_cylinder"):
            return False
        # the axis (object z) lies closer to the floor than upright
        return abs(float(_world_up_in_object_axes(self.place_quat)[2])) < 0.5

    @property
    def is_open_container(self) -> bool:
        """Whether particles can lie inside (and pour out)."""
        return self.kind == "open_cylinder"


#: Sizes of real kitchen objects [m, kg], by ontology class.
FALLBACK_GEOMETRY: dict[str, ObjectGeometry] = {
    "mug": ObjectGeometry("cylinder", (0.04, 0.05), 0.30, (0.8, 0.8, 0.8, 1.0)),
    "cup": ObjectGeometry("cylinder", (0.04, 0.05), 0.25, (0.8, 0.8, 0.8, 1.0)),
    "plate": ObjectGeometry("cylinder", (0.12, 0.01), 0.45, (0.95, 0.95, 0.92, 1.0)),
    "bowl": ObjectGeometry("open_cylinder", (0.12, 0.045), 0.50, (0.9, 0.85, 0.6, 1.0)),
    "sponge": ObjectGeometry("box", (0.05, 0.035, 0.015), 0.02, (0.95, 0.85, 0.2, 1.0)),
    "whisk": ObjectGeometry("capsule", (0.025, 0.12), 0.10, (0.7, 0.7, 0.75, 1.0)),
    "orange_juice_carton": ObjectGeometry("box", (0.035, 0.035, 0.1), 1.05, (1.0, 0.6, 0.1, 1.0)),
    "milk_carton": ObjectGeometry("box", (0.035, 0.035, 0.1), 1.03, (0.95, 0.95, 1.0, 1.0)),
    "can_of_corn": ObjectGeometry("open_cylinder", (0.037, 0.055), 0.06, (0.2, 0.6, 0.25, 1.0)),
    "cooking_oil_bottle": ObjectGeometry("open_cylinder", (0.034, 0.09), 0.12, (0.85, 0.8, 0.3, 1.0)),
}

_COLOURS = {
    "red": (0.85, 0.15, 0.15, 1.0),
    "green": (0.15, 0.7, 0.25, 1.0),
    "blue": (0.15, 0.3, 0.85, 1.0),
}


def colour_word(rgba: tuple[float, float, float, float]) -> str | None:
    """The colour word an object is painted in (``red`` for ``red_cup``'s rgba), else None.

    The recognizer's colour: instances painted from the palette report their colour; an
    object in its class's own colour (a white plate) has none to tell it from another.
    """
    for word, colour in _COLOURS.items():
        if tuple(rgba) == colour:
            return word
    return None


class ModelSource(Protocol):
    """What the builder needs of ``knowledge.prior.ObjectModelLibrary``."""

    def has(self, class_name: str) -> bool: ...

    def get(self, class_name: str) -> Any: ...


def _from_model(model: Any, fallback: ObjectGeometry | None) -> ObjectGeometry | None:
    shape = getattr(model, "shape", None)
    mass = float(getattr(model, "mass", 0.0) or 0.0)
    if shape is None or mass <= 0.0:
        return None
    quat = tuple(float(v) for v in getattr(model, "place_orientation", (1.0, 0.0, 0.0, 0.0)))
    place = (quat[0], quat[1], quat[2], quat[3])
    size = tuple(float(v) for v in shape.size)
    if shape.kind == "box" and len(size) == 3:
        return ObjectGeometry("box", size, mass, place_quat=place)
    if shape.kind == "cylinder" and len(size) == 2:
        kind = "open_cylinder" if fallback is not None and fallback.is_open_container else "cylinder"
        return ObjectGeometry(kind, size, mass, place_quat=place)
    if shape.kind == "sphere" and len(size) == 1:
        return ObjectGeometry("cylinder", (size[0], size[0]), mass, place_quat=place)
    if fallback is not None:  # a mesh: our primitive of the same class, at the model's mass
        return ObjectGeometry(fallback.kind, fallback.dims, mass, place_quat=place)
    if getattr(model, "size", None) is not None:
        sx, sy, sz = (float(v) for v in model.size)
        return ObjectGeometry("box", (sx / 2, sy / 2, sz / 2), mass, place_quat=place)
    return None


@functools.lru_cache(maxsize=1)
def default_models() -> ModelSource | None:
    """The prior knowledge's object models (``knowledge/data/object_models.yaml``), or None if unreadable.

    Read once per process: the library is immutable, and parsing its YAML is a good part of a build.
    """
    try:
        from knowledge.prior.object_models import ObjectModelLibrary

        return ObjectModelLibrary.load()
    except Exception as exc:  # a broken or missing library must not stop the simulator
        logger.warning("object models unavailable (%s); using sim.objects.FALLBACK_GEOMETRY", exc)
        return None


def geometry_for(name: str, class_name: str, models: ModelSource | None = None) -> ObjectGeometry | None:
    """The collision shape of object ``name`` of ``class_name``; None when nothing is known.

    The prior knowledge's model wins; the colour comes from the instance name (``red_cup``).
    """
    fallback = FALLBACK_GEOMETRY.get(class_name)
    geometry: ObjectGeometry | None = None
    if models is not None and models.has(class_name):
        geometry = _from_model(models.get(class_name), fallback)
    if geometry is None:
        geometry = fallback
    if geometry is None:
        return None
    rgba = fallback.rgba if fallback is not None else geometry.rgba
    for word, colour in _COLOURS.items():
        if name.startswith(word):
            rgba = colour
    return ObjectGeometry(geometry.kind, geometry.dims, geometry.mass, rgba, geometry.place_quat)


def add_object_geoms(body: mujoco.MjsBody, name: str, geometry: ObjectGeometry) -> None:
    """Add the collision geoms of an object to ``body`` (origin at the object's centre)."""
    rgba = list(geometry.rgba)
    common: dict[str, Any] = {"rgba": rgba, "friction": list(FRICTION), "condim": 4}
    if geometry.rolls:
        # A round object on its side rolls on for as long as nothing stops it: nudged by a
        # finger as the hand withdrew, the placed whisk rolled 30 cm along the counter and off
        # its end. A real whisk's wire head and handle do not roll; rolling friction (condim 6)
        # stands for them.
        common.update(condim=6, friction=[FRICTION[0], FRICTION[1], ROLLING_FRICTION])
    kind = geometry.kind
    if kind == "box":
        body.add_geom(
            name=f"{name}_geom",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=list(geometry.dims),
            mass=geometry.mass,
            **common,
        )
    elif kind == "cylinder":
        r, h = geometry.dims
        body.add_geom(
            name=f"{name}_geom",
            type=mujoco.mjtGeom.mjGEOM_CYLINDER,
            size=[r, h, 0.0],
            mass=geometry.mass,
            **common,
        )
    elif kind == "capsule":
        r, half = geometry.dims
        body.add_geom(
            name=f"{name}_geom",
            type=mujoco.mjtGeom.mjGEOM_CAPSULE,
            fromto=[-half, 0, 0, half, 0, 0],
            size=[r, 0.0, 0.0],
            mass=geometry.mass,
            **common,
        )
    elif kind == "open_cylinder":
        r, h = geometry.dims
        shelled = r <= GRIP_SHELL_MAX_RADIUS
        if shelled:
            shell = body.add_geom(
                name=f"{name}_shell",
                type=mujoco.mjtGeom.mjGEOM_CYLINDER,
                size=[r, h, 0.0],
                density=0.0,
                **common,
            )
            shell.contype, shell.conaffinity, shell.group = SHELL_CONTYPE, SHELL_CONAFFINITY, SHELL_GEOM_GROUP
            common["contype"], common["conaffinity"] = INNER_CONTYPE, INNER_CONAFFINITY
        n_walls = 12 if shelled else 16
        wall_mass = 0.7 * geometry.mass / n_walls
        body.add_geom(
            name=f"{name}_geom",
            type=mujoco.mjtGeom.mjGEOM_CYLINDER,
            size=[r, WALL, 0.0],
            pos=[0.0, 0.0, -h + WALL],
            mass=0.3 * geometry.mass,
            **common,
        )
        half_width = r * math.tan(math.pi / n_walls) + 0.001
        # Walls stand on the bottom disc, not on the table: only the disc touches the support,
        # which keeps a resting container at a few contacts instead of dozens.
        wall_bottom = -h + WALL
        wall_half = (h - wall_bottom) / 2
        wall_z = (h + wall_bottom) / 2
        for i in range(n_walls):
            a = 2.0 * math.pi * i / n_walls
            body.add_geom(
                name=f"{name}_wall{i}",
                type=mujoco.mjtGeom.mjGEOM_BOX,
                size=[WALL, half_width, wall_half],
                pos=[(r - WALL) * math.cos(a), (r - WALL) * math.sin(a), wall_z],
                quat=[math.cos(a / 2), 0.0, 0.0, math.sin(a / 2)],
                mass=wall_mass,
                **common,
            )
    else:  # pragma: no cover - the table above only holds the kinds handled here
        raise UnknownGeometryKind(
            f"object {name!r}: no shape is built for geometry kind {kind!r}; "
            "known: box, cylinder, capsule, open_cylinder"
        )
