"""What the robot knows about handling each object class: shape, mass, grasps, placing.

The models are hand-made prior knowledge (dissertation §2.4.1: "mesh, grasp definitions,
place orientation, motion model" per class), kept in ``knowledge/data/object_models.yaml``
rather than in the OWL store, because they are numbers the simulator and the skills read
directly. Each model belongs to an ontology class; :meth:`ObjectModelLibrary.get` falls
back to the nearest ancestor that has a model, so a class added below ``cup`` (say
``red_cup``) is handled like a cup until it gets its own entry.

Units: metres, kilograms; quaternions (w, x, y, z); vectors in the object frame (z up,
origin at the centre of the bounding box).
"""

from __future__ import annotations

import dataclasses
import logging
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import yaml

from knowledge.errors import KnowledgeError, UnknownEntity
from knowledge.prior.errors import ObjectModelError
from knowledge.prior.yaml_loading import describe_yaml_error, safe_load_unique

logger = logging.getLogger(__name__)

__all__ = [
    "DEFAULT_OBJECT_MODELS",
    "HANDS",
    "MOTION_MODELS",
    "SHAPE_KINDS",
    "ContentsModel",
    "GraspDefinition",
    "ObjectModel",
    "ObjectModelLibrary",
    "Shape",
    "load_object_models",
]

DEFAULT_OBJECT_MODELS = Path(__file__).resolve().parent.parent / "data" / "object_models.yaml"

ShapeKind = Literal["box", "cylinder", "sphere", "mesh"]
SHAPE_KINDS: tuple[str, ...] = ("box", "cylinder", "sphere", "mesh")
HANDS: tuple[str, ...] = ("left", "right")
MOTION_MODELS: tuple[str, ...] = ("static", "attached", "robot_hand")
_SIZE_LEN = {"box": 3, "cylinder": 2, "sphere": 1, "mesh": 3}
_MAX_OPENING = 0.3  # [m]; no hand of ours opens wider


@dataclass(frozen=True)
class Shape:
    """Collision shape: ``size`` is half extents (box), (radius, half height) (cylinder),
    (radius,) (sphere) or the half extents of the mesh's bounding box (mesh) [m].
    ``mesh`` is the path of a trimesh-loadable file for ``kind == "mesh"``.
    """

    kind: ShapeKind
    size: tuple[float, ...]
    mesh: str | None = None

    def extents(self) -> tuple[float, float, float]:
        """Full extents of the bounding box (x, y, z) [m]."""
        if self.kind == "box" or self.kind == "mesh":
            return (2 * self.size[0], 2 * self.size[1], 2 * self.size[2])
        if self.kind == "cylinder":
            return (2 * self.size[0], 2 * self.size[0], 2 * self.size[1])
        return (2 * self.size[0],) * 3


@dataclass(frozen=True)
class GraspDefinition:
    """One way to grasp with one hand.

    Attributes:
        hand: ``"left"`` or ``"right"``.
        approach: unit direction the gripper moves along to close in (object frame).
        pregrasp_offset: distance back along ``approach`` where the approach starts [m].
        opening: gripper opening before closing [m].
        grasp_point: where the fingers close, in the object frame [m].
    """

    hand: str
    approach: tuple[float, float, float]
    pregrasp_offset: float
    opening: float
    grasp_point: tuple[float, float, float]

    def pregrasp_point(self) -> tuple[float, float, float]:
        """Where the approach starts: ``grasp_point - pregrasp_offset * approach`` [m]."""
        return tuple(
            g - self.pregrasp_offset * a for g, a in zip(self.grasp_point, self.approach, strict=True)
        )  # type: ignore[return-value]


@dataclass(frozen=True)
class ContentsModel:
    """What a container of pourable contents weighs, so that the robot can weigh them.

    Attributes:
        empty_mass: [kg] the container without its contents.
        portion_mass: [kg] one pourable portion (a grain of corn, a gulp of oil): a weight
            change divided by it is a count of portions.
    """

    empty_mass: float
    portion_mass: float


