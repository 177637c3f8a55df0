"""OpenDoor and CloseDoor (the fridge): perceive the door, stand, pull the handle, push the panel.

Opening: perceive the handle and the hinge, drive to a stance facing the closed door,
grasp the handle, pull it along its arc to a first angle, let go, reach around the
panel's free edge and push it from the inside to the full opening angle. Closing: stand
south of the open panel and sweep the hand along the panel's outer side back to nearly
closed. Each motion follows the hinge's circle computed from the perceived handle and
hinge, so the door moves by physics only; the result is judged by perceiving the
hinge angle again. A door that does not move (blocked) makes the hand lose the handle
or the perceived angle stay small: ``Failure``.
"""

from __future__ import annotations

import math

import numpy as np

from knowledge.geometry import FloatArray
from skills.errors import SkillError
from skills.geometry import hand_orientation, rotate_z
from skills.interface import DoorReading, RobotInterface
from skills.statechart.behaviour import StateContext
from skills.states.base import RobotAction

__all__ = [
    "DOOR_BEHAVIOURS",
    "DoorFrame",
    "DoorStance",
    "DriveAround",
    "DriveTo",
    "LocateHandle",
    "PerceiveDoor",
    "PullHandle",
    "PushPanel",
    "ReturnToLandmark",
    "RotateWithDoor",
    "SwingStance",
    "VerifyDoor",
    "door_frame",
]


class DoorFrame:
    """The geometry of a hinged door from one reading: panel direction and motion at any angle."""

    def __init__(self, reading: DoorReading) -> None:
        self.hinge = np.array([reading.hinge[0], reading.hinge[1], 0.0])
        self.sign = float(reading.axis_sign)
        rel = np.array(reading.handle) - self.hinge
        self.handle_radius = float(math.hypot(rel[0], rel[1]))
        self.handle_height = float(reading.handle[2])
        flat = np.array([rel[0], rel[1], 0.0]) / self.handle_radius
        self._u0 = rotate_z(flat, -self.sign * reading.angle)  # panel direction when closed

    def along(self, angle: float) -> FloatArray:
        """Unit vector from the hinge along the panel at ``angle``."""
        return rotate_z(self._u0, self.sign * angle)

    def motion(self, angle: float) -> FloatArray:
        """Unit vector a panel point moves along when the angle grows."""
        return rotate_z(self.along(angle), self.sign * math.pi / 2)

    def point(self, angle: float, radius: float, height: float, offset: float = 0.0) -> FloatArray:
        """A point ``radius`` along the panel, ``offset`` along the motion, at ``height``."""
        p = self.hinge + radius * self.along(angle) + offset * self.motion(angle)
        p[2] = height
        return p


def door_frame(robot: RobotInterface, door: str) -> tuple[DoorFrame, DoorReading]:
    """Perceive ``door`` and build its frame (a door never seen has none: its angle is unknown)."""
    reading = robot.perceive_door(door)
    if not math.isfinite(reading.angle):
        raise SkillError(f"{door} was never seen: its angle is unknown")
    return DoorFrame(reading), reading


class DoorHand(RobotAction):
    """Inputs: ``hand`` (the hand the plan named), ``door``. Output ``hand``: the hand that works it.

    Why: the door motions (stance, pull, swing about the hinge) are laid out for the hand
    on the door's hinge side, where the arm stays clear of the swinging panel. The open and
    close operators only need the named hand empty and predict nothing about it, so when
    the hinge-side hand is free it does the work and the named one stays empty, as
    predicted. Event: ``Chosen``.
    """

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        hand, door = str(ctx.input["hand"]), str(ctx.input["door"])
        spec = next((d for d in robot.memory.scenario.world.doors if d.name == door), None)
        chosen = hand
        if spec is not None:
            hinge_hand = robot.hands[0] if str(spec.hinge) == "left" else robot.hands[-1]
            if not robot.gripper(hinge_hand).holding:
                chosen = hinge_hand
        ctx.set_output("hand", chosen)
        return "Chosen"


class PerceiveDoor(RobotAction):
    """Inputs: ``door``, ``open_angle`` [rad] (beyond it the door counts as open).
    Events: ``Closed``, ``Open``; output ``angle``."""

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        reading = robot.perceive_door(str(ctx.input["door"]))
        if not math.isfinite(reading.angle):
            raise SkillError(f"{reading.name} was never seen: its angle is unknown")
        ctx.set_output("angle", reading.angle)
        return "Open" if reading.angle > float(ctx.input["open_angle"]) else "Closed"


