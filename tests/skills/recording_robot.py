"""A fake robot for chart-logic tests: implements RobotInterface without MuJoCo and records every call.

Motions succeed instantly (each takes ``step`` seconds of its clock) unless a test
scripts otherwise; the gripper holds after closing when ``grip_holds``; ``perceive``
re-localizes the objects in ``visible`` in the (real) working memory at their
``positions``. Nothing here is physics: these tests check the charts' logic only.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from knowledge.geometry import Pose
from knowledge.memory import RobotMemory
from skills.interface import (
    ContentsReading,
    DoorReading,
    GripperReading,
    MotionOutcome,
    StainReading,
    WristReading,
)

HANDS = ("left_hand", "right_hand")


class StateStub:
    """The little of a state's context a behaviour's ``act`` uses when a test calls it
    directly: its inputs, its outputs and its notes (the failure reasons)."""

    def __init__(self, name: str, **inputs: object) -> None:
        self.name = name
        self.input: dict[str, object] = dict(inputs)
        self.output: dict[str, object] = {}
        self.notes: list[str] = []

    def set_output(self, key: str, value: object) -> None:
        self.output[key] = value

    def note(self, text: str) -> None:
        self.notes.append(text)


class RecordingRobot:
    """RobotInterface fake; ``calls`` lists ``(method, args)`` in order."""

    def __init__(
        self,
        memory: RobotMemory,
        *,
        base: tuple[float, float, float] = (0.0, 1.3, 1.5708),
        visible: Sequence[str] = (),
        positions: Mapping[str, Sequence[float]] | None = None,
        grip_holds: bool = True,
        step: float = 1.0,
        reachable: bool = True,
    ) -> None:
        self._memory = memory
        self.calls: list[tuple[str, tuple[Any, ...]]] = []
        self.time = 0.0
        self._t0 = memory.working.time
        self._base = base
        self.visible = set(visible)
        self.positions = {k: tuple(v) for k, v in (positions or {}).items()}
        self.grip_holds = grip_holds
        self.reachable = reachable
        self.step = step
        self._hand_pos = {h: (0.3, 1.5 + (0.2 if h == HANDS[0] else -0.2), 1.2) for h in HANDS}
        self._hand_quat = {h: (1.0, 0.0, 0.0, 0.0) for h in HANDS}
        self._holding = {h: False for h in HANDS}
        self._opening = {h: 0.12 for h in HANDS}
        self.door_angle = 0.0
        #: [N] what a holding hand's tared wrist sensor reads down; None: an untared sensor
        self.wrist_load: float | None = None
        #: what the next looks for stains read: (view, stained share) each, in order
        self.stains: list[tuple[float, float]] = []
        self.base_sigma = (0.005, 0.005, 0.005)  #: the pose's standard deviations (x, y [m], yaw [rad])

    def _rec(self, name: str, *args: Any) -> None:
        self.calls.append((name, args))

    def names(self) -> list[str]:
        return [c[0] for c in self.calls]

    @property
    def name(self) -> str:
        return "robot"

    @property
    def hands(self) -> tuple[str, ...]:
        return HANDS

    @property
    def memory(self) -> RobotMemory:
        return self._memory

    def now(self) -> float:
        return self.time

    def memory_time(self) -> float:
        return self._t0 + self.time

    def wait(self, seconds: float) -> None:
        self._rec("wait", seconds)
        self.time += seconds

    def base_pose(self) -> tuple[float, float, float]:
        return self._base

    def base_pose_covariance(self) -> tuple[tuple[float, float, float], ...]:
        sx, sy, syaw = self.base_sigma
        return ((sx * sx, 0.0, 0.0), (0.0, sy * sy, 0.0), (0.0, 0.0, syaw * syaw))

    def move_base(self, x: float, y: float, yaw: float, *, speed: float, timeout: float) -> MotionOutcome:
        self._rec("move_base", x, y, yaw)
        self.time += self.step
        self._base = (x, y, yaw)
        return MotionOutcome(True, "", 0.0, self.step)

    def stop(self) -> None:
        self._rec("stop")

    def hand_pose(self, hand: str) -> tuple[tuple[float, float, float], tuple[float, float, float, float]]:
        x, y, z = self._hand_pos[hand]
        return (x, y, z), self._hand_quat[hand]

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
        self._rec("move_hand", hand, tuple(round(float(v), 4) for v in position))
        self.time += self.step
        if not self.reachable:
            return MotionOutcome(False, "out of reach", 1.0, 0.0)
        p = (float(position[0]), float(position[1]), float(position[2]))
        self._hand_pos[hand] = p
        return MotionOutcome(True, "", 0.0, self.step)

    def arm_joints(self, hand: str) -> dict[str, float]:
        side = hand.removesuffix("_hand")
        return {f"{side}_shoulder": 0.0, f"{side}_wrist_roll": 0.0}

    def move_arm_joints(self, hand: str, values: Mapping[str, float], *, duration: float) -> MotionOutcome:
        self._rec("move_arm_joints", hand, dict(values))
        self.time += duration
        return MotionOutcome(True, "", 0.0, duration)

    def rest_posture(self, hand: str) -> dict[str, float]:
        side = hand.removesuffix("_hand")
        return {f"{side}_shoulder": 1.0, f"{side}_wrist_roll": 0.0}

    def gripper(self, hand: str) -> GripperReading:
        return GripperReading(hand, self._opening[hand], 0.0, self._holding[hand])

    def open_gripper(self, hand: str, width: float | None = None) -> GripperReading:
        self._rec("open_gripper", hand, width)
        self._holding[hand] = False
        self._opening[hand] = 0.12 if width is None else width
        return self.gripper(hand)

    def close_gripper(self, hand: str, force: float) -> GripperReading:
        self._rec("close_gripper", hand, force)
        self._holding[hand] = self.grip_holds
        self._opening[hand] = 0.07 if self.grip_holds else 0.0
        return self.gripper(hand)

    def wrist(self, hand: str) -> WristReading:
        # without ``wrist_load`` an untared sensor: the weight of what a hand holds is not judged
        if self.wrist_load is None:
            return WristReading(hand, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), False)
        down = self.wrist_load if self._holding[hand] else 0.0
        return WristReading(hand, (0.0, 0.0, -down), (0.0, 0.0, 0.0), True)

    def tare_wrist(self, hand: str) -> None:
        self._rec("tare_wrist", hand)

    def head_position(self) -> tuple[float, float, float]:
        x, y, _ = self._base
        return (x, y, 1.64)

    def field_of_view(self) -> tuple[float, float]:
        return (0.64, 0.52)

    def look_at(self, point: Sequence[float]) -> MotionOutcome:
        self._rec("look_at", tuple(round(float(v), 3) for v in point))
        return MotionOutcome(True)

    def perceive(self, seconds: float) -> tuple[str, ...]:
        self._rec("perceive", seconds)
        self.time += seconds
        seen = []
        working = self._memory.working
        for name in sorted(self.visible):
            if not working.has_object(name):
                continue
            believed = working.object(name).pose
            pos = self.positions.get(name, tuple(np.asarray(believed.position, dtype=float)))
            # seen turned as memory believes it (a lying whisk stays lying)
            working.localize(name, Pose.make(pos, believed.orientation), 0.9, self.memory_time())
            seen.append(name)
        return tuple(seen)

    def perceive_door(self, door: str) -> DoorReading:
        self._rec("perceive_door", door)
        return DoorReading(door, self.door_angle, (-1.72, 1.66, 1.15), (-2.35, 1.75, 0.0), -1.0, True)

    def perceive_contents(self, container: str) -> ContentsReading:
        self._rec("perceive_contents", container)
        return ContentsReading(container, 0, 0.0)

    def perceive_stains(self, location: str, centre: Any, half: Any, yaw: float) -> StainReading:
        """Each look takes the next of :attr:`stains` (view, stained share); clean and in view after."""
        self._rec("perceive_stains", location, tuple(centre), tuple(half), yaw)
        view, stained = self.stains.pop(0) if self.stains else (1.0, 0.0)
        return StainReading(location, view, stained)

    # test helpers
    def hold(self, hand: str) -> None:
        """Start with ``hand`` holding something."""
        self._holding[hand] = True
        self._opening[hand] = 0.07