@dataclass(frozen=True)
class ObjectModel:
    """Shape, mass, grasps, place orientation, default motion model and, for containers of
    pourable contents, their weights (``contents``) of a class."""

    class_name: str
    shape: Shape
    mass: float
    grasps: tuple[GraspDefinition, ...]
    place_orientation: tuple[float, float, float, float]
    motion_model: str
    size: tuple[float, float, float]
    contents: ContentsModel | None = None

    @property
    def placed_height(self) -> float:
        """Height [m] of the model's box set down in its place orientation (a whisk lies:
        6 cm, not its 28 cm length)."""
        w, x, y, z = self.place_orientation
        up = (2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y))  # the rotation's z row
        return sum(abs(u) * float(extent) for u, extent in zip(up, self.size, strict=True))

    def grasps_for(self, hand: str) -> tuple[GraspDefinition, ...]:
        """The grasps defined for ``hand`` (``"left"``/``"right"``)."""
        side = _hand_side(hand)
        return tuple(g for g in self.grasps if g.hand == side)


def _hand_side(hand: str) -> str:
    side = hand[: -len("_hand")] if hand.endswith("_hand") else hand
    if side not in HANDS:
        raise KnowledgeError(f"hand {hand!r} is not one of {list(HANDS)} (or left_hand/right_hand)")
    return side


class ObjectModelLibrary:
    """Object models by class, with fallback to the nearest modelled ancestor.

    Args:
        models: models by class name.
        ancestors: nearest-first superclasses of a class (``Ontology.ancestors``); without
            it there is no fallback. It may raise ``UnknownClass`` for unknown classes.
    """

    def __init__(
        self,
        models: Mapping[str, ObjectModel],
        ancestors: Callable[[str], Sequence[str]] | None = None,
    ) -> None:
        self._models = dict(models)
        self._ancestors = ancestors
        self._resolved: dict[str, str | None] = {}

    @classmethod
    def load(
        cls,
        path: Path | str = DEFAULT_OBJECT_MODELS,
        ancestors: Callable[[str], Sequence[str]] | None = None,
        classes: Callable[[str], str] | None = None,
    ) -> ObjectModelLibrary:
        """Load a YAML file (see :func:`load_object_models`)."""
        return cls(load_object_models(path, classes), ancestors)

    def model_class(self, class_name: str) -> str | None:
        """The class whose model ``class_name`` uses: itself, its nearest modelled ancestor, or None."""
        if class_name in self._models:
            return class_name
        if class_name in self._resolved:
            return self._resolved[class_name]
        found: str | None = None
        if self._ancestors is not None:
            try:
                found = next((a for a in self._ancestors(class_name) if a in self._models), None)
            except KnowledgeError:
                found = None
        self._resolved[class_name] = found
        return found

    def get(self, class_name: str) -> ObjectModel:
        """The model of ``class_name`` (an ancestor's, relabelled, if it has none of its own).

        Raises:
            UnknownEntity: neither the class nor an ancestor has a model (segment "object model").
        """
        source = self.model_class(class_name)
        if source is None:
            raise UnknownEntity(class_name, "object model", self._models)
        model = self._models[source]
        return model if source == class_name else dataclasses.replace(model, class_name=class_name)

    def has(self, class_name: str) -> bool:
        """Whether :meth:`get` finds a model."""
        return self.model_class(class_name) is not None

    def handleable_classes(self) -> tuple[str, ...]:
        """Classes with a model of their own, sorted."""
        return tuple(sorted(self._models))

    def grasp(self, class_name: str, hand: str) -> GraspDefinition | None:
        """The preferred (first listed) grasp of ``class_name`` for ``hand``, or None."""
        if not self.has(class_name):
            return None
        grasps = self.get(class_name).grasps_for(hand)
        return grasps[0] if grasps else None


# -- loading --------------------------------------------------------------------------


