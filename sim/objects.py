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
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType
from typing import Any

import mujoco
import numpy as np

from sim.errors import SceneError, UnknownGeometryKind

__all__ = [
    "GEOMETRY_FILE",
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
    "ObjectGeometry",
    "add_object_geoms",
    "colour_word",
    "default_geometry",
    "geometry_for",
    "load_geometry",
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


#: The simulator's geometry of each object class (``sim/object_geometry.yaml``).
GEOMETRY_FILE = Path(__file__).with_name("object_geometry.yaml")

_KINDS_DIMS = {"box": 3, "cylinder": 2, "open_cylinder": 2, "capsule": 2}


def _numbers(value: Any, n: int, where: str) -> tuple[float, ...]:
    if not isinstance(value, list) or len(value) != n or not all(isinstance(v, int | float) for v in value):
        raise SceneError(f"{GEOMETRY_FILE.name}: {where} must be a list of {n} numbers, got {value!r}")
    return tuple(float(v) for v in value)


def load_geometry(text: str) -> dict[str, ObjectGeometry]:
    """The class -> geometry table of an ``object_geometry.yaml`` text.

    Raises:
        SceneError: naming the class and field that is not valid.
    """
    import yaml

    from knowledge.prior.yaml_loading import describe_yaml_error, safe_load_unique

    try:
        data = safe_load_unique(text)
    except yaml.YAMLError as exc:
        raise SceneError(f"{GEOMETRY_FILE.name}: {describe_yaml_error(exc)}") from None
    classes = data.get("classes") if isinstance(data, dict) else None
    if not isinstance(classes, dict):
        raise SceneError(f"{GEOMETRY_FILE.name}: needs a mapping 'classes' of class -> geometry")
    table: dict[str, ObjectGeometry] = {}
    for name, entry in classes.items():
        where = f"classes.{name}"
        if not isinstance(entry, dict):
            raise SceneError(f"{GEOMETRY_FILE.name}: {where} must be a mapping")
        kind = entry.get("kind")
        if kind not in _KINDS_DIMS:
            raise SceneError(
                f"{GEOMETRY_FILE.name}: {where}.kind is {kind!r}; one of {', '.join(_KINDS_DIMS)}"
            )
        mass = entry.get("mass")
        if not isinstance(mass, int | float) or not mass > 0:
            raise SceneError(f"{GEOMETRY_FILE.name}: {where}.mass must be a number above 0, got {mass!r}")
        rgba = _numbers(entry.get("rgba", [0.7, 0.7, 0.7, 1.0]), 4, f"{where}.rgba")
        quat = _numbers(entry.get("place_quat", [1.0, 0.0, 0.0, 0.0]), 4, f"{where}.place_quat")
        table[str(name)] = ObjectGeometry(
            str(kind),
            _numbers(entry.get("dims"), _KINDS_DIMS[str(kind)], f"{where}.dims"),
            float(mass),
            (rgba[0], rgba[1], rgba[2], rgba[3]),
            (quat[0], quat[1], quat[2], quat[3]),
        )
    return table


@functools.lru_cache(maxsize=1)
def default_geometry() -> Mapping[str, ObjectGeometry]:
    """The simulator's own geometry table (:data:`GEOMETRY_FILE`), read once per process.

    The robot's prior knowledge is never the simulator's source: the world may hold
    objects the robot has no model for, or models wrongly.
    """
    return MappingProxyType(load_geometry(GEOMETRY_FILE.read_text(encoding="utf-8")))


def geometry_for(
    name: str, class_name: str, table: Mapping[str, ObjectGeometry] | None = None
) -> ObjectGeometry | None:
    """The collision shape of object ``name`` of ``class_name``; None when the table has no such class.

    The colour is the class's, unless the instance's name starts with a palette colour
    (``red_cup``).
    """
    geometry = (default_geometry() if table is None else table).get(class_name)
    if geometry is None:
        return None
    rgba = geometry.rgba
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