class DoorStance(RobotAction):
    """Where the base stands to work on a door.

    Inputs: ``door``, ``back`` [m] (from the closed door's plane, outward), ``side`` [m]
    (along the closed panel from the hinge, measured from the handle). Event ``Chosen``;
    output ``pose`` ([x, y, yaw], facing the closed door)."""

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        frame, _ = door_frame(robot, str(ctx.input["door"]))
        handle0 = frame.point(0.0, frame.handle_radius, 0.0)
        outward = frame.motion(0.0)  # opening moves the panel out, toward the room
        base = handle0 + float(ctx.input["back"]) * outward + float(ctx.input["side"]) * frame.along(0.0)
        yaw = math.atan2(-outward[1], -outward[0])
        ctx.set_output("pose", [float(base[0]), float(base[1]), yaw])
        return "Chosen"


class SwingStance(RobotAction):
    """Where the base stands to take the handle of a door opened to the perceived angle:
    the opening stance (``back``, ``side`` as in :class:`DoorStance`) turned about the hinge
    by how far the door is beyond ``arm_angle`` (the angle the arm alone pulls it to).

    Inputs: ``door``, ``back``, ``side``, ``arm_angle`` [rad]. Event ``Chosen``, output ``pose``."""

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        frame, reading = door_frame(robot, str(ctx.input["door"]))
        handle0 = frame.point(0.0, frame.handle_radius, 0.0)
        outward = frame.motion(0.0)
        base = handle0 + float(ctx.input["back"]) * outward + float(ctx.input["side"]) * frame.along(0.0)
        yaw = math.atan2(-outward[1], -outward[0])
        turn = frame.sign * max(reading.angle - float(ctx.input["arm_angle"]), 0.0)
        p = frame.hinge + rotate_z(base - frame.hinge, turn)
        ctx.set_output("pose", [float(p[0]), float(p[1]), yaw + turn])
        return "Chosen"


class DriveTo(RobotAction):
    """Inputs: ``pose`` ([x, y, yaw]), ``speed``, ``timeout``. Events: ``Arrived``, ``Blocked``."""

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        x, y, yaw = (float(v) for v in ctx.input["pose"])
        res = robot.move_base(x, y, yaw, speed=float(ctx.input["speed"]), timeout=float(ctx.input["timeout"]))
        if not res.success:
            return self.failed(ctx, "Blocked", f"the base did not arrive: {res.reason}")
        return "Arrived"


class LocateHandle(RobotAction):
    """Inputs: ``door``, ``look_time`` [s]. Looks at the handle; event ``Located`` with
    outputs ``handle`` (its perceived position) and ``approach`` (the horizontal direction
    into the handle's outer face at the perceived angle: straight at the closed door, turned
    with an open one, so that a hand taking the handle of an open door meets it square)."""

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        door = str(ctx.input["door"])
        robot.look_at(list(robot.perceive_door(door).handle))
        robot.wait(float(ctx.input["look_time"]))
        frame, reading = door_frame(robot, door)
        ctx.set_output("handle", list(reading.handle))
        ctx.set_output("approach", (-frame.motion(reading.angle)).tolist())
        return "Located"


class PullHandle(RobotAction):
    """Pull the grasped handle along its arc.

    Inputs: ``hand``, ``door``, ``to_angle`` [rad], ``step`` [rad], ``speed``, ``tolerance``,
    ``settle`` [s] (the wait after each step: the hand holding the handle lags its target by
    1.5-2 cm on the arc, and with the usual second of settling each step waited for nothing,
    13.5 s of a 38.8 s open), ``min_opening`` [m] (narrower means the fingers closed on nothing).
    Events: ``Pulled``, ``Slipped`` (the gripper lost the handle)."""

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        hand = str(ctx.input["hand"])
        frame, reading = door_frame(robot, str(ctx.input["door"]))
        target, step = float(ctx.input["to_angle"]), float(ctx.input["step"])
        n = max(1, math.ceil(abs(target - reading.angle) / step))
        hand_pos, _ = robot.hand_pose(hand)
        height = float(hand_pos[2])
        for k in range(1, n + 1):
            a = reading.angle + (target - reading.angle) * k / n
            p = frame.point(a, frame.handle_radius, height)
            quat = hand_orientation(-frame.motion(a))  # approach: into the panel's outer face
            robot.move_hand(
                hand,
                p.tolist(),
                quat,
                speed=float(ctx.input["speed"]),
                tolerance=float(ctx.input["tolerance"]),
                settle=float(ctx.input["settle"]),
            )
            if robot.gripper(hand).opening < float(ctx.input["min_opening"]):
                return self.failed(ctx, "Slipped", f"the handle slipped out of {hand}")
        return "Pulled"