class _Reader:
    """Validating accessors that report the file and the field of a bad value."""

    def __init__(self, source: str) -> None:
        self.source = source

    def fail(self, field: str, message: str) -> ObjectModelError:
        return ObjectModelError(self.source, field, message)

    def mapping(self, value: Any, field: str, keys: set[str], required: set[str]) -> Mapping[str, Any]:
        if not isinstance(value, Mapping):
            raise self.fail(field, f"expected a mapping, got {type(value).__name__}")
        unknown = sorted(set(value) - keys)
        if unknown:
            raise self.fail(f"{field}.{unknown[0]}", f"unknown field; valid fields: {sorted(keys)}")
        missing = sorted(required - set(value))
        if missing:
            raise self.fail(f"{field}.{missing[0]}", "missing")
        return value

    def number(
        self, value: Any, field: str, *, positive: bool = False, minimum: float | None = None
    ) -> float:
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise self.fail(field, f"expected a number, got {value!r}")
        out = float(value)
        if not math.isfinite(out):
            raise self.fail(field, f"{out} is not finite")
        if positive and out <= 0.0:
            raise self.fail(field, f"must be positive, got {out}")
        if minimum is not None and out < minimum:
            raise self.fail(field, f"must be at least {minimum}, got {out}")
        return out

    def vector(self, value: Any, field: str, length: int, *, positive: bool = False) -> tuple[float, ...]:
        if not isinstance(value, list) or len(value) != length:
            raise self.fail(field, f"expected a list of {length} numbers, got {value!r}")
        return tuple(self.number(v, f"{field}[{i}]", positive=positive) for i, v in enumerate(value))

    def choice(self, value: Any, field: str, choices: Sequence[str]) -> str:
        if value not in choices:
            raise self.fail(field, f"{value!r} is not one of {list(choices)}")
        return str(value)


def _unit(reader: _Reader, v: tuple[float, ...], field: str, tolerance: float) -> tuple[float, ...]:
    norm = math.sqrt(sum(x * x for x in v))
    if abs(norm - 1.0) > tolerance:
        raise reader.fail(field, f"{list(v)} has length {norm:.4f}; it must be a unit vector")
    return tuple(x / norm for x in v)


def _shape(reader: _Reader, data: Any, field: str, base: Path) -> Shape:
    m = reader.mapping(data, field, {"kind", "size", "mesh"}, {"kind"})
    kind = reader.choice(m["kind"], f"{field}.kind", SHAPE_KINDS)
    if kind == "mesh":
        if "mesh" not in m or not isinstance(m["mesh"], str):
            raise reader.fail(f"{field}.mesh", "a mesh shape needs the path of a mesh file")
        path = (base / m["mesh"]).resolve()
        if not path.is_file():
            raise reader.fail(f"{field}.mesh", f"no mesh file at {path}")
        if "size" in m:
            size = reader.vector(m["size"], f"{field}.size", 3, positive=True)
        else:
            size = _mesh_half_extents(reader, path, f"{field}.mesh")
        return Shape("mesh", size, str(path))
    if "mesh" in m:
        raise reader.fail(f"{field}.mesh", f"only a mesh shape takes a mesh file, not a {kind}")
    if "size" not in m:
        raise reader.fail(f"{field}.size", "missing")
    size = reader.vector(m["size"], f"{field}.size", _SIZE_LEN[kind], positive=True)
    return Shape(kind, size)  # type: ignore[arg-type]


def _mesh_half_extents(reader: _Reader, path: Path, field: str) -> tuple[float, ...]:
    import trimesh

    try:
        mesh = trimesh.load(str(path), force="mesh")
    except Exception as exc:  # trimesh raises many types for unreadable files
        raise reader.fail(field, f"trimesh cannot load {path}: {exc}") from exc
    extents = [float(e) / 2.0 for e in mesh.extents]
    if not all(e > 0.0 for e in extents):
        raise reader.fail(field, f"mesh {path} has an empty bounding box")
    return tuple(extents)


def _grasp(reader: _Reader, data: Any, field: str) -> GraspDefinition:
    keys = {"hand", "approach", "pregrasp_offset", "opening", "grasp_point"}
    m = reader.mapping(data, field, keys, keys)
    opening = reader.number(m["opening"], f"{field}.opening", positive=True)
    if opening > _MAX_OPENING:
        raise reader.fail(f"{field}.opening", f"{opening} m is wider than any hand opens ({_MAX_OPENING} m)")
    approach = _unit(reader, reader.vector(m["approach"], f"{field}.approach", 3), f"{field}.approach", 1e-3)
    return GraspDefinition(
        hand=reader.choice(m["hand"], f"{field}.hand", HANDS),
        approach=approach,  # type: ignore[arg-type]
        pregrasp_offset=reader.number(m["pregrasp_offset"], f"{field}.pregrasp_offset", minimum=0.0),
        opening=opening,
        grasp_point=reader.vector(m["grasp_point"], f"{field}.grasp_point", 3),  # type: ignore[arg-type]
    )


