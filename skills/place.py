"""PlaceObject's own states: choose a free spot on the location, verify the placement.

The chart (``skills/charts/robot/place_object.yaml``): choose a free spot in the
location's region (away from what memory knows lies there), step the base, move the held
object above the spot, lower it slowly until it touches, let go, withdraw and tuck, then
look: the object must be seen inside the region and the hand must be empty.
"""

from __future__ import annotations

import math

import numpy as np

from knowledge.geometry import Pose
from skills.errors import NoPlacementRegion
from skills.geometry import heading_vectors
from skills.grasp import top_depth, top_grasp
from skills.interface import RobotInterface
from skills.object_shape import (
    footprint,
    grasp_offset,
    half_width,
    object_height,
    place_tilt,
    points_down,
    side_opening,
)
from skills.statechart.behaviour import StateContext
from skills.states.base import RobotAction, vector
from skills.states.motion import base_can_reach

__all__ = ["PLACE_BEHAVIOURS", "ChoosePlacement", "VerifyPlacement", "object_height"]


def look_again(
    robot: RobotInterface, name: str, point: list[float], look_time: float, sigma: float
) -> list[float] | None:
    """Forget where memory believes ``name`` is and localize it afresh, looking at ``point``.

    Why: after a release the belief is where the robot *meant* to put the object; fused
    with one sighting it would stay near that intention even if the object ended up
    elsewhere (stuck to a finger, fallen over). So the belief restarts at ``point`` with a
    large uncertainty ``sigma`` [m]: a fresh sighting (associated by memory, as perception
    names nothing) then decides where it is, on its own. When the camera does not see it,
    memory keeps it there, vague. Returns the fresh position or None.
    """
    working = robot.memory.working
    if not working.has_object(name):
        robot.look_at(point)
        robot.perceive(look_time)
        return None
    obj = working.object(name)
    now = robot.memory_time()
    working.remove_object(name)
    working.add_object(
        name,
        obj.class_name,
        Pose.make(point, tuple(float(v) for v in obj.pose.orientation)),
        np.eye(3) * sigma**2,
        existence=0.5,
        time=now,
        last_seen=obj.last_seen,
        colour=obj.colour,
    )
    robot.look_at(point)
    robot.perceive(look_time)
    if not working.has_object(name):
        return None
    fresh = working.object(name)
    if fresh.last_seen is None or fresh.last_seen < now:
        return None
    return [float(v) for v in np.asarray(fresh.pose.position, dtype=float)]


