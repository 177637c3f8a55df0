"""Scripted manipulation built on :class:`sim.control.RobotControl`: pick, place, pour, hand over.

These are the motion primitives a skill's statechart states call. They take target
positions as arguments (what the robot perceived or believes), never an object's true
pose, and they report failure when the physics says so: a grasp that closes on nothing,
an arm that does not arrive, an object that slips. The grasp is a side grasp along the
base's heading with the hand level, so that a cup or a can stays upright.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from knowledge.geometry import FloatArray
from sim.arm_ik import hand_orientation
from sim.control import MotionResult, RobotControl
from sim.errors import ControlError
from sim.robot import arm_joint_names, rest_posture

__all__ = ["Manipulation", "ReachConfig"]

logger = logging.getLogger(__name__)


@dataclass(frozen=True)
class ReachConfig:
    """Where, relative to the base, a hand works best [m]."""

    forward: float = 0.65  #: distance ahead of the base centre
    lateral: float = 0.22  #: to the hand's side: nearly in line with its shoulder (a straight reach)
    max_advance: float = 0.35  #: how far the base may step toward a target from where it stands
    pregrasp: float = 0.12  #: approach distance
    lift: float = 0.08
    grasp_above_centre: float = 0.015  #: grasp a little above the centre: more room under the forearm
    pitch: float = 0.25  #: [rad] hand pitched down about its closing axis, so the wrist rides above the grasp
    carry_forward: float = 0.42
    carry_height: float = 1.12


class Manipulation:
    """Pick, place and pour with one robot; each call runs the simulation and returns a MotionResult."""

    def __init__(self, control: RobotControl, reach: ReachConfig | None = None) -> None:
        self.control = control
        self.reach = reach or ReachConfig()

    # -- helpers -----------------------------------------------------------------------
    def _heading(self) -> tuple[FloatArray, FloatArray]:
        _, _, yaw = self.control.base_pose()
        forward = np.array([math.cos(yaw), math.sin(yaw), 0.0])
        left = np.array([-math.sin(yaw), math.cos(yaw), 0.0])
        return forward, left

    def _approach(self) -> tuple[FloatArray, FloatArray]:
        """Approach direction (forward, pitched down) and the matching hand orientation."""
        forward, _ = self._heading()
        a = forward * math.cos(self.reach.pitch) - np.array([0.0, 0.0, math.sin(self.reach.pitch)])
        return a, hand_orientation(a)

    def _side(self, hand: str) -> float:
        return 1.0 if hand == "left_hand" else -1.0

    def align_base(self, hand: str, target: npt.ArrayLike) -> MotionResult:
        """Step the base (keeping its heading) so that ``target`` lies where ``hand`` works best.

        Moves sideways freely and forward at most ``max_advance`` (the furniture is ahead).
        """
        x, y, yaw = self.control.base_pose()
        forward, left = self._heading()
        p = np.asarray(target, dtype=float)
        rel = p[:2] - np.array([x, y])
        ahead = float(rel @ forward[:2])
        side = float(rel @ left[:2])
        advance = float(np.clip(ahead - self.reach.forward, -0.3, self.reach.max_advance))
        shift = side - self._side(hand) * self.reach.lateral
        if abs(advance) < 0.01 and abs(shift) < 0.01:
            return MotionResult(True, "", 0.0, 0.0)
        goal = np.array([x, y]) + advance * forward[:2] + shift * left[:2]
        return self.control.move_base(float(goal[0]), float(goal[1]), yaw)

    def _back_off(self, distance: float) -> MotionResult:
        x, y, yaw = self.control.base_pose()
        forward, _ = self._heading()
        return self.control.move_base(x - distance * forward[0], y - distance * forward[1], yaw)

    def carry_pose(self, hand: str) -> tuple[FloatArray, FloatArray]:
        """Where a hand holds an object while the base drives: close in front, level."""
        x, y, _ = self.control.base_pose()
        forward, left = self._heading()
        pos = np.array([x, y, self.reach.carry_height]) + self.reach.carry_forward * forward
        pos += self._side(hand) * self.reach.lateral * left
        return pos, self._approach()[1]

    # -- primitives ----------------------------------------------------------------------
    def pick(self, hand: str, position: npt.ArrayLike, *, force: float = 30.0) -> MotionResult:
        """Grasp the object whose centre is at ``position`` with a level side grasp, lift it and
        bring it to the carry pose. Fails when the fingers close on nothing."""
        start = self.control.world.time
        p = np.asarray(position, dtype=float)
        if p.shape != (3,):
            raise ControlError(f"pick position must be (x, y, z), got {p.tolist()}")
        p = p + np.array([0.0, 0.0, self.reach.grasp_above_centre])
        res = self.align_base(hand, p)
        if not res.success:
            return res
        forward, quat = self._approach()
        self.control.open_gripper(hand)
        steps = (
            (p - self.reach.pregrasp * forward + np.array([0.0, 0.0, 0.02]), 0.3),
            (p - self.reach.pregrasp * forward, 0.2),
            (p, 0.08),
        )
        for target, speed in steps:
            res = self.control.move_hand(hand, target, quat, speed=speed)
            if not res.success:
                self.control.tuck(hand)
                return MotionResult(
                    False,
                    f"approach failed: {res.reason}",
                    res.position_error,
                    self.control.world.time - start,
                )
        state = self.control.close_gripper(hand, force)
        if not state.holding:
            self.control.open_gripper(hand)
            self.control.move_hand(hand, p - self.reach.pregrasp * forward, quat, speed=0.2)
            self.control.tuck(hand)
            return MotionResult(
                False,
                f"{hand} closed on nothing (opening {state.opening:.3f} m)",
                0.0,
                self.control.world.time - start,
            )
        self.control.move_hand(hand, p + np.array([0.0, 0.0, self.reach.lift]), quat, speed=0.15)
        carry, cquat = self.carry_pose(hand)
        self.control.move_hand(hand, carry, cquat, speed=0.25)
        state = self.control.gripper(hand)
        ok = state.holding
        return MotionResult(
            ok, "" if ok else f"the object slipped out of {hand}", 0.0, self.control.world.time - start
        )

    def place(self, hand: str, position: npt.ArrayLike, *, hover: float = 0.006) -> MotionResult:
        """Put the held object down with its centre at ``position``, release it, and withdraw."""
        start = self.control.world.time
        p = np.asarray(position, dtype=float) + np.array([0.0, 0.0, self.reach.grasp_above_centre])
        if not self.control.gripper(hand).holding:
            return MotionResult(False, f"{hand} holds nothing to place", 0.0, 0.0)
        res = self.align_base(hand, p)
        if not res.success:
            return res
        forward, quat = self._approach()
        for target, speed in (
            (p + np.array([0.0, 0.0, 0.1]), 0.25),
            (p + np.array([0.0, 0.0, hover]), 0.05),
        ):
            res = self.control.move_hand(hand, target, quat, speed=speed)
            if not res.success and np.linalg.norm(target - p) > 0.05:
                return MotionResult(
                    False,
                    f"placing failed: {res.reason}",
                    res.position_error,
                    self.control.world.time - start,
                )
        self.control.world.step(0.3)
        self.control.open_gripper(hand)
        self.control.move_hand(hand, p - self.reach.pregrasp * forward, quat, speed=0.1)
        self.control.move_hand(
            hand, p - self.reach.pregrasp * forward + np.array([0.0, 0.0, 0.12]), quat, speed=0.2
        )
        self.control.tuck(hand)
        return MotionResult(True, "", 0.0, self.control.world.time - start)

    def pour(
        self,
        hand: str,
        over: npt.ArrayLike,
        *,
        mouth: float = 0.05,
        angle: float = 2.2,
        hold: float = 2.5,
        tilt_time: float = 2.0,
    ) -> MotionResult:
        """Tilt the held container so that its opening comes to ``over``, hold it there, and
        turn it back upright.

        ``over``: where the opening should be, just above the target's rim (the contents of a
        long neck leave fast: keep it at rim height, 5 cm or less above a bowl's centre top).

        ``mouth``: distance [m] from the grasp point to the container's opening along its
        axis (a can grasped near its middle: ~0.04; a tall bottle: ~0.12). The opening is
        turned inward, toward the robot's middle, and the hand is placed so that the
        tilted opening, not the hand, ends above ``over``.
        """
        start = self.control.world.time
        if not self.control.gripper(hand).holding:
            return MotionResult(False, f"{hand} holds nothing to pour from", 0.0, 0.0)
        p = np.asarray(over, dtype=float)
        res = self.align_base(hand, p)
        if not res.success:
            return res
        _, left = self._heading()
        inward = -self._side(hand) * left
        # where the opening goes when the container turns by `angle` about the approach axis; the
        # contents leave it moving inward (faster from a longer neck), so aim the opening a little
        # outward of the target: half the neck length, found by trials with the can and the bottle
        offset = mouth * math.sin(angle) * inward + np.array([0.0, 0.0, mouth * math.cos(angle)])
        aim = p - 0.5 * mouth * inward
        res = self.control.move_hand(hand, aim - offset, self._approach()[1], speed=0.15)
        if not res.success:
            return MotionResult(
                False,
                f"could not reach the pouring pose: {res.reason}",
                res.position_error,
                self.control.world.time - start,
            )
        names = arm_joint_names(hand)
        joints = self.control.joint_positions()
        roll = names[-1]
        # a positive wrist roll turns the top toward the hand's right: inward for the left hand
        tilt = self._side(hand) * angle
        self.control.move_arm_joints(hand, {roll: joints[roll] + tilt}, duration=tilt_time)
        self.control.world.step(hold)
        self.control.move_arm_joints(hand, {roll: joints[roll]}, duration=1.5)
        return MotionResult(True, "", 0.0, self.control.world.time - start)

    def give(self, hand: str, position: npt.ArrayLike) -> MotionResult:
        """Hold the object out at ``position`` (where a person's hand will take it)."""
        start = self.control.world.time
        p = np.asarray(position, dtype=float)
        res = self.align_base(hand, p)
        if not res.success:
            return res
        res = self.control.move_hand(hand, p, self._approach()[1], speed=0.2)
        return MotionResult(res.success, res.reason, res.position_error, self.control.world.time - start)

    def release_and_withdraw(self, hand: str) -> MotionResult:
        """Open the hand and bring the arm back (after a handover)."""
        start = self.control.world.time
        self.control.open_gripper(hand)
        pos, quat = self.control.hand_pose(hand)
        forward, _ = self._heading()
        self.control.move_hand(hand, pos - 0.12 * forward, quat, speed=0.15)
        self.control.move_arm_joints(hand, rest_posture(hand))
        return MotionResult(True, "", 0.0, self.control.world.time - start)
