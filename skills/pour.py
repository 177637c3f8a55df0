"""Pour's own states: where to hold the container, how to tilt it, and whether it poured.

The held container is brought beside the target's opening, so that its mouth comes to rest
short of the centre once the wrist has rolled it over; the wrist rolls it over (the
contents fall out as particles, by physics), holds, and rolls back. Success is judged by
looking into the target: at least ``min_share`` of the particles the source held before
must now lie in the target.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from skills.errors import NoPourHeight
from skills.geometry import heading_vectors
from skills.grip import GRAVITY, weigh
from skills.interface import RobotInterface
from skills.object_shape import grasp_offset, half_width, modelled, object_height, place_tilt
from skills.statechart.behaviour import StateContext
from skills.states.base import RobotAction, vector

__all__ = [
    "POUR_BEHAVIOURS",
    "MeasureContents",
    "PourGeometry",
    "PourPoint",
    "VerifyPour",
    "lowest_pour_height",
]


@dataclass(frozen=True)
class PourGeometry:
    """The roll plane of a pour, in metres, relative to the target's centre.

    ``offset``: the hand's horizontal distance from the target's centre, away from the
    side the mouth swings to; ``radius``, ``rim`` and ``base``: the target's radius and the
    heights of its top and bottom; ``mouth`` and ``bottom``: the source's extent above and
    below the grip along its axis; ``girth``: the source's radius; ``roll`` [rad].
    """

    offset: float
    radius: float
    rim: float
    base: float
    mouth: float
    bottom: float
    girth: float
    roll: float

    def beside(self, gap: float) -> bool:
        """Whether the upright source stands outside the target's rim (it never passes over it)."""
        return self.offset - self.girth >= self.radius + gap

    def clears_rim(self, hand: float, gap: float, steps: int = 32) -> bool:
        """Whether the source's body, rolled from upright to ``roll`` about the grip at height
        ``hand``, stays ``gap`` off the near rim and passes above it."""
        rim = np.array([self.radius, self.rim])
        for theta in np.linspace(0.0, abs(self.roll), steps):
            axis = np.array([-math.sin(theta), math.cos(theta)])  # bottom -> mouth, tipping inward
            grip = np.array([self.offset, hand])
            low, high = grip - self.bottom * axis, grip + self.mouth * axis
            run = high - low
            t = float(np.clip((rim - low) @ run / max(float(run @ run), 1e-12), 0.0, 1.0))
            if float(np.linalg.norm(low + t * run - rim)) < self.girth + gap:
                return False
            spans = (low[0] - self.radius) * (high[0] - self.radius) < 0.0
            if spans and low[1] + (self.radius - low[0]) / run[0] * run[1] < self.rim:
                return False  # the axis crosses the rim's circle below its top: through the wall
        return True


def lowest_pour_height(geometry: PourGeometry, clear: float, gap: float, step: float = 0.005) -> float:
    """The lowest grip height [m over the target's centre] the pour can be done from.

    A lower mouth makes a shorter flight: the particles of the 26 cm oil bottle, poured
    with its bottom held over the bowl's rim, flew 13 cm down and over the far rim (4-6 of
    8 arrived); held 6 cm lower, all 8 did. A source that comes in over the rim keeps its
    bottom ``clear`` over it; one that stands beside the rim (``gap`` [m] outside it) may
    come down to ``clear`` over the target's base. In both cases the body keeps ``gap`` off
    the near rim while it rolls (:meth:`PourGeometry.clears_rim`).
    """
    floor = geometry.base if geometry.beside(gap) else geometry.rim
    hand = first = floor + clear + geometry.bottom
    for _ in range(400):
        if geometry.clears_rim(hand, gap):
            return hand
        hand += step
    raise NoPourHeight(
        f"no grip height from {first:.3f} m to {hand:.3f} m over the target's centre keeps the source "
        f"{gap} m off the rim while it rolls ({geometry}); a smaller 'angle' or 'gap', or a wider "
        "target, would"
    )


