"""Motion states: a hand to a pose, arm joints to angles, the base to a work pose, stow, stop."""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from knowledge.scenario.model import floor_footprints
from skills.errors import InvalidSkillInput
from skills.geometry import (
    Footprint,
    approach_direction,
    approach_orientation,
    clear_advance,
    hand_orientation,
    heading_vectors,
    horizontal,
    step_is_clear,
)
from skills.interface import RobotInterface
from skills.object_shape import quat_matrix
from skills.statechart.behaviour import StateContext
from skills.states.base import RobotAction, motion_reason, vector

__all__ = [
    "BackOffHand",
    "MoveHandTo",
    "MoveJoints",
    "RepositionBase",
    "StopRobot",
    "StowArms",
    "Withdraw",
    "base_can_reach",
    "base_reach",
    "map_footprints",
    "withdraw_hand",
]


def map_footprints(robot: RobotInterface) -> list[Footprint]:
    """What of the map's fixed furniture stands on the floor (a table's legs: the base fits
    under its top); movable pieces, such as the chair, stand where the person left them,
    not where the map has them."""
    return [fp for f in robot.memory.scenario.world.furniture if not f.movable for fp in floor_footprints(f)]


def base_reach(
    robot: RobotInterface, inputs: Mapping[str, Any], advance: float, shift: float
) -> tuple[float, float | None]:
    """The base step actually taken towards ``advance`` (and ``shift``), and how far short of
    ``advance`` the arm must then reach, or None where that is beyond ``reach_slack``.

    The step is limited by ``max_advance`` and, where the profile gives the base's half
    extents (``base_half_length``, ``base_half_width``), by the map's furniture, kept
    ``furniture_gap`` away (:func:`skills.geometry.clear_advance`).
    """
    limit = float(inputs["max_advance"])
    if advance > 0.0 and inputs.get("base_half_length") is not None:
        half = (float(inputs["base_half_length"]), float(inputs["base_half_width"]))
        free = clear_advance(
            robot.base_pose(), half, advance, shift, map_footprints(robot), float(inputs["furniture_gap"])
        )
        limit = min(limit, free)
    if advance <= limit + 1e-6:
        return advance, 0.0
    short = advance - limit
    return limit, (short if short <= float(inputs["reach_slack"]) + 1e-6 else None)


def base_can_reach(robot: RobotInterface, inputs: Mapping[str, Any], advance: float, shift: float) -> bool:
    """Whether :func:`base_reach` would take ``advance``: one test of the pose ``reach_slack``
    short of it against the furniture, for ranking many candidate targets at once."""
    nearest = advance - float(inputs["reach_slack"])
    if nearest > float(inputs["max_advance"]) + 1e-6:
        return False
    if nearest <= 0.0 or inputs.get("base_half_length") is None:
        return True
    half = (float(inputs["base_half_length"]), float(inputs["base_half_width"]))
    return step_is_clear(
        robot.base_pose(), half, nearest, shift, map_footprints(robot), float(inputs["furniture_gap"])
    )


