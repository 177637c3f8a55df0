"""What a skill may ask of a robot: the one seam between skills and a robot backend.

Skills never import the simulator. They talk to an object satisfying
:class:`RobotInterface` (a typing Protocol), which ``sim/`` implements for the MuJoCo
robot and a test fake implements for chart-logic tests, so a real robot backend can
implement the same methods later. Every motion call blocks until the motion ended in the
backend's time (simulated seconds in ``sim``) and reports how it ended; nothing here
reveals ground truth: poses of objects come from perception through the robot's memory.

Frames: world frame x east, y north, z up [m]; orientations are quaternions (w, x, y, z);
a hand's grasp frame has x along the approach, y along the fingers' closing axis, z up.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol, runtime_checkable

if TYPE_CHECKING:
    from knowledge.memory import RobotMemory

__all__ = [
    "ContentsReading",
    "DoorReading",
    "GripperReading",
    "MotionOutcome",
    "RobotInterface",
    "StainReading",
    "WristReading",
]


@dataclass(frozen=True)
class MotionOutcome:
    """How a motion ended.

    Attributes:
        success: the motion reached its target within the backend's tolerance.
        reason: why not, in words (empty on success).
        error: remaining position error [m] (yaw error [rad] for pure turns).
        duration: time the motion took [s] in the backend's clock.
        failed_at: for a hand motion that failed before it moved because the hand could not
            keep to its straight line (``line_tolerance``): the share of the line (0-1) where
            it could not; None otherwise.
    """

    success: bool
    reason: str = ""
    error: float = 0.0
    duration: float = 0.0
    failed_at: float | None = None


@dataclass(frozen=True)
class GripperReading:
    """A gripper as its sensors report it.

    Attributes:
        hand: the gripper.
        opening: finger gap from the finger encoders [m].
        force: the squeezing force commanded [N] (0 when opening).
        holding: the backend's grip rule on these readings: closed, the fingers stopped
            apart and both pads pressing on something. It never says *what* is held.
        pads: each finger pad's touch reading [N].
        empty: the backend's rule for the opposite: open, closed on nothing, or neither
            pad pressed. A reading can be neither holding nor empty (closed and stopped
            apart with one pad pressed); memory keeps what it believes held until the
            readings say empty. None (the default) means ``not holding``.
    """

    hand: str
    opening: float
    force: float
    holding: bool
    pads: tuple[float, float] = (0.0, 0.0)
    empty: bool | None = None

    def __post_init__(self) -> None:
        if self.empty is None:
            object.__setattr__(self, "empty", not self.holding)


@dataclass(frozen=True)
class WristReading:
    """The wrist's 6-axis force/torque sensor, as a load on the hand in the world frame.

    Attributes:
        hand: the hand.
        force: external force on the hand [N] (world frame; the hand's own weight taken off):
            holding an object of mass m still, about (0, 0, -m g).
        torque: external torque on the hand [N m] (world frame).
        tared: whether the sensor was tared; before, its bias (a few tenths of a newton)
            stays in the reading.
    """

    hand: str
    force: tuple[float, float, float]
    torque: tuple[float, float, float]
    tared: bool


@dataclass(frozen=True)
class DoorReading:
    """A door as the robot knows it: where it stands from the map, its angle as measured.

    Attributes:
        name: the door.
        angle: hinge angle [rad], 0 closed: measured by the camera's depth rays or by a hand
            gripping the handle; when not measured now, the last measured angle; NaN when
            the door was never measured.
        handle: world position of the handle's centre at that angle [m] (map geometry).
        hinge: world position of the hinge axis at floor height [m] (map).
        axis_sign: +1 when a positive angle turns the door counter-clockwise seen from above, else -1.
        seen: whether this reading measured the angle (else it is the last one, or NaN).
    """

    name: str
    angle: float
    handle: tuple[float, float, float]
    hinge: tuple[float, float, float]
    axis_sign: float
    seen: bool


@dataclass(frozen=True)
class ContentsReading:
    """A look into an open container with the head camera's depth rays.

    Attributes:
        container: the container (memory's name).
        particles: grains the rays saw inside: a lower bound (grains under grains are hidden).
        view: share of the rays aimed into the opening that reached the inside (0: out of
            view, or the rim, a hand or a neighbour hides it). The camera cannot tell whose
            grains they are, nor see into a closed container: weigh those.
        spilled: grains seen lying on the surface around the container (those a pour missed
            it with, as far as they stayed in view).
    """

    container: str
    particles: int
    view: float
    spilled: int = 0


@dataclass(frozen=True)
class StainReading:
    """A look for stains on a patch of a surface with the head camera (depth and colour).

    Attributes:
        location: the surface's location.
        view: share of the patch's aim points the rays reached (the held tool, the arm or a
            neighbour hides the rest).
        stained: share of the points seen that read stained (0 where nothing was seen).
    """

    location: str
    view: float
    stained: float


@runtime_checkable
class RobotInterface(Protocol):
    """The robot as skills see it: base, arms, grippers, head and gaze, perception, memory, clock.

    Implementations block in their own time: :meth:`move_base` returns when the base
    stopped (arrived, blocked or timed out). Perception runs on :meth:`perceive` (and may
    also run continuously); it writes what it sees into :attr:`memory`'s working memory.
    """

    @property
    def name(self) -> str:
        """The robot's entity name in memory (``robot``)."""
        ...

    @property
    def hands(self) -> tuple[str, ...]:
        """The robot's hand names (``left_hand``, ``right_hand``)."""
        ...

    @property
    def memory(self) -> RobotMemory:
        """The robot's memory (prior, working, long-term)."""
        ...

    # -- clock
    def now(self) -> float:
        """The robot's time [s] (simulated time in ``sim``)."""
        ...

    def memory_time(self) -> float:
        """The working memory's clock for the current instant [s]."""
        ...

    def wait(self, seconds: float) -> None:
        """Let ``seconds`` pass (the simulator steps physics meanwhile)."""
        ...

    # -- base
    def base_pose(self) -> tuple[float, float, float]:
        """Self-localized base pose (x [m], y [m], yaw [rad])."""
        ...

    def base_pose_covariance(self) -> tuple[tuple[float, float, float], ...]:
        """The covariance of :meth:`base_pose`: 3x3 rows over (x [m], y [m], yaw [rad]).

        How well the robot knows where it stands (odometry drifts, scans against the map
        fix it); a skill that needs the base to within a tolerance compares it with this.
        """
        ...

    def move_base(self, x: float, y: float, yaw: float, *, speed: float, timeout: float) -> MotionOutcome:
        """Drive the holonomic base in a straight line to (x, y, yaw), a pose in the frame of
        :meth:`base_pose` (the robot goes where it believes the target is)."""
        ...

    def stop(self) -> None:
        """Stop every motion now (base, arms, head)."""
        ...

    # -- arms
    def hand_pose(self, hand: str) -> tuple[tuple[float, float, float], tuple[float, float, float, float]]:
        """Measured position and orientation of a hand's grasp frame."""
        ...

    def move_hand(
        self,
        hand: str,
        position: Sequence[float],
        orientation: Sequence[float],
        *,
        speed: float,
        tolerance: float,
        continuous: bool = False,
        settle: float = 1.0,
        line_tolerance: float | None = None,
    ) -> MotionOutcome:
        """Move a hand's grasp frame along a straight line to a world pose.

        ``continuous``: the arm's joints move as little as the line allows (a hand closing
        in on an object must not swing its elbow through the arm's redundant freedom on the
        way: the fingers around the object then sweep it away); otherwise the backend may
        bring the arm into a better configuration as it goes.

        ``settle`` [s]: how long the backend may wait after the motion for the hand to come
        to rest on the target. A hand held back by what it pulls (a door's handle) ends short
        of it however long it waits.

        ``line_tolerance`` [m]: the motion fails before it moves when the hand cannot keep
        within this distance of the line somewhere on the way (None: no bound). Fingers
        around an object sweep away what stands beside it wherever the hand swerves.
        """
        ...

    def arm_joints(self, hand: str) -> dict[str, float]:
        """Measured joint angles of the arm carrying ``hand`` [rad], by joint name."""
        ...

    def move_arm_joints(self, hand: str, values: Mapping[str, float], *, duration: float) -> MotionOutcome:
        """Move some joints of one arm to the given angles over ``duration`` seconds."""
        ...

    def rest_posture(self, hand: str) -> dict[str, float]:
        """The tucked (carry-safe) joint angles of one arm."""
        ...

    # -- grippers
    def gripper(self, hand: str) -> GripperReading:
        """The gripper's sensed state."""
        ...

    def open_gripper(self, hand: str, width: float | None = None) -> GripperReading:
        """Open a gripper fully, or to a finger gap of ``width`` [m] (pre-shaped to an object)."""
        ...

    def close_gripper(self, hand: str, force: float) -> GripperReading:
        """Close a gripper squeezing with ``force`` [N]; returns its state once the fingers stopped."""
        ...

    def wrist(self, hand: str) -> WristReading:
        """One reading of the wrist's force/torque sensor (noisy: average several for a weight)."""
        ...

    def tare_wrist(self, hand: str) -> None:
        """Zero the wrist sensor's bias now; the caller knows the hand is empty and still."""
        ...

    # -- head, gaze and perception
    def head_position(self) -> tuple[float, float, float]:
        """World position of the camera [m]."""
        ...

    def field_of_view(self) -> tuple[float, float]:
        """Half angles of the camera's view (horizontal, vertical) [rad]."""
        ...

    def look_at(self, point: Sequence[float]) -> MotionOutcome:
        """Turn the head so that the camera looks at ``point``."""
        ...

    def perceive(self, seconds: float) -> tuple[str, ...]:
        """Look for ``seconds``; working memory is updated; returns the names of objects seen."""
        ...

    def perceive_door(self, door: str) -> DoorReading:
        """Measure a door's hinge angle (its place is the map's); see :class:`DoorReading`."""
        ...

    def perceive_contents(self, container: str) -> ContentsReading:
        """Look into the open container ``container`` where memory believes it is: grains seen inside."""
        ...

    def perceive_stains(
        self, location: str, centre: Sequence[float], half: Sequence[float], yaw: float
    ) -> StainReading:
        """Look at the patch of ``location``'s surface centred on ``centre`` (map x, y), of half
        extents ``half`` (along and across ``yaw``): how much of it is seen, how much stained."""
        ...
