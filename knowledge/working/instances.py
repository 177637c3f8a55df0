"""The immutable records the working memory holds: object and agent instances, relations.

Every record is a frozen dataclass whose arrays are read-only, so the memory can hand the
same record to any number of snapshots and readers without copying: an update builds a
new record and swaps it in.
"""

from __future__ import annotations

import enum
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import cast

import numpy as np

from knowledge.geometry import FloatArray, Pose
from knowledge.working.fusion import Sym3, sym_from_matrix, sym_trace

__all__ = [
    "CHANGE_KINDS",
    "AgentInstance",
    "MemoryChange",
    "MotionModel",
    "ObjectInstance",
    "Relation",
    "Track",
]


class MotionModel(enum.Enum):
    """How an object is predicted to move between localizations.

    * ``STATIC``: the pose stays; the position covariance grows with elapsed time.
    * ``ATTACHED``: the object moves rigidly with its holder (a hand, an object or an
      agent), keeping the relative pose it had when attached; its covariance stays.
    * ``ROBOT_HAND``: a visually localized part of the robot's hand; it moves with the hand
      pose from the kinematics like ``ATTACHED``, while localizations correct the offset.
    """

    STATIC = "static"
    ATTACHED = "attached"
    ROBOT_HAND = "robot_hand"


class Track(enum.Enum):
    """Where an instance stands between first sighting and loss.

    * ``TENTATIVE``: made from a detection no belief took; a single detection may be a
      recognizer's ghost, so it enters no plan until it was seen in ``confirm_hits`` of its
      first ``confirm_looks`` looks (then ``CONFIRMED``); one that fails is dropped.
    * ``CONFIRMED``: a belief plans may use: told by the scenario, proposed as a
      hypothesis, or seen often enough.
    * ``LOST``: not re-detected where the camera should have seen it until its existence
      certainty fell below ``lost_threshold``. Kept, with its last belief, so that a search
      can look for it (and a sighting finds it again); plans do not use it as if it were
      there. Removing it is the search's decision, not perception's.
    """

    TENTATIVE = "tentative"
    CONFIRMED = "confirmed"
    LOST = "lost"


@dataclass(frozen=True, slots=True, eq=False)
class ObjectInstance:
    """What the robot believes about one object.

    Attributes:
        name: unique instance name (also the PDDL constant).
        class_name: ontology class.
        pose: position [m] and orientation (w, x, y, z), world frame.
        covariance: 3x3 position covariance [m^2], read-only, as of ``stamp``.
        existence: certainty in [0, 1] that the object exists where memory says.
        motion_model: see :class:`MotionModel`.
        attached_to: the holder's name (object, hand or agent) for attached models.
        priority: localization priority (>= 0) for gaze selection.
        last_seen: time of the last localization, ``None`` if never seen.
        hypothesis_source: the strategy that proposed this instance as a location
            hypothesis; ``None`` once (or if) it has been seen.
        stamp: time [s] up to which the motion model has been applied.
        colour: the colour the recognizer reports for it (``red``), None for a class
            without colour variants or when unknown; association keeps colours apart.
        track: see :class:`Track`; only ``CONFIRMED`` instances are :attr:`plannable`.
    """

    name: str
    class_name: str
    pose: Pose
    covariance: FloatArray
    existence: float
    motion_model: MotionModel
    attached_to: str | None
    priority: float
    last_seen: float | None
    hypothesis_source: str | None
    stamp: float = 0.0
    cov6: Sym3 = field(default=cast(Sym3, ()), repr=False)
    """The covariance's upper triangle (xx, xy, xz, yy, yz, zz), for fast maths; derived
    from ``covariance`` when not given."""
    colour: str | None = None
    track: Track = Track.CONFIRMED

    def __post_init__(self) -> None:
        if not self.cov6:
            object.__setattr__(self, "cov6", sym_from_matrix(self.covariance))

    @property
    def position(self) -> FloatArray:
        """Position mean [m] (read-only)."""
        return self.pose.position

    @property
    def covariance_trace(self) -> float:
        """Trace of the position covariance [m^2], a scalar uncertainty."""
        return sym_trace(self.cov6)

    @property
    def plannable(self) -> bool:
        """Whether plans may use the instance: confirmed, neither tentative nor lost."""
        return self.track is Track.CONFIRMED

    @property
    def is_hypothesis(self) -> bool:
        """Whether a strategy proposed this instance and it has not been seen since."""
        return self.hypothesis_source is not None

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, ObjectInstance):
            return NotImplemented
        return (
            self.name == other.name
            and self.class_name == other.class_name
            and self.pose == other.pose
            and bool(np.array_equal(self.covariance, other.covariance))
            and self.existence == other.existence
            and self.motion_model is other.motion_model
            and self.attached_to == other.attached_to
            and self.priority == other.priority
            and self.last_seen == other.last_seen
            and self.hypothesis_source == other.hypothesis_source
            and self.stamp == other.stamp
            and self.colour == other.colour
            and self.track is other.track
        )

    __hash__ = None  # type: ignore[assignment]

    def to_dict(self) -> dict[str, object]:
        """Plain data for JSON output."""
        return {
            "name": self.name,
            "class": self.class_name,
            "pose": self.pose.to_dict(),
            "covariance": self.covariance.tolist(),
            "covariance_trace": self.covariance_trace,
            "existence": self.existence,
            "motion_model": self.motion_model.value,
            "attached_to": self.attached_to,
            "priority": self.priority,
            "last_seen": self.last_seen,
            "hypothesis_source": self.hypothesis_source,
            "colour": self.colour,
            "track": self.track.value,
        }