class MoveHandTo(RobotAction):
    """Move a hand's grasp frame to a point given relative to a target.

    Inputs: ``hand``; ``target`` (vector3; with ``relative: true`` the hand's current
    position is the target); ``back`` [m] along the approach direction (positive: short
    of the target), ``up`` [m] along world z; ``pitch`` [rad] of the approach below the
    base's heading; ``approach`` (optional vector3, world: used instead of ``pitch``, as
    for a grasp from above); ``hand_z`` (optional vector3, world, with ``approach``: the
    grasp frame's z axis, which turns the fingers' closing axis about the approach);
    ``keep_orientation`` (keep the hand's current orientation);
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
            if inp.get("hand_z") is not None:  # the fingers' closing axis is given too
                quat = hand_orientation(approach, vector(inp["hand_z"], "MoveHandTo.hand_z"))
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
        if not res.success:
            return self.failed(ctx, "Missed", motion_reason(res, f"{hand} to {np.round(goal, 3).tolist()}"))
        return "Reached"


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
        if not res.success:
            return self.failed(ctx, "Missed", f"{hand} joints: {res.reason}")
        return "Moved"


def _joint(current: dict[str, float], suffix: str) -> str:
    matches = [n for n in current if n.endswith(suffix)]
    if len(matches) != 1:
        raise InvalidSkillInput(
            f"joint {suffix!r} matches {matches or 'none'} of the arm's joints {sorted(current)}; "
            "name the end of exactly one of them"
        )
    return matches[0]


class RepositionBase(RobotAction):
    """Step the base (keeping its heading) so that ``target`` lies where ``hand`` works best.

    Inputs: ``hand``, ``target`` (vector3), ``forward`` [m] (best distance of the target
    ahead of the base centre), ``lateral`` [m] (to the hand's side), ``max_advance``,
    ``max_retreat`` [m] (how far the base may move along its heading; furniture is
    ahead), ``reach_slack`` [m] (a target up to this much beyond ``max_advance``, or beyond
    where the map's furniture stops the base, is still taken: the base steps the most it
    may and the arm reaches a little farther), ``base_half_length``, ``base_half_width``
    [m] (the base's footprint, optional: without them the furniture is not checked),
    ``furniture_gap`` [m] (kept between the base and the furniture),
    ``max_shift`` [m] (sideways), ``speed`` [m/s], ``timeout`` [s],
    ``deadband`` [m] (smaller corrections are skipped), ``location`` (optional: where the
    target lies) and ``inside_lateral`` [m] (used instead of ``lateral`` when that location
    is behind a door, such as the fridge shelf).

    Events: ``Done``, ``OutOfReach`` (the step needed exceeds the limits), ``Blocked`` (the
    base is driven back to where it started, off whatever stopped it).
    """

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        inp = ctx.input
        hand = str(inp["hand"])
        p = vector(inp["target"], "RepositionBase.target")
        x, y, yaw = robot.base_pose()
        sign = 1.0 if hand == robot.hands[0] else -1.0
        lateral = float(inp["lateral"])
        location = inp.get("location")
        if location and robot.memory.scenario.world.location(str(location)).behind is not None:
            # reaching in through a door: the elbow must clear its frame
            lateral = float(inp["inside_lateral"])
        forward, left = heading_vectors(yaw)
        rel = p[:2] - np.array([x, y])
        ahead, side = float(rel @ forward[:2]), float(rel @ left[:2])
        advance = ahead - float(inp["forward"])
        shift = side - sign * lateral
        # as far as the base may go (its limit, the furniture ahead): the arm reaches the rest
        step, short = base_reach(robot, inp, advance, shift)
        if (
            short is None
            or -advance > float(inp["max_retreat"]) + 1e-6
            or abs(shift) > float(inp["max_shift"])
        ):
            ctx.set_output("advance", advance)
            ahead_room = (
                f"{step:.2f} m ahead before the furniture, "
                if short is None and step < float(inp["max_advance"])
                else ""
            )
            return self.failed(
                ctx,
                "OutOfReach",
                f"the target is {advance:+.2f} m ahead of and {shift:+.2f} m beside where {hand} works best "
                f"(the base may step {inp['max_advance']} m ahead, {ahead_room}{inp['max_retreat']} m back, "
                f"{inp['max_shift']} m sideways)",
            )
        advance = step
        if math.hypot(advance, shift) < float(inp["deadband"]):
            return "Done"
        goal = np.array([x, y]) + advance * forward[:2] + shift * left[:2]
        res = robot.move_base(
            float(goal[0]), float(goal[1]), yaw, speed=float(inp["speed"]), timeout=float(inp["timeout"])
        )
        if not res.success:
            # Blocked (an open door, a chair): back to where the step started, off the obstacle,
            # so that the arms can tuck and the base can drive on.
            robot.move_base(x, y, yaw, speed=float(inp["speed"]), timeout=float(inp["timeout"]))
            return self.failed(ctx, "Blocked", f"the base could not step to the work pose: {res.reason}")
        return "Done"


class BackOffHand(RobotAction):
    """Step the base straight back along the way ``hand``'s fingers point, the arm held still,
    so that open fingers slide off what they held the way they went in.

    Why: after the fridge door's swing the arm is folded against the body with the handle
    between the open fingers. Drawing the hand back with the arm moved it 2-3 cm at most
    (the wrist's reorientation is out of reach), and the tuck that followed dragged a
    fingertip across the bar and swung the door back from 1.9 to 1.5 rad, into the path
    of the drive back to the landmark. Backing the base along its heading, 8 degrees off
    the fingers' axis, hooked a fingertip behind the bar and the door came along.

    Inputs: ``hand``, ``distance`` [m], ``speed`` [m/s], ``timeout`` [s]. The fingers' axis
    is projected onto the floor; a hand pointing down backs off along the base's heading.
    Events: ``Backed``, ``Blocked`` (the base stopped short; it stays where it stopped).
    """

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        hand = str(ctx.input["hand"])
        _, quat = robot.hand_pose(hand)
        x, y, yaw = robot.base_pose()
        flat = horizontal(quat_matrix(quat)[:, 0], min_norm=0.5)
        if flat is None:  # the fingers point down: back off along the heading
            flat = heading_vectors(yaw)[0]
        d = float(ctx.input["distance"])
        res = robot.move_base(
            x - d * float(flat[0]),
            y - d * float(flat[1]),
            yaw,
            speed=float(ctx.input["speed"]),
            timeout=float(ctx.input["timeout"]),
        )
        if not res.success:
            return self.failed(ctx, "Blocked", f"the base did not back off {hand}: {res.reason}")
        return "Backed"


def withdraw_hand(
    robot: RobotInterface,
    hand: str,
    *,
    clear: float,
    lift: float,
    speed: float,
    tolerance: float,
    max_back: float,
    base_speed: float,
    base_timeout: float,
    duration: float,
    tuck: bool = True,
) -> str:
    """Bring one arm back to a pose from which every skill can start; returns why not ("" if it did).

    Why: tucking by joint interpolation from a hand deep inside furniture (a fridge shelf)
    sweeps the elbow through its walls, and the stuck arm then holds the base too. So an
    empty hand is opened, then drawn straight back along the base's heading (lifted by
    ``lift`` [m], keeping its orientation) until it is no more than ``clear`` [m] ahead of
    the base centre; if the arm cannot do that (no motion or blocked), the base backs
    away by the missing distance (at most ``max_back`` [m], giving up after
    ``base_timeout`` [s]): the arm comes out the way it went in. Then, with ``tuck``, an
    empty arm goes to its rest posture over ``duration`` [s]; a holding arm keeps its object.
    """
    holding = robot.gripper(hand).holding
    if not holding:
        robot.open_gripper(hand)
    pos, quat = robot.hand_pose(hand)
    x, y, yaw = robot.base_pose()
    forward, _ = heading_vectors(yaw)
    here = np.asarray(pos, dtype=float)
    ahead = float((here[:2] - np.array([x, y])) @ forward[:2])
    why = ""
    if ahead > clear + tolerance:
        out = here - (ahead - clear) * forward + np.array([0.0, 0.0, lift])
        res = robot.move_hand(hand, out.tolist(), quat, speed=speed, tolerance=tolerance)
        if not res.success:
            back = min(ahead - clear, max_back)
            moved = robot.move_base(
                x - back * float(forward[0]),
                y - back * float(forward[1]),
                yaw,
                speed=base_speed,
                timeout=base_timeout,
            )
            if not moved.success:
                why = f"{hand} stuck {ahead:.2f} m ahead ({res.reason}); backing away: {moved.reason}"
    if tuck and not holding:
        res = robot.move_arm_joints(hand, robot.rest_posture(hand), duration=duration)
        if not res.success:
            why = why or f"{hand} did not reach its rest posture: {res.reason}"
    return why


def _withdraw(ctx: StateContext, robot: RobotInterface, hand: str, tolerance: float) -> str:
    """:func:`withdraw_hand` with the state's inputs."""
    inp = ctx.input
    return withdraw_hand(
        robot,
        hand,
        clear=float(inp["clear"]),
        lift=float(inp["lift"]),
        speed=float(inp["speed"]),
        tolerance=tolerance,
        max_back=float(inp["max_back"]),
        base_speed=float(inp["base_speed"]),
        base_timeout=float(inp["base_timeout"]),
        duration=float(inp["duration"]),
    )


class Withdraw(RobotAction):
    """Draw one hand out of where it reached and tuck it (see :func:`withdraw_hand`).

    The recovery of every failed manipulation: whatever failed, the robot is left with
    the arm out of the furniture and at rest (the gripper open) or, if it still holds
    its object, holding it. Inputs: ``hand``, ``clear``, ``lift``, ``speed``,
    ``tolerance``, ``max_back``, ``base_speed``, ``base_timeout``, ``duration`` (profile defaults).
    Events: ``Withdrawn`` or ``Missed``.
    """

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        why = _withdraw(ctx, robot, str(ctx.input["hand"]), float(ctx.input["tolerance"]))
        return self.failed(ctx, "Missed", why) if why else "Withdrawn"


class StowArms(RobotAction):
    """Tuck every arm whose gripper holds nothing, drawing a hand that still reaches into
    furniture out first (:func:`withdraw_hand`); a holding arm keeps its object, drawn back
    to no more than ``carry_clear`` [m] ahead of the base (a bottle grasped from the fridge
    shelf stayed 0.6 m ahead after the base stepped back, and the drive swept it into the
    fridge's side wall).

    Inputs: ``duration`` [s], ``tolerance`` [rad] (an arm this close to rest is left),
    ``carry_clear`` [m] and :class:`Withdraw`'s. Events: ``Stowed`` or ``Missed``.
    """

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        whys = []
        inp = ctx.input
        for hand in robot.hands:
            if robot.gripper(hand).holding:
                why = withdraw_hand(
                    robot,
                    hand,
                    clear=float(inp["carry_clear"]),
                    lift=0.0,
                    speed=float(inp["speed"]),
                    tolerance=float(inp["hand_tolerance"]),
                    max_back=float(inp["max_back"]),
                    base_speed=float(inp["base_speed"]),
                    base_timeout=float(inp["base_timeout"]),
                    duration=float(inp["duration"]),
                    tuck=False,
                )
                if why:
                    whys.append(why)
                continue
            current = robot.arm_joints(hand)
            rest = robot.rest_posture(hand)
            if max(abs(current[j] - rest[j]) for j in rest) < float(ctx.input["tolerance"]):
                continue
            why = _withdraw(ctx, robot, hand, float(ctx.input["hand_tolerance"]))
            if why:
                whys.append(why)
        return self.failed(ctx, "Missed", "; ".join(whys)) if whys else "Stowed"


class StopRobot(RobotAction):
    """Stop every motion now. Event: ``Stopped``."""

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        robot.stop()
        return "Stopped"
