"""Wipe's own states: press the held sponge onto a surface by force, and stroke it there.

The press is felt, not placed: a surface stands where the map says only to within the
base's estimate and the arm's reach, and a hand sent 5 mm below the sponge's resting
height met the counter, stopped short and then stroked where it had stopped, touching on
about half of the strokes with 0 to 9 N. The wrist's force/torque sensor reads the
surface pushing the sponge up as a vertical load lighter than the sponge's weight in the
air; ``PressDown`` lowers the hand until that difference reaches the pressing force, and
``WipeStrokes`` follows the surface, a step up or down after each piece of a stroke, to
keep it. ``cleaned`` itself is not observable: Success means the sponge was felt on the
surface along the strokes and is still held; the executor writes the effect into memory.
"""

from __future__ import annotations

import math

import numpy as np

from skills.geometry import heading_vectors
from skills.grip import weigh
from skills.interface import RobotInterface
from skills.statechart.interpreter import StateContext
from skills.states.base import RobotAction

__all__ = ["WIPE_BEHAVIOURS", "PressDown", "WipeStrokes"]

#: [s] how long each reading of the press averages the wrist (noise 0.06 N per sample)
FEEL = 0.06


def pressing_force(robot: RobotInterface, hand: str, free_load: float, seconds: float = FEEL) -> float:
    """How hard the surface pushes back on what ``hand`` holds [N]: its weight in the air
    (``free_load``, the wrist's vertical load then) less the load now."""
    return free_load - weigh(robot, hand, seconds).load


class PressDown(RobotAction):
    """Inputs: ``hand``, ``force`` [N] (the press to reach), ``step`` [m] (each step down),
    ``reach`` [m] (how far below the hand's start to search), ``speed`` [m/s]. The hand
    starts over the patch, the sponge clear of it. Outputs ``free_load`` [N] (the wrist's
    load with the sponge in the air) and ``height`` [m] (the hand's commanded height when
    the press was reached). Events: ``Pressed``, ``NoContact``."""

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        hand = str(ctx.input["hand"])
        force, step = float(ctx.input["force"]), float(ctx.input["step"])
        reach, speed = float(ctx.input["reach"]), float(ctx.input["speed"])
        pos, quat = robot.hand_pose(hand)
        free = weigh(robot, hand, 0.2).load
        x, y, z0 = (float(v) for v in pos)
        felt = 0.0
        for k in range(1, max(1, math.ceil(reach / step)) + 1):
            z = z0 - k * step
            robot.move_hand(hand, (x, y, z), quat, speed=speed, tolerance=step)
            felt = pressing_force(robot, hand, free)
            if felt >= force:
                ctx.set_output("free_load", free)
                ctx.set_output("height", z)
                return "Pressed"
        return self.failed(
            ctx,
            "NoContact",
            f"{hand} felt no surface within {reach:.3f} m below the patch "
            f"(at most {felt:.1f} N of the {force:.1f} N press)",
        )


class WipeStrokes(RobotAction):
    """Inputs: ``hand``, ``length`` [m] (of a stroke), ``strokes``, ``speed`` [m/s],
    ``tolerance`` [m]; the press: ``free_load`` and ``height`` (from :class:`PressDown`),
    ``force`` [N], ``step`` [m] (the height's correction per piece), ``follow`` [m] (how
    far the height may go from where the press was felt), ``piece`` [m] (a
    stroke is felt after each piece this long), ``min_contact`` (the share of pieces that
    must end with the sponge felt on the surface). Strokes go sideways (along the base's
    left axis) around the hand's position, keeping its orientation. Outputs
    ``contact_share`` and ``mean_force`` [N]. Events: ``Wiped``, ``Dropped``,
    ``LostContact``."""

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        hand = str(ctx.input["hand"])
        pos, quat = robot.hand_pose(hand)
        free, force = float(ctx.input["free_load"]), float(ctx.input["force"])
        step, piece = float(ctx.input["step"]), float(ctx.input["piece"])
        speed, tolerance = float(ctx.input["speed"]), float(ctx.input["tolerance"])
        pressed = height = float(ctx.input["height"])
        # a sponge slipping up between the fingers feels like a surface giving way: the
        # height follows within ``follow`` of the press, not down until the fingers touch
        follow = float(ctx.input["follow"])
        centre = np.array([float(pos[0]), float(pos[1])])
        _, _, yaw = robot.base_pose()
        _, left = heading_vectors(yaw)
        side = np.asarray(left, dtype=float)[:2]
        half = float(ctx.input["length"]) / 2
        # the strokes' ends: out to one side, across to the other and back, then home
        ends = [half if k % 2 == 0 else -half for k in range(int(ctx.input["strokes"]))] + [0.0]
        here, felt, touched = 0.0, [], 0
        for end in ends:
            n = max(1, math.ceil(abs(end - here) / piece))
            for i in range(1, n + 1):
                s = here + (end - here) * i / n
                xy = centre + s * side
                robot.move_hand(hand, (xy[0], xy[1], height), quat, speed=speed, tolerance=tolerance)
                if not robot.gripper(hand).holding:
                    return self.failed(ctx, "Dropped", f"{hand} lost the tool while wiping")
                f = pressing_force(robot, hand, free)
                felt.append(f)
                touched += f >= 0.3 * force
                # follow the surface: down where it gives way, up where it pushes harder
                if f < 0.7 * force:  # two steps where it was not felt at all
                    down = 2 * step if f < 0.3 * force else step
                    height = max(height - down, pressed - follow)
                elif f > 1.5 * force:
                    height = min(height + step, pressed + follow)
            here = end
        share = touched / len(felt)
        ctx.set_output("contact_share", share)
        ctx.set_output("mean_force", float(np.mean(felt)))
        if share < float(ctx.input["min_contact"]):
            return self.failed(
                ctx,
                "LostContact",
                f"{hand} felt the surface at the end of {share:.0%} of the strokes' pieces "
                f"(mean {np.mean(felt):.1f} N; {ctx.input['min_contact']:.0%} needed)",
            )
        return "Wiped"


WIPE_BEHAVIOURS = {"PressDown": PressDown, "WipeStrokes": WipeStrokes}
