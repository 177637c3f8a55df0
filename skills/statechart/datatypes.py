"""Parameter types: what a value of each declared type may look like, and which types map.

Parameters are typed so that a chart can be checked when it is loaded, before anything
runs. Types live in a :class:`TypeRegistry` (one per loader/interpreter, no global state);
:meth:`TypeRegistry.default` gives the built-ins and a user registers more with
:meth:`TypeRegistry.register`. The engine knows no robot: a ``pose`` is anything with a
position and an orientation (an object with those attributes, a mapping with those keys,
or seven numbers), and an ``entity`` is the name of a memory entity.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from skills.statechart.errors import ParameterTypeError, UnknownType

__all__ = [
    "ParamType",
    "TypeRegistry",
    "as_vector3",
    "pose_distance",
    "position_of",
    "vector_magnitude",
]


@dataclass(frozen=True)
class ParamType:
    """A named parameter type.

    Attributes:
        name: the name used in charts (``float``, ``pose``, ...).
        check: returns True when a value is of this type.
        accepts: names of other types whose values may be mapped into this one without a
            transition function (``float`` accepts ``int``).
    """

    name: str
    check: Callable[[Any], bool]
    accepts: frozenset[str] = field(default_factory=frozenset)
    description: str = ""


def _is_number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(float(v))


def _is_vector3(v: Any) -> bool:
    if isinstance(v, (str, bytes, Mapping)):
        return False
    try:
        seq = list(v)
    except TypeError:
        return False
    return len(seq) == 3 and all(_is_num_like(x) and math.isfinite(float(x)) for x in seq)


def _is_num_like(x: Any) -> bool:
    try:
        float(x)
    except (TypeError, ValueError):
        return False
    return not isinstance(x, (bool, str, bytes))


def position_of(value: Any) -> tuple[float, float, float]:
    """The position of a pose (object with ``position``, mapping, or 7 numbers) or a vector3.

    This is also the built-in transition function ``position_of`` (pose -> vector3).
    """
    if isinstance(value, Mapping):
        if "position" not in value:
            raise ParameterTypeError(f"a pose mapping needs a 'position' key, got keys {sorted(value)}")
        return as_vector3(value["position"])
    pos = getattr(value, "position", None)
    if pos is not None:
        return as_vector3(pos)
    seq = list(value)
    if len(seq) in (3, 7):
        return as_vector3(seq[:3])
    raise ParameterTypeError(f"cannot take a position from {value!r}: expected a pose or 3 numbers")


def as_vector3(value: Any) -> tuple[float, float, float]:
    """Three floats from any sequence of three numbers, or :class:`ParameterTypeError`."""
    try:
        seq = [float(x) for x in value]
    except (TypeError, ValueError) as exc:
        raise ParameterTypeError(f"expected 3 numbers, got {value!r}") from exc
    if len(seq) != 3:
        raise ParameterTypeError(f"expected 3 numbers, got {len(seq)} in {value!r}")
    return (seq[0], seq[1], seq[2])


def _is_pose(v: Any) -> bool:
    if isinstance(v, Mapping):
        return _is_vector3(v.get("position")) and _is_quat(v.get("orientation"))
    if hasattr(v, "position") and hasattr(v, "orientation"):
        return _is_vector3(v.position) and _is_quat(v.orientation)
    if isinstance(v, (str, bytes)):
        return False
    try:
        seq = list(v)
    except TypeError:
        return False
    return len(seq) == 7 and all(_is_num_like(x) for x in seq)


def _is_quat(v: Any) -> bool:
    if v is None or isinstance(v, (str, bytes, Mapping)):
        return False
    try:
        seq = list(v)
    except TypeError:
        return False
    return len(seq) == 4 and all(_is_num_like(x) for x in seq)


def pose_distance(a: Any, b: Any) -> float:
    """Euclidean distance [m] between the positions of two poses or vectors."""
    pa, pb = position_of(a), position_of(b)
    return math.dist(pa, pb)


def vector_magnitude(v: Any) -> float:
    """Euclidean norm of a vector3."""
    x, y, z = as_vector3(v)
    return math.sqrt(x * x + y * y + z * z)


def _builtin_types() -> list[ParamType]:
    return [
        ParamType("any", lambda v: True, frozenset({"*"}), "any value; accepts every type"),
        ParamType("bool", lambda v: isinstance(v, bool), description="true or false"),
        ParamType("int", lambda v: isinstance(v, int) and not isinstance(v, bool), description="integer"),
        ParamType("float", _is_number, frozenset({"int"}), "real number (accepts int)"),
        ParamType("str", lambda v: isinstance(v, str), frozenset({"entity"}), "text (accepts entity)"),
        ParamType("list", lambda v: isinstance(v, (list, tuple)), frozenset({"vector3"}), "list"),
        ParamType("dict", lambda v: isinstance(v, Mapping), description="mapping"),
        ParamType("vector3", _is_vector3, description="three numbers [x, y, z]"),
        ParamType("pose", _is_pose, description="position [3] and orientation quaternion [4] (w, x, y, z)"),
        ParamType(
            "entity",
            lambda v: isinstance(v, str) and bool(v),
            frozenset({"str"}),
            "name of a memory entity (object, location, agent)",
        ),
    ]


class TypeRegistry:
    """The parameter types a chart may use, keyed by name."""

    def __init__(self, types: Iterable[ParamType] = ()) -> None:
        self._types: dict[str, ParamType] = {}
        for t in types:
            self.register(t)

    @classmethod
    def default(cls) -> TypeRegistry:
        """A fresh registry with the built-in types (bool, int, float, str, list, dict,
        vector3, pose, entity, any)."""
        return cls(_builtin_types())

    def register(self, param_type: ParamType) -> None:
        """Add (or replace) a type."""
        self._types[param_type.name] = param_type

    def names(self) -> tuple[str, ...]:
        """Every registered type name."""
        return tuple(self._types)

    def get(self, name: str, *, source: str | None = None) -> ParamType:
        """The type named ``name``, or :class:`UnknownType` listing the known ones."""
        try:
            return self._types[name]
        except KeyError:
            raise UnknownType(name, self._types, source=source) from None

    def has(self, name: str) -> bool:
        """Whether ``name`` is registered."""
        return name in self._types

    def compatible(self, source: str, target: str) -> bool:
        """Whether a value of type ``source`` may be mapped into a parameter of type ``target``."""
        if source == target or target == "any" or source == "any":
            return True
        accepts = self.get(target).accepts
        return source in accepts or "*" in accepts

    def check(self, type_name: str, value: Any) -> bool:
        """Whether ``value`` is a valid value of type ``type_name``."""
        return bool(self.get(type_name).check(value))

    def describe(self, value: Any) -> str:
        """Names of the registered types ``value`` fits, for error messages."""
        fits = [n for n, t in self._types.items() if n != "any" and _safe_check(t, value)]
        return ", ".join(fits) if fits else type(value).__name__


def _safe_check(t: ParamType, value: Any) -> bool:
    try:
        return bool(t.check(value))
    except Exception:  # a user type's check failing on a foreign value means "does not fit"
        return False


def sequence_or_none(value: Any) -> Sequence[Any] | None:
    """``value`` as a sequence when it is one (not text), else None."""
    if isinstance(value, (str, bytes)) or not isinstance(value, Sequence):
        return None
    return value