class RotateWithDoor(RobotAction):
    """Swing the door further by turning the whole base about the hinge while the hand holds
    the handle: arm and hand stay fixed relative to the base, so the hand follows the
    handle's circle exactly. Used once the arm alone cannot follow the handle any more.

    Inputs: ``hand``, ``door``, ``to_angle`` [rad], ``step`` [rad], ``speed``, ``timeout``,
    ``min_opening`` [m]. Events: ``Swung``, ``Slipped``, ``Blocked``."""

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        hand = str(ctx.input["hand"])
        frame, reading = door_frame(robot, str(ctx.input["door"]))
        x0, y0, yaw0 = robot.base_pose()
        rel = np.array([x0, y0, 0.0]) - frame.hinge
        target, step = float(ctx.input["to_angle"]), float(ctx.input["step"])
        n = max(1, math.ceil(abs(target - reading.angle) / step))
        for k in range(1, n + 1):
            turn = frame.sign * (target - reading.angle) * k / n
            p = frame.hinge + rotate_z(rel, turn)
            res = robot.move_base(
                float(p[0]),
                float(p[1]),
                yaw0 + turn,
                speed=float(ctx.input["speed"]),
                timeout=float(ctx.input["timeout"]),
            )
            if robot.gripper(hand).opening < float(ctx.input["min_opening"]):
                return self.failed(ctx, "Slipped", f"the handle slipped out of {hand}")
            if not res.success:
                return self.failed(ctx, "Blocked", f"the base did not follow: {res.reason}")
        return "Swung"


def _detour(
    robot: RobotInterface, landmark: str, clearance: float, goal: tuple[float, float, float]
) -> list[tuple[float, float, float]]:
    """Waypoints to ``goal`` that stay ``clearance`` out of the landmark's furniture front:
    straight back from where the base is, across, then in."""
    node = robot.memory.prior.navigation.node(landmark)
    lx, ly, lyaw = float(node.x), float(node.y), float(node.yaw)
    heading = np.array([math.cos(lyaw), math.sin(lyaw)])
    back = heading * clearance
    x, y, yaw = robot.base_pose()

    def on_line(px: float, py: float) -> FloatArray:
        rel = np.array([px, py]) - np.array([lx, ly])
        return np.array([lx, ly]) + rel - (rel @ heading) * heading - back

    a, b = on_line(x, y), on_line(goal[0], goal[1])
    return [(float(a[0]), float(a[1]), yaw), (float(b[0]), float(b[1]), goal[2]), goal]


class DriveAround(RobotAction):
    """Drive to ``pose`` ([x, y, yaw]) around the front of landmark ``location`` (an open door
    stands there): back out by ``clearance``, across, in. Inputs: ``pose``, ``location``,
    ``clearance`` [m], ``speed``, ``timeout``. Events: ``Arrived``, ``Blocked``."""

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        goal = tuple(float(v) for v in ctx.input["pose"])
        for w in _detour(
            robot, str(ctx.input["location"]), float(ctx.input["clearance"]), (goal[0], goal[1], goal[2])
        ):
            res = robot.move_base(
                w[0], w[1], w[2], speed=float(ctx.input["speed"]), timeout=float(ctx.input["timeout"])
            )
            if not res.success:
                return self.failed(ctx, "Blocked", f"the base did not follow: {res.reason}")
        return "Arrived"


class ReturnToLandmark(RobotAction):
    """Drive back to landmark ``location`` around the open door in front of it (see
    :class:`DriveAround`). Inputs: ``location``, ``clearance`` [m], ``speed``, ``timeout``.
    Events: ``Arrived``, ``Blocked``."""

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        node = robot.memory.prior.navigation.node(str(ctx.input["location"]))
        goal = (float(node.x), float(node.y), float(node.yaw))
        for w in _detour(robot, str(ctx.input["location"]), float(ctx.input["clearance"]), goal):
            res = robot.move_base(
                w[0], w[1], w[2], speed=float(ctx.input["speed"]), timeout=float(ctx.input["timeout"])
            )
            if not res.success:
                return self.failed(ctx, "Blocked", f"the base did not follow: {res.reason}")
        return "Arrived"