class PourPoint(RobotAction):
    """Inputs: ``hand``, ``target`` (vector3: the target container's centre), ``height``
    [m] above it (without a known source and container), ``lead`` [m], ``angle`` [rad] of
    the roll, ``roll_joint`` (suffix of the wrist roll joint); optional ``source`` and
    ``container`` (the held and the target object) with ``clear`` [m] (kept between the
    source and the target's rim or base) and ``gap`` [m] (how far outside the rim a source
    counts as beside it): the grip is then as low as :func:`lowest_pour_height` allows (a
    26 cm oil bottle held at its middle at ``height`` stood in the bowl and pushed it off
    the sideboard).

    Where the hand goes follows the mouth, not the hand: the roll swings the source's mouth
    sideways by ``sin(angle)`` times its distance from the grip, and the contents leave the
    mouth still moving that way (they slide down the whole container first, so they fly
    farther out of a long bottle than out of a can). The hand is therefore placed so that
    the mouth comes to rest ``lead`` short of the target's centre and the stream flies
    across the opening. With a fixed sideways offset the oil bottle's mouth stopped 7 cm
    past the centre and its particles landed beyond the far rim.

    ``max_target_tilt`` [rad]: a ``container`` memory sees turned farther than this from its
    class's standing orientation is not poured into (event ``Tipped``): what is poured
    toward a container lying on its side lands beside it, and every replan would pour the
    emptied source again.

    Event: ``Chosen``; outputs ``position`` (where the hand tilts the source), ``offset``
    (from the target's centre to ``position``: the lowering servos onto the target as the
    camera sees it then), ``over``
    (above it, where the source's bottom clears the target's rim by ``clear``: the hand
    moves across there and then down, since its way in may cross the rim), ``lift`` (how
    far the hand rises before it moves across), ``tilt`` and ``untilt`` (joint offsets)."""

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        hand = str(ctx.input["hand"])
        p = vector(ctx.input["target"], "PourPoint.target")
        _x, _y, yaw = robot.base_pose()
        _, left = heading_vectors(yaw)
        sign = 1.0 if hand == robot.hands[0] else -1.0  # the mouth swings outward, away from the body
        roll = float(ctx.input["angle"])
        source, container = ctx.input.get("source"), ctx.input.get("container")
        limit = ctx.input.get("max_target_tilt")
        if container is not None and limit is not None:
            target = robot.memory.working.object(str(container))
            tilt = place_tilt(robot, target.class_name, target.pose.orientation)
            if tilt > float(limit):
                return self.failed(
                    ctx,
                    "Tipped",
                    f"{container} is seen turned {math.degrees(tilt):.0f} degrees from standing "
                    f"(at most {math.degrees(float(limit)):.0f}): what is poured would not stay in it",
                )
        rise, offset = float(ctx.input["height"]), float(ctx.input["lead"])
        safe = rise  # the grip height [m over the target's centre] the hand moves across at
        if source is not None:
            height = object_height(robot, str(source), 0.0)
            grip = height / 2 + grasp_offset(robot, str(source), hand)[2]  # grip above the source's bottom
            mouth = max(0.0, height - grip)
            offset += abs(math.sin(roll)) * mouth
            if container is not None:
                depth = object_height(robot, str(container), 0.0) / 2
                geometry = PourGeometry(
                    offset=offset,
                    radius=half_width(robot, robot.memory.working.object(str(container)).class_name),
                    rim=depth,
                    base=-depth,
                    mouth=mouth,
                    bottom=grip,
                    girth=half_width(robot, robot.memory.working.object(str(source)).class_name),
                    roll=roll,
                )
                rise = lowest_pour_height(geometry, float(ctx.input["clear"]), float(ctx.input["gap"]))
                safe = max(rise, depth + float(ctx.input["clear"]) + grip)
        pos = p - sign * offset * left
        over = pos.copy()
        pos[2] += rise
        over[2] += safe
        angle = -sign * roll  # this roll turns the mouth to the hand's outer side
        joint = str(ctx.input["roll_joint"])
        ctx.set_output("position", pos.tolist())
        ctx.set_output("offset", (pos - p).tolist())
        ctx.set_output("over", over.tolist())
        ctx.set_output("lift", max(0.0, float(over[2]) - float(robot.hand_pose(hand)[0][2])))
        ctx.set_output("tilt", {joint: angle})
        ctx.set_output("untilt", {joint: -angle})
        return "Chosen"


class MeasureContents(RobotAction):
    """Inputs: ``hand`` (holding the source), ``source``, ``target`` (optional), ``weigh`` [s].

    Weighs the held source with the wrist's force/torque sensor (the grasp tared it): its
    contents are the load beyond the class's empty mass, counted in portions of the class's
    portion mass (:class:`knowledge.prior.object_models.ContentsModel`). A camera cannot
    look into a held can; the scale can. Then looks into ``target``, so that the grains
    already in it are not counted as poured. Outputs ``count`` (portions in the source),
    ``load`` [N], ``seen`` (grains seen in the target), ``view`` (the share of the target's
    inside that look reached), ``spilled`` (grains seen around it). Events: ``Measured``
    (``count`` 0 where the source's class has no contents model); ``NotWeighed`` (the wrist
    was never tared).
    """

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        hand, source = str(ctx.input["hand"]), str(ctx.input["source"])
        known = modelled(robot, source)
        weight = weigh(robot, hand, float(ctx.input.get("weigh") or 0.5))
        if not weight.tared:
            return self.failed(
                ctx, "NotWeighed", f"{hand}'s wrist was never tared: {source} cannot be weighed"
            )
        if known is None or known[1].contents is None:
            count = 0  # nothing known to pour: the pour goes on to find its target and says so at the end
            ctx.note(f"{ctx.name}: {source}'s contents cannot be weighed: its class has no contents model")
        else:
            contents = known[1].contents
            count = max(0, round((weight.mass - contents.empty_mass) / contents.portion_mass))
        ctx.set_output("count", count)
        ctx.set_output("load", weight.load)
        target = ctx.input.get("target")
        seen, view, spilled = 0, 0.0, 0
        if target and robot.memory.working.has_object(str(target)):  # else Localize says it is not found
            look = robot.perceive_contents(str(target))
            seen, view, spilled = look.particles, look.view, look.spilled
        ctx.set_output("seen", seen)
        ctx.set_output("view", view)
        ctx.set_output("spilled", spilled)
        return "Measured"


