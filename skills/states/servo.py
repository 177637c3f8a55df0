"""VisualServo: re-localize the object with the camera, then move the hand onto it.

The approach starts from a pose computed from an earlier estimate; just before the hand
closes in, the head looks again and the grasp point is corrected by what the camera sees
now. A correction larger than ``max_correction`` means the object moved (knocked away):
the state reports ``Lost`` instead of chasing it.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from knowledge.geometry import FloatArray
from skills.geometry import approach_direction, hand_orientation
from skills.interface import MotionOutcome, RobotInterface
from skills.statechart.behaviour import StateContext
from skills.states.base import RobotAction, vector
from skills.states.perception import believed_position

__all__ = ["VisualServo"]


def _steps(limit: float, step: float) -> list[float]:
    """0, step, 2 step, ... up to ``limit`` [m]."""
    n = int(limit / step + 1e-9) if step > 0 else 0
    return [k * step for k in range(n + 1)]


class VisualServo(RobotAction):
    """Inputs: ``hand``, ``object``, ``target`` (vector3: the grasp point the approach used),
    ``offset`` (vector3: from the object's centre to the grasp point),
    ``above`` [m] (grasp point above the object's centre), ``pitch`` [rad],
    ``max_correction`` [m], ``look_time`` [s], ``steps`` (correction cycles), ``speed``
    [m/s], ``tolerance`` [m].

    ``keep_orientation``: the hand keeps the orientation it has (a hand carrying a bottle
    over a bowl keeps it upright) and closes in along the line from where it is, instead of
    turning to the side grasp's ``pitch``; ``continuous``: ask the robot to keep the arm's
    configuration continuous (true for fingers around an object).

    ``shorten`` [m], ``shorten_step`` [m]: when the arm finds no motion onto the grasp
    point or ends off it (deep in a fridge the elbow meets the wall), it closes in up to
    ``shorten`` less deep along the approach, in steps: the object then sits that much nearer the finger
    tips, still between the pads (the gripper's sensing, not this state, says whether it
    holds). Each of these keeps the hand within ``line_tolerance`` [m] of its line (a try
    whose line runs through the point where an earlier one could not be kept is skipped: it
    would fail there too, after as many IK solves); only when none can does a last try go to
    the full depth however the arm gets there. Deep in
    the fridge the forearm over the shelf's edge held the arm 2 cm off the line 4 cm short
    of the corn; followed anyway, the hand swerved and its finger toppled the oil bottle
    beside the can (2 of 50 bench grasps), while closing in 1 cm less deep kept to the line.

    Events: ``Reached``, ``Lost`` (the object is no longer where it was), ``Missed`` (the
    hand did not arrive). Output ``position``: the object position used.
    """

    @staticmethod
    def _close_in(
        robot: RobotInterface,
        hand: str,
        goal: FloatArray,
        approach: FloatArray,
        quat: tuple[float, float, float, float],
        inp: Mapping[str, Any],
    ) -> MotionOutcome:
        res = MotionOutcome(False, "no motion tried")
        line = float(inp["line_tolerance"])
        here = np.asarray(robot.hand_pose(hand)[0])
        tries = [(short, line) for short in _steps(float(inp["shorten"]), float(inp["shorten_step"]))]
        kept = math.inf  # how far from the hand along its line a bounded try could keep to it [m]
        for short, bound in [*tries, (0.0, None)]:
            end = goal - short * approach
            length = float(np.linalg.norm(end - here))
            if bound is not None and length > kept:
                continue  # its line passes where the last one could not be kept: it fails there too
            res = robot.move_hand(
                hand,
                end.tolist(),
                quat,
                speed=float(inp["speed"]),
                tolerance=float(inp["tolerance"]),
                continuous=bool(inp["continuous"]),
                line_tolerance=bound,
            )
            if res.success:
                return res
            if res.failed_at is not None and res.failed_at < 1.0:
                kept = min(kept, res.failed_at * length)
        return res

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        inp = ctx.input
        hand, name = str(inp["hand"]), str(inp["object"])
        offset = vector(inp["offset"], "VisualServo.offset")
        target = vector(inp["target"], "VisualServo.target") - offset  # the object's centre
        steps = max(int(inp["steps"]), 1)
        res = None
        for i in range(steps):
            robot.look_at(target.tolist())
            if name in robot.perceive(float(inp["look_time"])):
                seen = believed_position(robot, name)
                if seen is not None:
                    now = np.asarray(seen)
                    if float(np.linalg.norm(now[:2] - target[:2])) > float(inp["max_correction"]):
                        ctx.set_output("position", (now + offset).tolist())
                        moved = float(np.linalg.norm(now[:2] - target[:2]))
                        return self.failed(
                            ctx, "Lost", f"{name} is {moved:.3f} m from where the approach aimed: it moved"
                        )
                    target = now
            end = target + offset + np.array([0.0, 0.0, float(inp["above"])])
            if inp["keep_orientation"]:
                here, quat = robot.hand_pose(hand)
                run = end - np.asarray(here)
                approach = run / max(float(np.linalg.norm(run)), 1e-9)
            else:
                _, _, yaw = robot.base_pose()
                approach = approach_direction(yaw, float(inp["pitch"]))
                quat = hand_orientation(approach)
            # Close in over the steps: the last step ends on the grasp point.
            back = (steps - 1 - i) * float(inp["tolerance"])
            res = self._close_in(robot, hand, end - back * approach, approach, quat, inp)
        ctx.set_output("position", (target + offset).tolist())
        if res is None or not res.success:
            why = "no motion" if res is None else res.reason
            return self.failed(ctx, "Missed", f"{hand} did not reach the grasp point: {why}")
        return "Reached"
