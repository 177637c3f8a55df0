"""Motion states: a hand to a pose, arm joints to angles, the base to a work pose, stow, stop."""

from __future__ import annotations

import math

import numpy as np

from skills.geometry import approach_direction, approach_orientation, hand_orientation, heading_vectors
from skills.interface import RobotInterface
from skills.statechart.interpreter import StateContext
from skills.states.base import RobotAction, vector

__all__ = ["MoveHandTo", "MoveJoints", "RepositionBase", "StopRobot", "StowArms"]


class MoveHandTo(RobotAction):
    """Move a hand's grasp frame to a point given relative to a target.

    Inputs: ``hand``; ``target`` (vector3; with ``relative: true`` the hand's current
    position is the target); ``back`` [m] along the approach direction (positive: short
    of the target), ``up`` [m] along world z; ``pitch`` [rad] of the approach below the
    base's heading; ``approach`` (optional vector3, world: used instead of ``pitch``, as
    for a grasp from above); ``keep_orientation`` (keep the hand's current orientation);
    ``speed`` [m/s]; ``tolerance`` [m].

    Events: ``Reached`` or ``Missed``. Output ``position``: where the hand ended.
    """

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        inp = ctx.input
        hand = str(inp["hand"])
        here, here_quat = robot.hand_pose(hand)
        base = np.array(here) if inp.get("relative") else vector(inp["target"], "MoveHandTo.target")
        _, _, yaw = robot.base_pose()
        given = inp.get("approach")
        if given is not None:
            approach = vector(given, "MoveHandTo.approach")
            approach = approach / np.linalg.norm(approach)
            quat = approach_orientation(approach, yaw)
        else:
            approach = approach_direction(yaw, float(inp["pitch"]))
            quat = hand_orientation(approach)
        goal = base - float(inp["back"]) * approach + np.array([0.0, 0.0, float(inp["up"])])
        if inp.get("keep_orientation"):
            quat = here_quat
        res = robot.move_hand(
            hand, goal.tolist(), quat, speed=float(inp["speed"]), tolerance=float(inp["tolerance"])
        )
        ctx.set_output("position", list(robot.hand_pose(hand)[0]))
        return "Reached" if res.success else "Missed"


class MoveJoints(RobotAction):
    """Move an arm's joints.

    Inputs: ``hand``; ``posture`` (``rest`` for the tucked posture, or ``none``);
    ``joints`` (dict joint-suffix -> angle [rad], absolute, applied over the posture);
    ``offsets`` (dict joint-suffix -> angle added to the current angle); ``duration`` [s].
    Joint suffixes (``wrist_roll``) are matched against the arm's joint names.

    Events: ``Moved`` or ``Missed``.
    """

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        hand = str(ctx.input["hand"])
        current = robot.arm_joints(hand)
        target: dict[str, float] = {}
        if str(ctx.input["posture"]) == "rest":
            target.update(robot.rest_posture(hand))
        for suffix, value in dict(ctx.input["joints"]).items():
            target[_joint(current, suffix)] = float(value)
        for suffix, value in dict(ctx.input["offsets"]).items():
            name = _joint(current, suffix)
            target[name] = current[name] + float(value)
        res = robot.move_arm_joints(hand, target, duration=float(ctx.input["duration"]))
        return "Moved" if res.success else "Missed"


def _joint(current: dict[str, float], suffix: str) -> str:
    matches = [n for n in current if n.endswith(suffix)]
    if len(matches) != 1:
        raise KeyError(f"joint {suffix!r} matches {matches or 'none'} of the arm's joints {sorted(current)}")
    return matches[0]


class RepositionBase(RobotAction):
    """Step the base (keeping its heading) so that ``target`` lies where ``hand`` works best.

    Inputs: ``hand``, ``target`` (vector3), ``forward`` [m] (best distance of the target
    ahead of the base centre), ``lateral`` [m] (to the hand's side), ``max_advance``,
    ``max_retreat`` [m] (how far the base may move along its heading; furniture is
    ahead), ``max_shift`` [m] (sideways), ``speed`` [m/s], ``timeout`` [s],
    ``deadband`` [m] (smaller corrections are skipped), ``location`` (optional: where the
    target lies) and ``inside_lateral`` [m] (used instead of ``lateral`` when that location
    is behind a door, such as the fridge shelf).

    Events: ``Done``, ``OutOfReach`` (the step needed exceeds the limits), ``Blocked``.
    """

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        inp = ctx.input
        hand = str(inp["hand"])
        p = vector(inp["target"], "RepositionBase.target")
        x, y, yaw = robot.base_pose()
        forward, left = heading_vectors(yaw)
        rel = p[:2] - np.array([x, y])
        ahead, side = float(rel @ forward[:2]), float(rel @ left[:2])
        sign = 1.0 if hand == robot.hands[0] else -1.0
        advance = ahead - float(inp["forward"])
        lateral = float(inp["lateral"])
        location = inp.get("location")
        if location and robot.memory.scenario.world.location(str(location)).behind is not None:
            lateral = float(
                inp["inside_lateral"]
            )  # reaching in through a door: the elbow must clear its frame
        shift = side - sign * lateral
        if (
            advance > float(inp["max_advance"]) + 1e-6
            or -advance > float(inp["max_retreat"]) + 1e-6
            or abs(shift) > float(inp["max_shift"])
        ):
            ctx.set_output("advance", advance)
            return "OutOfReach"
        if math.hypot(advance, shift) < float(inp["deadband"]):
            return "Done"
        goal = np.array([x, y]) + advance * forward[:2] + shift * left[:2]
        res = robot.move_base(
            float(goal[0]), float(goal[1]), yaw, speed=float(inp["speed"]), timeout=float(inp["timeout"])
        )
        return "Done" if res.success else "Blocked"


class StowArms(RobotAction):
    """Tuck every arm whose gripper holds nothing (a holding arm keeps its carry pose).

    Inputs: ``duration`` [s]. Events: ``Stowed`` or ``Missed``.
    """

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        ok = True
        for hand in robot.hands:
            if robot.gripper(hand).holding:
                continue
            current = robot.arm_joints(hand)
            rest = robot.rest_posture(hand)
            if max(abs(current[j] - rest[j]) for j in rest) < float(ctx.input["tolerance"]):
                continue
            ok = robot.move_arm_joints(hand, rest, duration=float(ctx.input["duration"])).success and ok
        return "Stowed" if ok else "Missed"


class StopRobot(RobotAction):
    """Stop every motion now. Event: ``Stopped``."""

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        robot.stop()
        return "Stopped"