class ChoosePlacement(RobotAction):
    """Inputs: ``object``, ``location``, ``hand``, ``clearance`` [m] (free radius around the
    spot), ``margin`` [m] (kept from the region's edges), ``grid`` [m] (candidate
    spacing), ``forward``, ``lateral`` [m] (the hand's preferred work point relative to
    the base), ``default_height`` [m] (for objects without a model), ``wide_gap`` [m]
    (between a grasped-from-above object's and another's half-widths), ``edge_gap`` [m]
    (the same for an object held from the side), ``hand_half_width``
    [m] (of the palm across its fingers), ``hand_below`` [m] (how far the fingers reach
    below the grasp point), ``arm_reach`` [m] (how far behind the object the hand and
    forearm come down), ``above`` [m] (the least height of the object's bottom over the
    surface before lowering), ``clear_gap`` [m] (kept over the tops of neighbours on the way),
    ``subregion_gap`` [m] (spots this near a more specific placement, such as a place setting
    on the table, rank after those farther from it and before those inside it);
    ``max_advance``, ``reach_slack``, ``base_half_length``, ``base_half_width``,
    ``furniture_gap`` (RepositionBase's: spots the base cannot step near enough to hold
    rank after those it can).

    Candidates on a grid over the region are ranked by distance to the hand's work point;
    the first with ``clearance`` to every other object memory knows, and, for a hand holding
    from the side, no taller neighbour where the hand comes down behind it, is chosen; of
    those, one where a long object (:func:`skills.object_shape.footprint`) lies with its whole
    length on the region and clear of its neighbours comes first. Events:
    ``Chosen`` (outputs ``position``: the object's centre when standing there; ``hold``:
    where the hand's grasp point is then, from the class's grasp and ``grasp_above`` [m];
    ``up``: how high over ``hold`` the object is carried in; ``lift``: how far the hand
    rises first to get there over its neighbours; ``opening``: the finger gap of the
    class's side grasp, to release it no wider: a fully opened finger pushes a neighbour
    standing close beside the object set down),
    ``ChosenAbove`` (the hand points down, so the object is held by its class's grasp from
    above, :func:`skills.grasp.top_grasp`:
    ``hold`` is its grasp point ``rim_above`` [m] over the model's, not ``grasp_above``,
    and no lower than ``top_clearance`` [m] over the object's bottom;
    output ``approach`` too),
    ``NoSpace``.
    """

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        inp = ctx.input
        name, location, hand = str(inp["object"]), str(inp["location"]), str(inp["hand"])
        node = robot.memory.prior.navigation.node(location)
        if node.region is None:
            regions = (n.name for n in robot.memory.prior.navigation.nodes() if n.region is not None)
            raise NoPlacementRegion(location, node.node_type, regions)
        surface = float(robot.memory.scenario.support_height(location))
        height = object_height(robot, name, float(inp["default_height"]))
        cx, cy, _ = node.region.center
        hx, hy, _ = node.region.half_extents
        own = half_width(robot, robot.memory.working.object(name).class_name)
        margin, grid = float(inp["margin"]), float(inp["grid"])
        xs = np.arange(cx - hx + margin, cx + hx - margin + 1e-9, grid) if hx > margin else np.array([cx])
        ys = np.arange(cy - hy + margin, cy + hy - margin + 1e-9, grid) if hy > margin else np.array([cy])
        x, y, yaw = robot.base_pose()
        forward, left = heading_vectors(yaw)
        sign = 1.0 if hand == robot.hands[0] else -1.0
        work = (
            np.array([x, y]) + float(inp["forward"]) * forward[:2] + sign * float(inp["lateral"]) * left[:2]
        )
        others = [
            (
                np.asarray(o.pose.position, dtype=float)[:2],
                float(o.pose.position[2]) + object_height(robot, o.name, 0.0) / 2,
                half_width(robot, o.class_name),
            )
            for o in robot.memory.working.objects()
            if o.name != name and o.attached_to is None
        ]
        # Spots inside a more specific placement (a place setting on the dining table) come
        # last: memory would then say the object is at that placement, not at ``location``.
        # Spots within ``subregion_gap`` of one come before those but after spots clear of it:
        # an object set down lands a few centimetres from where it was aimed, so a spot at a
        # placement's edge may end inside it.
        nav = robot.memory.prior.navigation
        near = float(inp.get("subregion_gap") or 0.0)

        def inside_other(px: float, py: float) -> bool:
            found = nav.placement_containing((float(px), float(py)))
            return found is not None and found.name != location

        def elsewhere(px: float, py: float) -> int:
            if inside_other(px, py):
                return 2
            ring = ((near, 0.0), (-near, 0.0), (0.0, near), (0.0, -near))
            return 1 if near > 0.0 and any(inside_other(px + dx, py + dy) for dx, dy in ring) else 0

        candidates = sorted(
            (elsewhere(px, py), float(np.hypot(px - work[0], py - work[1])), px, py) for px in xs for py in ys
        )
        _, quat = robot.hand_pose(hand)
        from_above = points_down(quat)
        top = top_grasp(robot, name, hand) if from_above else None
        clearance = float(inp["clearance"])
        # Every neighbour keeps at least both half-widths apart (a can beside the 24 cm bowl
        # must not stand on its rim), never less than ``clearance``; an object held from the
        # side keeps ``edge_gap`` more (an object held tilted after pouring reaches past its
        # box), one held from above (a rim-held object may hang tilted) ``wide_gap`` more.
        wide = top is not None
        gap = float(inp["wide_gap"]) if wide else float(inp["edge_gap"])
        needed = [max(clearance, own + half + gap) for _, _, half in others]
        if top is not None:  # held where the grasp from above closed (top_depth: a low sponge higher)
            offset = np.asarray(top.offset) + np.array([0.0, 0.0, top_depth(robot, name, top, inp)])
            ctx.set_output("approach", list(top.approach))
        else:
            offset = np.asarray(grasp_offset(robot, name, hand)) + np.array(
                [0.0, 0.0, float(inp["grasp_above"])]
            )
        # A hand holding from the side lowers its palm and forearm behind the object (on the
        # base's side): a neighbour there that rises above the hand's lowest point is hit
        # (a can set down in front of the bowl swept the bowl off the sideboard).
        lowest = surface + height / 2 + float(offset[2]) - float(inp["hand_below"])
        in_the_way = [] if top is not None else [(o, half) for o, top_z, half in others if top_z > lowest]

        swept = max(float(inp["hand_half_width"]), own)  # a bowl held by its rim is wider than the hand

        def on_the_way(px: float, py: float, o: np.ndarray, half: float) -> bool:
            """Whether a neighbour at ``o`` lies where the hand comes from (the base's side)."""
            rel = o - np.array([px, py])
            behind = -float(rel @ forward[:2])
            side = abs(float(rel @ left[:2]))
            return 0.0 < behind < float(inp["arm_reach"]) + half and side < swept + half

        def arm_blocked(px: float, py: float) -> bool:
            return any(on_the_way(px, py, o, half) for o, half in in_the_way)

        # A long object lying down (the whisk) is checked along its length too: each
        # neighbour clear of its spine by the same gap, and both its ends on the region.
        # Spots that fit so come first; where none does (the whisk between the plates of a
        # full sideboard), the rule on the centre alone still gives one. Why first: a long
        # object placed by its centre alone can rest with one end on a neighbour's rim and
        # the other past the surface's edge, touching neither, and still look placed.
        shape = footprint(robot, name)
        spine = 0.0 if shape is None else shape.spine

        def fits_lengthwise(px: float, py: float) -> bool:
            if shape is None or spine <= 0.0:
                return True
            axis, centre = np.asarray(shape.axis), np.array([px, py])
            for s in (-1.0, 1.0):
                end = centre + s * shape.half_length * axis
                if abs(float(end[0]) - cx) > hx or abs(float(end[1]) - cy) > hy:
                    return False
            for o, _, half in others:
                along = float(np.clip((o - centre) @ axis, -spine, spine))
                if float(np.linalg.norm(o - centre - along * axis)) < shape.half_across + half + gap:
                    return False
            return True

        def reachable(px: float, py: float) -> bool:
            """Whether the base can step near enough to hold ``(px, py)`` (RepositionBase's rule)."""
            if inp.get("max_advance") is None:
                return True
            rel = np.array([px, py]) + offset[:2] - np.array([x, y])
            advance = float(rel @ forward[:2]) - float(inp["forward"])
            shift = float(rel @ left[:2]) - sign * float(inp["lateral"])
            return base_can_reach(robot, inp, advance, shift)

        free = [
            (px, py)
            for _, _, px, py in candidates
            if all(math.hypot(px - o[0], py - o[1]) >= c for (o, _, _), c in zip(others, needed, strict=True))
            and not arm_blocked(px, py)
        ]
        if not free:
            return self.failed(
                ctx, "NoSpace", f"no free spot {clearance:.2f} m from other objects on {location}"
            )
        # the nearest that the base can step to and that fits, else the nearest it can step
        # to, else the nearest: a spot the base cannot step near enough to is out of reach
        steppable = [p for p in free if reachable(*p)] or free
        px, py = next((p for p in steppable if fits_lengthwise(*p)), steppable[0])
        centre = np.array([float(px), float(py), surface + height / 2])
        hold = centre + offset
        # Carried over the neighbours on the way with its bottom ``clear_gap`` above
        # their tops (the oil bottle's bottom had swept a bowl's rim), lifted first.
        tops = [t for o, t, half in others if on_the_way(px, py, o, half)]
        up = max(float(inp["above"]), max(tops, default=surface) + float(inp["clear_gap"]) - surface)
        ctx.set_output("position", centre.tolist())
        ctx.set_output("hold", hold.tolist())
        ctx.set_output("up", up)
        ctx.set_output("lift", max(0.0, float(hold[2]) + up - float(robot.hand_pose(hand)[0][2])))
        opening = side_opening(robot, name, hand) if top is None else None
        if opening is not None:
            ctx.set_output("opening", opening)
        return "Chosen" if top is None else "ChosenAbove"


