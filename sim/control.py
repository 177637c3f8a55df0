"""Low-level control of the simulated robot: base to a pose, hands to Cartesian poses, grippers by force.

Arm motions are planned with mink (differential inverse kinematics, :mod:`sim.arm_ik`) on
a robot-only copy of the model: the hand's grasp site follows a straight Cartesian line in
waypoints, each solved as a small QP. The resulting joint
path is then played on the arm's position actuators in simulated time, so what the hand
does is physics: if a joint is blocked or an object is in the way, the hand ends
somewhere else, and the caller sees it in the returned :class:`MotionResult`.

Grippers are force actuators: closing pushes the fingers with a set force and a grasp
holds only by friction. Nothing is welded or teleported.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable
from dataclasses import dataclass

import mujoco
import numpy as np
import numpy.typing as npt

from knowledge.geometry import FloatArray
from sim.arm_ik import ArmIK, site_pose, slerp, static_geoms
from sim.errors import ControlError, UnknownSimEntity
from sim.robot import (
    GEOMETRY,
    HANDS,
    arm_joint_names,
    finger_joint_names,
    rest_posture,
)
from sim.sensors import RobotSensors, grip_holds
from sim.world import CONTROL_DT, KitchenWorld

__all__ = [
    "GripperState",
    "MotionResult",
    "RobotControl",
]

logger = logging.getLogger(__name__)

BASE_JOINTS = ("base_x", "base_y", "base_yaw")
HEAD_JOINTS = ("head_pan", "head_tilt")
# The finger-gap servo of a pre-shaped hand, proportional only: the light fingers move 6 mm
# per 20 ms control step under 10 N, faster than a rate term can follow at that step, so
# such a term would flip the force's sign every step and make the gap oscillate. With no
# force the damped fingers stay put: inside a dead band it pushes not at all.
GRIP_GAIN = 500.0  #: [N/m]
LINE_TOLERANCE = 0.008  #: [m] how far a hand's straight-line motion may bulge between IK waypoints
STRAIGHTEN_DEPTH = 3  #: times a bulging segment is split in half
# In a continuous motion (a hand closing in on an object, see RobotControl._solve_on_path)
# no arm joint needs to turn this far between IK waypoints; when one does, the posture task
# has swung the elbow through the arm's redundant freedom and the waypoint is solved again
# without it. Other motions keep the posture's pull: it brings the arm into its working
# configurations as it crosses free space.
JOINT_JUMP = 0.5  #: [rad]
IK_REACH_TOLERANCE = 0.015  #: [m] a motion whose IK ends farther off its target does not start
GRIP_DEADBAND = 0.002  #: [m]
#: [m] a closed gripper whose fingers stopped at least this far apart has something between them
GRIP_MIN_OPENING = 0.006
#: [N] the touch each pad must feel for a grip (one pad against a table edge is none)
GRIP_MIN_TOUCH = 1.0
GRIP_HOLD_FORCE = 10.0  #: [N] the most a pre-shaped hand pushes its fingers, as an open hand does


@dataclass(frozen=True)
class MotionResult:
    """How a motion ended: ``success``, why not (``reason``), and the remaining error."""

    success: bool
    reason: str
    position_error: float = 0.0  #: [m] (or [rad] for head/base yaw-only motions)
    duration: float = 0.0  #: simulated seconds taken
    failed_at: float | None = None  #: share of a straight line where it could not be kept


@dataclass(frozen=True)
class GripperState:
    """A gripper as the robot senses it: opening [m], commanded force [N], whether it holds something."""

    hand: str
    opening: float
    force: float
    holding: bool


@dataclass
class _JointTrajectory:
    actuators: list[int]
    start: float
    duration: float
    waypoints: FloatArray  # (n, k) joint targets
    fractions: FloatArray | None = None  # (n,) rising 0..1: where along the motion each one is; even if None

    def at(self, t: float) -> FloatArray:
        n = len(self.waypoints)
        if n == 1 or self.duration <= 0:
            return self.waypoints[-1]
        s = min(max((t - self.start) / self.duration, 0.0), 1.0)
        s = 0.5 - 0.5 * math.cos(math.pi * s)  # smooth start and stop
        f = s * (n - 1) if self.fractions is None else float(np.interp(s, self.fractions, np.arange(n)))
        i = min(int(f), n - 2)
        a = f - i
        return (1 - a) * self.waypoints[i] + a * self.waypoints[i + 1]


class RobotControl:
    """Motion commands for the simulated robot; each runs the simulation until it ends.

    Blocking calls keep the whole system on simulated time: tickers registered on the
    world (perception, faults, the human) keep running while the robot moves.
    """

    def __init__(self, world: KitchenWorld) -> None:
        self.world = world
        self.ik = ArmIK(static_geoms(world))
        self._trajectories: dict[str, _JointTrajectory] = {}
        self._blocked: dict[str, tuple[float, float]] = {}  # actuator -> (forced control, until) (faults)
        self._grip_force: dict[str, float] = {hand: 10.0 for hand in HANDS}
        self._grip_width: dict[str, float] = {}  # hand -> finger gap [m] held open to (pre-shaping)
        self._act = {name: world.actuator_id(name) for name in self._actuator_names()}
        self._qadr = {name: world.joint_qpos_adr(name) for name in self._joint_names()}
        self._remove_ticker: Callable[[], None] = world.add_ticker(self._tick, CONTROL_DT, "robot_control")
        self.sensors = RobotSensors(world, noiseless=True)

    @staticmethod
    def _joint_names() -> list[str]:
        names = list(BASE_JOINTS) + list(HEAD_JOINTS)
        for hand in HANDS:
            names += list(arm_joint_names(hand)) + list(finger_joint_names(hand))
        return names

    @staticmethod
    def _actuator_names() -> list[str]:
        names = list(BASE_JOINTS) + list(HEAD_JOINTS)
        for hand in HANDS:
            names += [*arm_joint_names(hand), f"{hand}_grip"]
        return names

    def reattach(self) -> None:
        """Register the control ticker again (after :meth:`KitchenWorld.reset` cleared the tickers)."""
        self._trajectories.clear()
        self._blocked.clear()
        self._remove_ticker = self.world.add_ticker(self._tick, CONTROL_DT, "robot_control")

    # -- ticker ---------------------------------------------------------------------
    def _tick(self, world: KitchenWorld) -> None:
        now = world.time
        for key, traj in list(self._trajectories.items()):
            targets = traj.at(now)
            for act, value in zip(traj.actuators, targets, strict=True):
                world.data.ctrl[act] = value
            if now > traj.start + traj.duration:
                del self._trajectories[key]
        for hand, width in self._grip_width.items():
            self._hold_width(hand, width)
        for name, (value, until) in list(self._blocked.items()):
            if now > until:
                del self._blocked[name]
                continue
            world.data.ctrl[self._act[name]] = value

    def block_joint(self, joint: str) -> None:
        """Make an arm joint stop responding: its actuator keeps its current control (a fault)."""
        arm = [n for hand in HANDS for n in arm_joint_names(hand)] + list(HEAD_JOINTS)
        if joint not in arm:
            raise UnknownSimEntity(joint, "arm joint", arm)
        self._blocked[joint] = (float(self.world.data.qpos[self._qadr[joint]]), math.inf)

    def force_open(self, hand: str, seconds: float = 1.0) -> None:
        """Open a gripper against the robot's command for ``seconds`` (the drop fault)."""
        self._check_hand(hand)
        self._blocked[f"{hand}_grip"] = (10.0, self.world.time + seconds)
        self.world.data.ctrl[self._act[f"{hand}_grip"]] = 10.0

    def unblock_joint(self, joint: str) -> None:
        """Undo :meth:`block_joint`."""
        self._blocked.pop(joint, None)

    # -- state ----------------------------------------------------------------------
    def joint_positions(self) -> dict[str, float]:
        """Measured joint positions of the robot, by name."""
        q = self.world.data.qpos
        return {name: float(q[adr]) for name, adr in self._qadr.items()}

    def base_pose(self) -> tuple[float, float, float]:
        """True base pose (x, y, yaw) — perception adds the noise the robot sees."""
        j = self.joint_positions()
        return j["base_x"], j["base_y"], j["base_yaw"]

    def hand_pose(self, hand: str) -> tuple[FloatArray, FloatArray]:
        """World position and quaternion of a hand's grasp site."""
        self._check_hand(hand)
        sid = int(mujoco.mj_name2id(self.world.model, mujoco.mjtObj.mjOBJ_SITE, f"{hand}_grasp"))
        return site_pose(self.world, sid)

    def gripper(self, hand: str) -> GripperState:
        """Opening, force and whether the fingers hold something, from the gripper's sensors.

        Holding is :func:`sim.sensors.grip_holds` on the noiseless readings (the servo's own
        view): closed, the fingers stopped apart and both pads pressing. Nothing here knows
        *what* is held.
        """
        self._check_hand(hand)
        sense = self.sensors.grip(hand)
        holding = grip_holds(sense, min_opening=GRIP_MIN_OPENING, min_touch=GRIP_MIN_TOUCH)
        return GripperState(hand, sense.opening, sense.command, holding)

    def _check_hand(self, hand: str) -> None:
        if hand not in HANDS:
            raise UnknownSimEntity(hand, "robot hand", HANDS)

    def _arm_joint_values(self) -> dict[str, float]:
        return {k: v for k, v in self.joint_positions().items() if "finger" not in k}

    # -- motions --------------------------------------------------------------------
    def move_base(
        self,
        x: float,
        y: float,
        yaw: float,
        *,
        speed: float = 0.5,
        turn_speed: float = 1.0,
        timeout: float = 60.0,
    ) -> MotionResult:
        """Drive the holonomic base to (x, y, yaw) along a straight line; blocks in sim time."""
        start = self.world.time
        x0, y0, yaw0 = self.base_pose()
        dyaw = math.atan2(math.sin(yaw - yaw0), math.cos(yaw - yaw0))
        dist = math.hypot(x - x0, y - y0)
        duration = max(dist / speed, abs(dyaw) / turn_speed, 0.2) * 1.6  # cosine profile: peak 1.57x mean
        n = max(2, int(duration / 0.1))
        s = np.linspace(0.0, 1.0, n)
        way = np.column_stack([x0 + s * (x - x0), y0 + s * (y - y0), yaw0 + s * dyaw])
        acts = [self._act[j] for j in BASE_JOINTS]
        self._trajectories["base"] = _JointTrajectory(acts, self.world.time, duration, way)
        goal = np.array([x, y, yaw0 + dyaw])

        def arrived() -> bool:
            bx, by, byaw = self.base_pose()
            return (
                "base" not in self._trajectories
                and math.hypot(bx - goal[0], by - goal[1]) < 0.01
                and abs(byaw - goal[2]) < 0.02
            )

        # a base that has not arrived 3 s after its trajectory ended is blocked (furniture, a door)
        self.world.run_until(arrived, min(timeout, duration + 3.0))
        bx, by, byaw = self.base_pose()
        err = math.hypot(bx - goal[0], by - goal[1])
        ok = bool(err < 0.02 and abs(byaw - goal[2]) < 0.04)
        return MotionResult(
            ok, "" if ok else f"base stopped {err:.3f} m from the goal", err, self.world.time - start
        )

    def move_hand(
        self,
        hand: str,
        position: npt.ArrayLike,
        quat: npt.ArrayLike,
        *,
        speed: float = 0.25,
        tolerance: float = 0.02,
        timeout: float = 15.0,
        continuous: bool = False,
        settle: float = 1.0,
        line_tolerance: float | None = None,
    ) -> MotionResult:
        """Move a hand's grasp site along a straight line to a world pose; blocks in sim time.

        ``continuous``: keep the arm's configuration continuous on the way
        (:meth:`_solve_on_path`), for a hand closing in on an object. ``settle`` [s]: after
        the trajectory, wait at most this long for the hand to come within a quarter of
        ``tolerance`` of the target.

        Fails (without moving) when IK cannot reach the target within
        :data:`IK_REACH_TOLERANCE`, or any waypoint on the way within ``line_tolerance`` [m]
        (None: no bound): a waypoint the arm cannot reach is one it swerves past. Deep in the
        fridge the forearm's clearance from the shelf held a waypoint 2 cm off the line 4 cm
        short of the corn, the hand swung 4.5 cm sideways and its finger toppled the oil
        bottle beside the can. With a bound, a ``continuous`` motion also fails before moving
        where the arm's joints would jump more than :data:`JOINT_JUMP` between two waypoints:
        at the end of its reach into the shelf the arm turned its shoulder 0.7 rad over the
        last 2.4 cm to the juice, the hand swerved 3.4 cm and a finger toppled the milk.
        Fails after moving when the measured hand ends farther than ``tolerance`` from the
        target.
        """
        self._check_hand(hand)
        start = self.world.time
        target = np.asarray(position, dtype=float)
        tquat = np.asarray(quat, dtype=float)
        tquat /= np.linalg.norm(tquat)
        self.ik.set_joints(self._commanded_joints())
        p0, q0 = self.ik.site_pose(hand)
        dist = float(np.linalg.norm(target - p0))
        n = max(2, math.ceil(dist / 0.03) + 1)
        names = arm_joint_names(hand)
        path = [[self.ik.joint(j) for j in names]]
        err = 0.0
        shoulder = self.ik.shoulder_position(hand)
        if float(np.linalg.norm(target - shoulder)) > GEOMETRY.reach + 0.02:
            far = float(np.linalg.norm(target - shoulder)) - GEOMETRY.reach
            return MotionResult(
                False,
                f"{hand}: target {np.round(target, 3).tolist()} out of reach "
                f"({far:.2f} m beyond the arm's length)",
                far,
                0.0,
            )
        for i in range(1, n):
            s = i / (n - 1)
            p = p0 + s * (target - p0)
            q = slerp(q0, tquat, s)
            err, joints_here = self._solve_on_path(
                hand, names, path[-1], p, q, 40 if i < n - 1 else 150, continuous
            )
            jump = float(np.max(np.abs(np.subtract(joints_here, path[-1]))))
            path.append(joints_here)
            if line_tolerance is not None and i < n - 1 and err > line_tolerance:
                return MotionResult(
                    False,
                    f"{hand}: the line to {np.round(target, 3).tolist()} leaves the arm's reach "
                    f"{s:.0%} of the way (IK error {err:.3f} m)",
                    err,
                    0.0,
                    s,
                )
            if line_tolerance is not None and continuous and jump > JOINT_JUMP:
                return MotionResult(
                    False,
                    f"{hand}: on the line to {np.round(target, 3).tolist()} the arm would swing "
                    f"{jump:.2f} rad between two waypoints {s:.0%} of the way",
                    err,
                    0.0,
                    s,
                )
            if err > 0.08:  # lost the line: no point in solving the rest
                break
        if err > IK_REACH_TOLERANCE:
            return MotionResult(
                False,
                f"{hand}: target {np.round(target, 3).tolist()} out of reach (IK error {err:.3f} m)",
                err,
                0.0,
            )
        fractions = [i / (len(path) - 1) for i in range(len(path))]
        path, fractions = self._straighten(hand, names, p0, q0, target, tquat, path, fractions, continuous)
        joints = np.array(path)
        span = float(np.max(np.abs(joints[-1] - joints[0]))) if len(joints) > 1 else 0.0
        duration = max(dist / speed, span / 1.2, 0.3) * 1.5
        acts = [self._act[j] for j in names]
        self._trajectories[hand] = _JointTrajectory(
            acts, self.world.time, duration, joints, np.array(fractions)
        )
        self.world.step(duration)

        def settled() -> bool:
            pos, _ = self.hand_pose(hand)
            return float(np.linalg.norm(pos - target)) < tolerance * 0.25

        self.world.run_until(settled, min(timeout, settle))
        pos, _ = self.hand_pose(hand)
        err = float(np.linalg.norm(pos - target))
        ok = err < tolerance
        return MotionResult(
            ok, "" if ok else f"{hand} ended {err:.3f} m from its target", err, self.world.time - start
        )

    def _solve_on_path(
        self,
        hand: str,
        names: tuple[str, ...],
        previous: list[float],
        position: FloatArray,
        quat: FloatArray,
        iterations: int,
        continuous: bool,
    ) -> tuple[float, list[float]]:
        """IK for the next waypoint of a straight-line motion, starting from the previous one.

        The posture task keeps the arm's redundant freedom (the elbow's swivel) near the
        ready posture; where the hand task cannot get under its tolerance it goes on pulling
        for every iteration, and on the counter the servo onto the corn swung the shoulder
        and upper arm by 1 rad between two waypoints 3 mm apart. The trajectory then whipped
        the hand 10 cm sideways in 0.1 s and flung the can. In a ``continuous`` motion a
        waypoint whose joints jump more than :data:`JOINT_JUMP` is solved again from the
        previous one with the hand task alone. Returns the position error [m] and the
        waypoint's joints.
        """
        self.ik.set_joints(dict(zip(names, previous, strict=True)))
        err = self.ik.solve(hand, position, quat, iterations=iterations)
        joints = [self.ik.joint(j) for j in names]
        if continuous and float(np.max(np.abs(np.subtract(joints, previous)))) > JOINT_JUMP:
            self.ik.set_joints(dict(zip(names, previous, strict=True)))
            err = self.ik.solve(hand, position, quat, iterations=iterations, posture=False)
            joints = [self.ik.joint(j) for j in names]
        return err, joints

    def _straighten(
        self,
        hand: str,
        names: tuple[str, ...],
        p0: FloatArray,
        q0: FloatArray,
        target: FloatArray,
        tquat: FloatArray,
        path: list[list[float]],
        fractions: list[float],
        continuous: bool,
    ) -> tuple[list[list[float]], list[float]]:
        """Insert IK waypoints where the joint-space blend between two leaves the straight line.

        Waypoints 3 cm apart are each on the line, but the arm moves between them by
        blending joints: deep in the fridge, where the arm's solution turns quickly, the
        servo onto the corn swung the hand 3.6 cm sideways between two of them and the
        fingers knocked the can and the oil bottle beside it. A segment whose blend bulges
        more than :data:`LINE_TOLERANCE` off the line is split at its middle (IK from the
        segment's start), up to :data:`STRAIGHTEN_DEPTH` times, and not again where the middle
        itself lies off the line by more than the tolerance: there the line leaves the arm's
        reach, and splitting on cost the sponge's reach from the tucked arm 50 IK solves of 40
        iterations each.
        """
        out, at = [path[0]], [fractions[0]]
        run = target - p0
        length2 = max(float(run @ run), 1e-12)

        def bulge(qa: list[float], qb: list[float]) -> float:
            worst = 0.0
            for a in (0.25, 0.5, 0.75):
                self.ik.set_joints(
                    dict(zip(names, (1 - a) * np.asarray(qa) + a * np.asarray(qb), strict=True))
                )
                p, _ = self.ik.site_pose(hand)
                t = min(max(float((p - p0) @ run) / length2, 0.0), 1.0)
                worst = max(worst, float(np.linalg.norm(p - (p0 + t * run))))
            return worst

        def split(sa: float, qa: list[float], sb: float, qb: list[float], depth: int) -> None:
            if depth > 0 and bulge(qa, qb) > LINE_TOLERANCE:
                sm = 0.5 * (sa + sb)
                mid = p0 + sm * (target - p0)
                err, qm = self._solve_on_path(hand, names, qa, mid, slerp(q0, tquat, sm), 40, continuous)
                # the line leaves the arm's reach here: more waypoints cannot straighten it
                if err > LINE_TOLERANCE:
                    out.extend((qm, qb))
                    at.extend((sm, sb))
                    return
                split(sa, qa, sm, qm, depth - 1)
                split(sm, qm, sb, qb, depth - 1)
                return
            out.append(qb)
            at.append(sb)

        for k in range(len(path) - 1):
            split(fractions[k], path[k], fractions[k + 1], path[k + 1], STRAIGHTEN_DEPTH)
        return out, at

    def move_arm_joints(self, hand: str, values: dict[str, float], *, duration: float = 2.0) -> MotionResult:
        """Move one arm to joint values (e.g. :func:`sim.robot.rest_posture`); blocks in sim time."""
        self._check_hand(hand)
        start = self.world.time
        names = arm_joint_names(hand)
        current = self._commanded_joints()
        values = self._within_limits({j: values.get(j, current[j]) for j in names})
        way = np.array([[current[j] for j in names], [values[j] for j in names]])
        self._trajectories[hand] = _JointTrajectory(
            [self._act[j] for j in names], self.world.time, duration, way
        )
        self.world.step(duration + 0.3)
        q = self.joint_positions()
        err = max(abs(q[j] - values.get(j, current[j])) for j in names)
        return MotionResult(
            err < 0.05,
            "" if err < 0.05 else f"{hand} joints off by {err:.2f} rad",
            err,
            self.world.time - start,
        )

    def _within_limits(self, values: dict[str, float]) -> dict[str, float]:
        """Joint targets clamped into the joints' ranges, as a robot's joint driver does.

        Why: a target past a limit can never be reached (a pour's wrist roll added to a roll
        the IK had already used ended 0.1-0.2 rad short and the motion counted as missed).
        """
        m = self.world.model
        out = {}
        for name, value in values.items():
            lo, hi = (float(v) for v in m.jnt_range[m.actuator_trnid[self._act[name], 0]])
            clamped = min(max(value, lo + 0.01), hi - 0.01)
            if clamped != value:
                logger.debug("%s: target %.2f rad clamped into [%.2f, %.2f]", name, value, lo, hi)
            out[name] = clamped
        return out

    def tuck(self, hand: str) -> MotionResult:
        """Bring an arm back to its rest posture."""
        return self.move_arm_joints(hand, rest_posture(hand))

    def _commanded_joints(self) -> dict[str, float]:
        """Arm joint targets as currently commanded (so consecutive motions chain smoothly)."""
        out = self._arm_joint_values()
        for hand in HANDS:
            for name in arm_joint_names(hand):
                out[name] = float(self.world.data.ctrl[self._act[name]])
        return out

    def close_gripper(self, hand: str, force: float = 30.0, *, timeout: float = 1.5) -> GripperState:
        """Close a gripper pushing with ``force`` [N]; returns its state once the fingers stop."""
        self._check_hand(hand)
        act = self._act[f"{hand}_grip"]
        lo = float(self.world.model.actuator_ctrlrange[act][0])
        if not 0.0 < force <= -lo:
            raise ControlError(f"gripper force {force} N out of range; valid: (0, {-lo}] N")
        self._grip_width.pop(hand, None)
        self.world.data.ctrl[act] = -force
        self._wait_fingers(hand, timeout)
        return self.gripper(hand)

    def open_gripper(self, hand: str, width: float | None = None, *, timeout: float = 1.5) -> GripperState:
        """Open a gripper fully, or to a finger gap of ``width`` [m] and hold it there.

        Pre-shaping the hand to the object: fully open (12 cm), the fingers reaching for
        the corn on the fridge shelf struck the oil bottle standing beside it.
        """
        self._check_hand(hand)
        if width is None:
            self._grip_width.pop(hand, None)
            self.world.data.ctrl[self._act[f"{hand}_grip"]] = 10.0
        else:
            if not 0.0 < width <= 2 * GEOMETRY.finger_travel:
                raise ControlError(
                    f"gripper width {width} m out of range; valid: (0, {2 * GEOMETRY.finger_travel}] m"
                )
            self._grip_width[hand] = float(width)
            self._hold_width(hand, float(width))
        self._wait_fingers(hand, timeout)
        return self.gripper(hand)

    def _hold_width(self, hand: str, width: float) -> None:
        """One step of the finger-gap servo: a force proportional to the gap's error."""
        a, b = finger_joint_names(hand)
        d = self.world.data
        gap = float(d.qpos[self._qadr[a]] + d.qpos[self._qadr[b]])
        error = width - gap
        force = 0.0 if abs(error) < GRIP_DEADBAND else GRIP_GAIN * error
        d.ctrl[self._act[f"{hand}_grip"]] = float(np.clip(force, -GRIP_HOLD_FORCE, GRIP_HOLD_FORCE))

    def _wait_fingers(self, hand: str, timeout: float) -> None:
        a, _ = finger_joint_names(hand)
        jid = int(mujoco.mj_name2id(self.world.model, mujoco.mjtObj.mjOBJ_JOINT, a))
        dof = int(self.world.model.jnt_dofadr[jid])
        self.world.step(0.15)
        self.world.run_until(lambda: abs(float(self.world.data.qvel[dof])) < 0.002, timeout)
        self.world.step(0.1)

    def look_at(self, point: npt.ArrayLike, *, timeout: float = 2.0) -> MotionResult:
        """Turn the head so that the camera looks at a world point."""
        start = self.world.time
        bx, by, byaw = self.base_pose()
        p = np.asarray(point, dtype=float)
        dx, dy = p[0] - bx, p[1] - by
        lx = math.cos(-byaw) * dx - math.sin(-byaw) * dy
        ly = math.sin(-byaw) * dx + math.cos(-byaw) * dy
        pan = math.atan2(ly, lx)
        tilt = math.atan2(GEOMETRY.head_z + 0.02 - p[2], math.hypot(lx, ly))
        return self.set_head(pan, tilt, timeout=timeout, start=start)

    def set_head(
        self, pan: float, tilt: float, *, timeout: float = 2.0, start: float | None = None
    ) -> MotionResult:
        """Command the pan-tilt head [rad]."""
        start = self.world.time if start is None else start
        for name, value in (("head_pan", pan), ("head_tilt", tilt)):
            lo, hi = self.world.model.actuator_ctrlrange[self._act[name]]
            self.world.data.ctrl[self._act[name]] = float(np.clip(value, lo, hi))

        def there() -> bool:
            q = self.joint_positions()
            return (
                abs(q["head_pan"] - self.world.data.ctrl[self._act["head_pan"]]) < 0.01
                and abs(q["head_tilt"] - self.world.data.ctrl[self._act["head_tilt"]]) < 0.01
            )

        ok = self.world.run_until(there, timeout)
        return MotionResult(ok, "" if ok else "head did not reach its target", 0.0, self.world.time - start)