class PushPanel(RobotAction):
    """Sweep the hand along the panel, pushing it from ``from_angle`` (or the perceived
    angle) to ``to_angle``.

    Inputs: ``hand``, ``door``, ``to_angle`` [rad], ``radius`` [m] (contact distance from
    the hinge), ``offset`` [m] (the hand's distance from the panel's face), ``beyond`` [m]
    (past the free edge when reaching around it), ``height`` [m], ``step`` [rad],
    ``speed``, ``tolerance``, ``settle`` [s] (the wait after each step along the panel, see
    :class:`PullHandle`). Events: ``Pushed``, ``Missed`` (the hand could not follow).
    """

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        hand = str(ctx.input["hand"])
        frame, reading = door_frame(robot, str(ctx.input["door"]))
        start, target = reading.angle, float(ctx.input["to_angle"])
        direction = 1.0 if target > start else -1.0
        r, off, h = float(ctx.input["radius"]), float(ctx.input["offset"]), float(ctx.input["height"])
        speed, tol = float(ctx.input["speed"]), float(ctx.input["tolerance"])

        def quat(a: float) -> tuple[float, float, float, float]:
            return hand_orientation(direction * frame.motion(a))

        edge = frame.handle_radius + float(ctx.input["beyond"])
        here = float(robot.hand_pose(hand)[0][2])
        for side in (
            direction,
            -direction,
        ):  # around the free edge at the current height, onto the pushing side
            around = frame.point(start, edge, here, side * off)
            robot.move_hand(hand, around.tolist(), quat(start), speed=speed, tolerance=tol)
        first = frame.point(start, r, h, -direction * off)
        if not robot.move_hand(hand, first.tolist(), quat(start), speed=speed, tolerance=tol).success:
            return self.failed(ctx, "Missed", f"{hand} could not reach the panel")
        step = float(ctx.input["step"])
        settle = float(ctx.input["settle"])  # the panel holds the hand back, as a handle does
        n = max(1, math.ceil(abs(target - start) / step))
        missed = 0
        for k in range(1, n + 1):
            a = start + (target - start) * k / n
            p = frame.point(a, r, h, -direction * off)
            res = robot.move_hand(hand, p.tolist(), quat(a), speed=speed, tolerance=tol, settle=settle)
            if not res.success:
                missed += 1
        if missed >= n:
            return self.failed(ctx, "Missed", f"{hand} could not follow the panel")
        return "Pushed"


class VerifyDoor(RobotAction):
    """Inputs: ``door``, ``want`` (``open`` | ``closed``), ``open_angle`` [rad], ``expect``
    [rad] (the angle the door should have now: where to look if it is out of view), ``look_time``.
    Events: ``Done`` when the perceived angle agrees, else ``NotDone``; output ``angle``."""

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        door = str(ctx.input["door"])
        reading = robot.perceive_door(door)
        if not reading.seen:  # look where the handle should be now, then where it was last seen
            frame = DoorFrame(reading)
            expected = frame.point(float(ctx.input["expect"]), frame.handle_radius, frame.handle_height)
            for point in (expected.tolist(), list(reading.handle)):
                robot.look_at(point)
                robot.wait(float(ctx.input["look_time"]))
                reading = robot.perceive_door(door)
                if reading.seen:
                    break
        ctx.set_output("angle", reading.angle)
        is_open = reading.angle > float(ctx.input["open_angle"])
        want_open = str(ctx.input["want"]) == "open"
        if reading.seen:
            robot.memory.working.tell("open", (door,), is_open, source="perception", time=robot.memory_time())
        if not reading.seen:
            return self.failed(ctx, "NotDone", f"{door} not seen after the motion")
        if is_open != want_open:
            return self.failed(
                ctx, "NotDone", f"{door} seen at {reading.angle:.2f} rad: not {ctx.input['want']}"
            )
        return "Done"


DOOR_BEHAVIOURS = {
    "DoorHand": DoorHand,
    "PerceiveDoor": PerceiveDoor,
    "DoorStance": DoorStance,
    "DriveTo": DriveTo,
    "SwingStance": SwingStance,
    "LocateHandle": LocateHandle,
    "PullHandle": PullHandle,
    "PushPanel": PushPanel,
    "RotateWithDoor": RotateWithDoor,
    "ReturnToLandmark": ReturnToLandmark,
    "DriveAround": DriveAround,
    "VerifyDoor": VerifyDoor,
}