class VerifyPlacement(RobotAction):
    """Inputs: ``hand``, ``object``, ``location``, ``position`` (vector3, where it was put),
    ``look_time`` [s], ``tolerance`` [m] (how far outside the region still counts),
    ``height_tolerance`` [m] (the seen centre's height against the intended one: a toppled
    or still-carried object fails), ``max_tilt`` [rad] (of its up axis against the class's
    place orientation), ``lost_sigma`` [m].

    Looks afresh (:func:`look_again`): ``Placed`` when the hand is empty and the camera
    sees the object standing inside the location's region, else ``NotPlaced``.
    """

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        hand, name = str(ctx.input["hand"]), str(ctx.input["object"])
        location = str(ctx.input["location"])
        target = vector(ctx.input["position"], "VerifyPlacement.position")
        if robot.gripper(hand).holding:
            return self.failed(ctx, "NotPlaced", f"{hand} still holds {name} after the release")
        seen = look_again(
            robot, name, target.tolist(), float(ctx.input["look_time"]), float(ctx.input["lost_sigma"])
        )
        region = robot.memory.prior.navigation.node(location).region
        if seen is None or region is None:
            return self.failed(ctx, "NotPlaced", f"{name} not seen on {location} after the release")
        tol = float(ctx.input["tolerance"])
        inside = all(abs(seen[i] - region.center[i]) <= region.half_extents[i] + tol for i in range(2))
        standing = abs(seen[2] - float(target[2])) <= float(ctx.input["height_tolerance"])
        upright = self._upright(robot, name, float(ctx.input["max_tilt"]))
        if inside and standing and upright:
            return "Placed"
        why = [
            w
            for w, bad in (
                (f"outside {location}'s region", not inside),
                (f"{seen[2] - float(target[2]):+.3f} m off its standing height", not standing),
                ("tilted", not upright),
            )
            if bad
        ]
        return self.failed(ctx, "NotPlaced", f"{name} seen " + ", ".join(why))

    @staticmethod
    def _upright(robot: RobotInterface, name: str, max_tilt: float) -> bool:
        """Whether the seen orientation keeps the class's place orientation's up axis within ``max_tilt``."""
        working = robot.memory.working
        if not working.has_object(name):
            return False
        obj = working.object(name)
        return place_tilt(robot, obj.class_name, obj.pose.orientation) <= max_tilt


PLACE_BEHAVIOURS = {"ChoosePlacement": ChoosePlacement, "VerifyPlacement": VerifyPlacement}