class VerifyPour(RobotAction):
    """Judges a pour by the source's weight and looks into and around the target.

    Inputs: ``hand``, ``source``, ``target``, ``ingredient`` (optional), ``before`` (portions
    the source held), ``load`` [N] (its weight then), ``seen``, ``view`` and ``spilled`` (the
    look at the target before), ``min_share``, ``min_contained`` (the fewest portions in
    the target that make it contain the ingredient), ``min_view`` (the share of the
    target's inside a look must reach to count its grains), ``weigh`` [s],
    ``weight_confidence`` (how sure a judgement by weight alone is: the share of them the
    skills bench found right). Events: ``Poured``, ``NotPoured``;
    outputs ``share``, ``poured`` (portions that left the source, by weight), ``inside`` (the
    estimate of those in the target) and ``by`` (what the estimate rests on).

    The weight says how many portions left the source. A look around the target counts
    the grains that newly lie beside it: those missed it. A look into it counts those that
    arrived, where it reaches ``min_view`` of the inside before and after: the grains seen
    now beyond those seen before (grains under grains are hidden: a lower bound), at most
    what left and did not spill. From where the robot stands to pour, the head camera sees
    less than half of a bowl's inside (its near wall hides the rest, and the grains land
    mostly there), so the estimate is usually the weight less the spill, and ``by`` says
    so: grains that rolled out of view then count as poured.

    ``contains(target, ingredient)`` is told to memory whenever the estimate reaches
    ``min_contained``, a pour that falls short of ``min_share`` too: 6 of 8 grains in the
    bowl failed the pour, memory went on believing the bowl held no oil, and the replan
    poured the emptied bottle again and again.
    """

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        hand, source, target = str(ctx.input["hand"]), str(ctx.input["source"]), str(ctx.input["target"])
        before = int(ctx.input["before"])
        known = modelled(robot, source)
        if known is None or known[1].contents is None:
            return self.failed(
                ctx, "NotPoured", f"the contents of {source} cannot be weighed: no contents model"
            )
        portion = known[1].contents.portion_mass * GRAVITY
        weight = weigh(robot, hand, float(ctx.input.get("weigh") or 0.5))
        poured = max(0, round((float(ctx.input["load"]) - weight.load) / portion))
        look = robot.perceive_contents(target)
        min_view = float(ctx.input.get("min_view") or 0.6)
        view_before = float(ctx.input.get("view") or 0.0)
        spilled = max(0, look.spilled - int(ctx.input.get("spilled") or 0))
        arrived = max(0, poured - spilled)  # what left the source and was not seen beside the target
        # how sure: grains seen inside are there (a camera sees no grain that is not), so
        # a count the camera confirms is certain; by weight alone, as sure as such judgements
        # were found to be
        confidence = float(ctx.input.get("weight_confidence") or 1.0)
        if look.view >= min_view and view_before >= min_view:
            # a clear view: the grains seen now beyond those seen before (grains under grains
            # are hidden, so a lower bound), and no more than left the source and did not spill
            inside = min(arrived, max(0, look.particles - int(ctx.input.get("seen") or 0)))
            by = f"weight and camera ({look.particles} grains seen in {look.view:.0%} of the inside)"
            confidence = 1.0
        else:
            inside = arrived
            by = (
                f"weight, less {spilled} grains seen spilled: the rim hid the inside of {target} "
                f"({look.view:.0%} of it in view)"
            )
            ctx.note(f"{ctx.name}: {target}'s contents judged by {by}")
        share = inside / before if before > 0 else 0.0
        ctx.set_output("share", share)
        ctx.set_output("poured", poured)
        ctx.set_output("inside", inside)
        ctx.set_output("by", by)
        ingredient = ctx.input.get("ingredient")
        if ingredient and inside >= int(ctx.input["min_contained"]):
            robot.memory.working.tell(
                "contains",
                (target, str(ingredient)),
                True,
                source=f"perception ({by})",
                time=robot.memory_time(),
                estimate=float(inside),
                confidence=confidence,
            )
        if before <= 0:
            return self.failed(ctx, "NotPoured", f"{source} held nothing to pour")
        if share < float(ctx.input["min_share"]):
            return self.failed(
                ctx,
                "NotPoured",
                f"{inside} of the {before} portions {source} held reached {target} "
                f"({poured} left it; by {by})",
            )
        return "Poured"


POUR_BEHAVIOURS = {"PourPoint": PourPoint, "MeasureContents": MeasureContents, "VerifyPour": VerifyPour}