def _contents(reader: _Reader, data: Any, field: str, mass: float) -> ContentsModel:
    keys = {"empty_mass", "portion_mass"}
    m = reader.mapping(data, field, keys, keys)
    empty = reader.number(m["empty_mass"], f"{field}.empty_mass", positive=True)
    portion = reader.number(m["portion_mass"], f"{field}.portion_mass", positive=True)
    if empty > mass:
        raise reader.fail(
            f"{field}.empty_mass", f"{empty} kg is more than the full container's mass {mass} kg"
        )
    if portion > mass - empty + 1e-9 and mass > empty:
        raise reader.fail(
            f"{field}.portion_mass", f"{portion} kg is more than all the contents ({mass - empty:.4f} kg)"
        )
    return ContentsModel(empty, portion)


def load_object_models(
    path: Path | str = DEFAULT_OBJECT_MODELS, classes: Callable[[str], str] | None = None
) -> dict[str, ObjectModel]:
    """Read and validate an object-model YAML file.

    Format: ``defaults`` (``motion_model``, ``place_orientation``) and ``models``, a
    mapping from class name to ``shape`` (``kind``, ``size`` or ``mesh``), ``mass``,
    ``grasps`` (list of ``hand``, ``approach``, ``pregrasp_offset``, ``opening``,
    ``grasp_point``), optional ``place_orientation``, ``motion_model`` and ``contents``
    (``empty_mass``, ``portion_mass`` [kg], for containers whose contents are poured). Mesh paths
    are relative to the file.

    Args:
        classes: checks a class name (``Ontology.check_class``); unknown names are errors.

    Raises:
        ObjectModelError: naming the file and the field of the first bad value.
    """
    path = Path(path)
    reader = _Reader(str(path))
    try:
        raw = safe_load_unique(path.read_text(encoding="utf-8"))
    except OSError as exc:
        raise reader.fail("(file)", f"cannot read: {exc}") from exc
    except yaml.YAMLError as exc:
        raise reader.fail("(file)", f"not valid YAML: {describe_yaml_error(exc)}") from exc
    top = reader.mapping(raw, "(top)", {"defaults", "models"}, {"models"})
    defaults = reader.mapping(
        top.get("defaults") or {}, "defaults", {"motion_model", "place_orientation"}, set()
    )
    default_motion = reader.choice(
        defaults.get("motion_model", "static"), "defaults.motion_model", MOTION_MODELS
    )
    default_place = _unit(
        reader,
        reader.vector(
            defaults.get("place_orientation", [1.0, 0.0, 0.0, 0.0]), "defaults.place_orientation", 4
        ),
        "defaults.place_orientation",
        1e-3,
    )
    models_raw = top["models"]
    if not isinstance(models_raw, Mapping) or not models_raw:
        raise reader.fail("models", "expected a non-empty mapping from class name to model")
    keys = {"shape", "mass", "grasps", "place_orientation", "motion_model", "contents"}
    out: dict[str, ObjectModel] = {}
    for name, data in models_raw.items():
        field = f"models.{name}"
        if not isinstance(name, str):
            raise reader.fail(field, "class names must be strings")
        if classes is not None:
            try:
                classes(name)
            except KnowledgeError as exc:
                raise reader.fail(field, str(exc)) from exc
        m = reader.mapping(data, field, keys, {"shape", "mass", "grasps"})
        shape = _shape(reader, m["shape"], f"{field}.shape", path.parent)
        grasps_raw = m["grasps"]
        if not isinstance(grasps_raw, list):
            raise reader.fail(f"{field}.grasps", "expected a list of grasps (may be empty)")
        grasps = tuple(_grasp(reader, g, f"{field}.grasps[{i}]") for i, g in enumerate(grasps_raw))
        place = default_place
        if "place_orientation" in m:
            place = _unit(
                reader,
                reader.vector(m["place_orientation"], f"{field}.place_orientation", 4),
                f"{field}.place_orientation",
                1e-3,
            )
        out_mass = reader.number(m["mass"], f"{field}.mass", positive=True)
        out[name] = ObjectModel(
            class_name=name,
            shape=shape,
            mass=out_mass,
            grasps=grasps,
            place_orientation=place,  # type: ignore[arg-type]
            motion_model=reader.choice(
                m.get("motion_model", default_motion), f"{field}.motion_model", MOTION_MODELS
            ),
            size=shape.extents(),
            contents=_contents(reader, m["contents"], f"{field}.contents", out_mass)
            if "contents" in m
            else None,
        )
    logger.debug("%s: %d object models", path, len(out))
    return out