@dataclass(frozen=True, slots=True)
class AgentInstance:
    """The robot or a human.

    Attributes:
        name: unique agent name.
        kind: ``"robot"`` or ``"human"``.
        pose: base pose, world frame.
        hands: hand names; unique across all agents, objects and agents (objects attach to
            a hand by its name, e.g. ``"left_hand"``).
        joint_state: joint name -> position [rad or m], read-only.
        hand_poses: hand name -> world pose of the hand, read-only; every hand has one.
    """

    name: str
    kind: str
    pose: Pose
    hands: tuple[str, ...]
    joint_state: Mapping[str, float]
    hand_poses: Mapping[str, Pose]

    def to_dict(self) -> dict[str, object]:
        """Plain data for JSON output."""
        return {
            "name": self.name,
            "kind": self.kind,
            "pose": self.pose.to_dict(),
            "hands": list(self.hands),
            "joint_state": dict(self.joint_state),
            "hand_poses": {h: p.to_dict() for h, p in self.hand_poses.items()},
        }


@dataclass(frozen=True, slots=True)
class Relation:
    """A ground fact told by a person or written by an unobservable action effect.

    ``value`` False records that the fact is known not to hold (told "the fridge is
    closed" as ``open(fridge) = False``), which differs from not knowing. A measured fact
    may carry the quantity it was decided from (``estimate``: the portions a pour put into
    a bowl) and how sure the measurement is (``confidence`` in (0, 1]); told facts have
    neither.
    """

    predicate: str
    args: tuple[str, ...]
    value: bool
    source: str
    time: float
    estimate: float | None = None
    confidence: float | None = None

    def to_dict(self) -> dict[str, object]:
        """Plain data for JSON output."""
        out: dict[str, object] = {
            "predicate": self.predicate,
            "args": list(self.args),
            "value": self.value,
            "source": self.source,
            "time": self.time,
        }
        if self.estimate is not None:
            out["estimate"] = self.estimate
        if self.confidence is not None:
            out["confidence"] = self.confidence
        return out


#: The kinds a :class:`MemoryChange` can have.
CHANGE_KINDS = frozenset(
    {
        "object_added",
        "object_updated",
        "object_removed",
        "agent_updated",
        "relation_told",
        "relation_retracted",
    }
)


@dataclass(frozen=True, slots=True)
class MemoryChange:
    """One change notified to subscribers.

    ``name`` is the object or agent name, or the predicate for relation changes, whose
    arguments are in ``args``. Adding an agent is notified as ``agent_updated``.
    """

    kind: str
    name: str
    time: float
    args: tuple[str, ...] = ()
