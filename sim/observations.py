"""What the robot's perception reports, and how it is configured: detections of the
recognizer (a class, a noisy 6D pose, a confidence), door and gripper observations, the
sightings memory associates, and the part of working memory perception writes to.
"""

from __future__ import annotations

from collections.abc import Collection, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, NamedTuple, Protocol

from knowledge.geometry import FloatArray, Pose
from knowledge.working.association import Sighting
from knowledge.working.instances import ObjectInstance
from sim.errors import SimError

__all__ = [
    "SIMILAR_CLASSES",
    "Detection",
    "DoorObservation",
    "GripperObservation",
    "MemorySink",
    "PerceptionConfig",
    "Seen",
]


#: Classes a recognizer takes for one another now and then: alike in shape and size.
SIMILAR_CLASSES: tuple[tuple[str, str], ...] = (
    ("cup", "mug"),
    ("plate", "bowl"),
    ("milk_carton", "orange_juice_carton"),
)


@dataclass(frozen=True)
class PerceptionConfig:
    """Rates and noise of the simulated perception."""

    rate: float = 10.0  #: [Hz] looks per second when attached to memory
    max_range: float = 4.0  #: [m]
    false_negative: float = 0.02  #: chance a visible object is missed in a look
    false_positive: float = 0.02  #: chance per look of a ghost: a plausible class on a surface in view
    confusion: float = 0.01  #: chance a detection reports a similar class (``similar``) instead
    similar: tuple[tuple[str, str], ...] = SIMILAR_CLASSES  #: pairs of classes confused, both ways
    position_sigma: float = 0.008  #: [m] per metre of distance (at least 0.3 m counted), per axis
    orientation_sigma: float = 0.05  #: [rad] about each axis (a small random rotation vector)
    min_visible: float = 0.25  #: share of sample points that must be seen
    grip_min_opening: float = 0.006  #: [m] a closed gripper whose fingers stop wider apart holds something
    grip_min_touch: float = 1.0  #: [N] and both of whose pads feel at least this
    lost_sigma: float = 0.15  #: [m] position std of an object released from an empty hand (where it landed)

    def __post_init__(self) -> None:
        for name in ("false_negative", "false_positive", "confusion", "min_visible"):
            v = getattr(self, name)
            if not 0.0 <= v <= 1.0:
                raise SimError(f"perception {name} must be in [0, 1], got {v}")
        if self.rate <= 0 or self.max_range <= 0:
            raise SimError(
                f"perception rate and max_range must be positive, got {self.rate}, {self.max_range}"
            )


@dataclass(frozen=True)
class Detection:
    """One recognizer detection: what was seen, not which object it was.

    ``truth_name`` (the simulator's object behind it, None for a ghost) and ``spurious``
    are for tests and benches to score with; :meth:`sighting` drops them, and memory is
    only ever handed the sighting.
    """

    class_name: str  #: the recognized class (a similar one when confused)
    colour: str | None  #: the recognized colour where the instance is painted in one
    pose: Pose  #: noisy 6D pose, world frame
    covariance: FloatArray  #: 3x3 position covariance of the measurement [m^2]
    confidence: float
    time: float
    visible_share: float
    truth_name: str | None = None  #: scoring only: never read by memory or skills
    spurious: bool = False  #: a ghost (scoring only)
    confused: bool = False  #: the class is a confusion (scoring only)

    def sighting(self) -> Sighting:
        """The memory-facing part: class, colour, pose, covariance, confidence."""
        return Sighting(self.class_name, self.pose, self.covariance, self.confidence, self.colour)


class Seen(NamedTuple):
    """A detection of one look and the memory instance it was associated with (or made);
    doubtful detections memory left out are not listed."""

    detection: Detection
    instance: str


@dataclass(frozen=True)
class DoorObservation:
    """A door seen by the camera, with its measured hinge angle."""

    name: str
    angle: float
    open: bool


@dataclass(frozen=True)
class GripperObservation:
    """A gripper as its own sensors report it (finger gap and command, no identity of what is held)."""

    hand: str
    opening: float  #: [m] measured gap between the fingers (slightly negative when they press together)
    closing: bool  #: the gripper is commanded to close (force mode)
    holding: bool  #: closing, and the fingers stopped apart: something is between them
    empty: bool  #: open, closed on nothing, or neither pad pressed (:func:`sim.sensors.grip_empty`)
    position: tuple[float, float, float]  #: the hand's grasp point, by forward kinematics [m]


class MemorySink(Protocol):
    """The part of :class:`knowledge.working.WorkingMemory` perception reads and writes."""

    def observe(
        self, sightings: Sequence[Sighting], time: float, *, in_view: Collection[str] = ()
    ) -> tuple[str | None, ...]: ...

    def not_seen(self, name: str, time: float) -> Any: ...

    def objects(self) -> tuple[ObjectInstance, ...]: ...

    def object(self, name: str) -> ObjectInstance: ...

    def attached_to(self, holder: str) -> tuple[str, ...]: ...

    def let_go(self, name: str, position: Sequence[float], variance: float, time: float) -> Any: ...

    def tell(
        self, predicate: str, args: Sequence[str], value: bool = True, *, source: str, time: float
    ) -> Any: ...

    def set_agent_pose(self, name: str, pose: Pose, time: float) -> None: ...

    def set_joint_state(self, name: str, joint_state: Mapping[str, float], time: float) -> None: ...

    def set_hand_pose(self, agent: str, hand: str, pose: Pose, time: float) -> None: ...
