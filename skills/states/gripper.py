"""ShapeGripper: open a gripper, or close it with a force and report whether it holds something."""

from __future__ import annotations

from skills.errors import InvalidSkillInput
from skills.interface import RobotInterface
from skills.statechart.behaviour import StateContext
from skills.states.base import RobotAction

__all__ = ["ShapeGripper"]


class ShapeGripper(RobotAction):
    """Inputs: ``hand``, ``shape`` (``open`` | ``close``), ``width`` [m] (optional: open only
    to this finger gap plus ``open_margin`` [m], pre-shaped to the object, so that the
    fingers do not strike its neighbours), ``force`` [N], ``min_opening`` [m],
    ``touch_force`` [N] (if > 0, the fingers first close with this force until they stop
    on the object, and only then squeeze with ``force``: fingers arriving fast at full
    force can push a pad through a thin container wall, which then holds the pad at release).

    ``tare`` (optional, open only): the hand is known empty, tare its wrist sensor once open,
    after ``tare_wait`` [s].

    Events: ``Opened``; ``Holding`` (closed on something: the gripper senses an object, or
    the fingers stopped at least ``min_opening`` apart, as on a handle) or ``Empty``
    (closed on nothing). Outputs ``opening`` [m]; on ``Holding``, ``closed_at``: the hand's
    pose then (7 numbers: position, quaternion w x y z), where what it holds was taken.
    """

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        hand = str(ctx.input["hand"])
        shape = str(ctx.input["shape"])
        if shape == "open":
            width = ctx.input.get("width")
            gap = None if width is None else float(width) + float(ctx.input.get("open_margin") or 0.0)
            reading = robot.open_gripper(hand, gap)
            if ctx.input.get("tare"):
                # the hand is empty: once the arm has stopped swaying the wrist's force/torque
                # sensor is zeroed, so that what the hand then carries can be weighed (tared at
                # once, the arm's last sway left 0.02-0.03 N in every weight: half a grain)
                robot.wait(float(ctx.input.get("tare_wait") or 0.0))
                robot.tare_wrist(hand)
            ctx.set_output("opening", reading.opening)
            return "Opened"
        if shape != "close":
            raise InvalidSkillInput(f"gripper shape {shape!r} is not one of 'open', 'close'")
        touch = float(ctx.input.get("touch_force") or 0.0)
        if 0.0 < touch < float(ctx.input["force"]):
            robot.close_gripper(hand, touch)
        reading = robot.close_gripper(hand, float(ctx.input["force"]))
        ctx.set_output("opening", reading.opening)
        held = reading.holding or reading.opening >= float(ctx.input["min_opening"])
        if not held:
            return self.failed(ctx, "Empty", f"{hand} closed on nothing (opening {reading.opening:.3f} m)")
        pos, quat = robot.hand_pose(hand)
        ctx.set_output("closed_at", [*pos, *quat])
        return "Holding"
