"""GraspObject's own states: choose the arm, carry pose, verify the grasp.

The chart (``skills/charts/robot/grasp_object.yaml``) is hierarchical, after the
dissertation's GraspObject (Figure 7.15): localize the object, select the arm, step the
base if the object is out of the arm's comfortable workspace, open the hand, move to the
pre-grasp pose, visually servo onto the perceived grasp point, close, lift, bring the
object to the carry pose and verify that it is still held. Outcomes: ``Success``,
``Failure``, ``ObjectNotFound``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from knowledge.errors import UnknownEntity
from knowledge.geometry import FloatArray, Pose
from skills.errors import InvalidSkillInput
from skills.geometry import (
    approach_direction,
    approach_orientation,
    hand_orientation,
    heading_vectors,
    horizontal,
)
from skills.grip import check_load, weigh
from skills.interface import RobotInterface
from skills.object_shape import (
    grasp_offset,
    modelled,
    object_height,
    place_tilt,
    points_down,
    quat_matrix,
    side_opening,
)
from skills.statechart.behaviour import StateContext
from skills.states.base import RobotAction, vector

__all__ = [
    "GRASP_BEHAVIOURS",
    "CarryPose",
    "LyingGraspParams",
    "MakeRoom",
    "SelectArm",
    "TopGrasp",
    "VerifyGrasp",
    "lying_grasp",
    "top_depth",
    "top_grasp",
]


@dataclass(frozen=True)
class TopGrasp:
    """A grasp from above (a bowl's rim) in world terms, for one hand.

    Attributes:
        offset: from the object's centre to the grasp point [m], world frame.
        approach: unit direction the hand moves along to close in (world; points down).
        pregrasp: distance back along ``approach`` where the approach starts [m].
        up: the grasp frame's z axis (world), which sets the fingers' closing axis
            (y = z x approach): across the object's narrower side for a box; None for a
            round object (any closing axis; the hand keeps its z nearest the heading).
    """

    offset: tuple[float, float, float]
    approach: tuple[float, float, float]
    pregrasp: float
    up: tuple[float, float, float] | None = None


def top_grasp(
    robot: RobotInterface,
    name: str,
    hand: str,
    *,
    min_width: float = 0.0,
    max_side_height: float = 0.0,
) -> TopGrasp | None:
    """The first grasp prior knowledge defines for ``name``'s class and ``hand`` that approaches from above.

    None when the object or its class is unknown, the class has no grasp from above, or
    the class is no wider than ``min_width`` [m] (horizontal extent of its model) and
    higher than ``max_side_height`` [m]: narrow, tall objects (a cup) keep the side grasp
    even where their model also lists one from above; the wide bowl and the low sponge
    (the side grasp's pads would reach under its bottom) are taken from above. For a
    cylinder standing in its place orientation the object's yaw means nothing (its
    perceived yaw is noise), so the grasp is read in the base's heading frame (object x
    ahead, y to the left): the left hand takes the bowl's left rim. Other shapes turn it
    by the object's orientation in memory, and the fingers close across the narrower
    horizontal side (:attr:`TopGrasp.up`).
    """
    found = modelled(robot, name)
    if found is None:
        return None
    obj, model = found
    low = object_height(robot, name, float("inf")) <= max_side_height
    if max(model.size[0], model.size[1]) <= min_width and not low:
        return None
    above = [g for g in model.grasps_for(hand) if g.approach[2] < -0.5]
    if not above:
        return None
    grasp = above[0]
    symmetric = model.shape.kind == "cylinder" and np.allclose(model.place_orientation, (1.0, 0.0, 0.0, 0.0))
    if symmetric:
        forward, left = heading_vectors(robot.base_pose()[2])
        rot = np.column_stack([forward, left, np.array([0.0, 0.0, 1.0])])
    else:
        rot = quat_matrix(tuple(float(v) for v in obj.pose.orientation))
    offset = rot @ np.asarray(grasp.grasp_point, dtype=float)
    approach = rot @ np.asarray(grasp.approach, dtype=float)
    approach = approach / np.linalg.norm(approach)
    narrow_side = 1 if float(model.size[1]) <= float(model.size[0]) else 0
    across = None if symmetric else horizontal(rot[:, narrow_side])
    up = None if across is None else _closing_up(robot, hand, across, approach)
    return TopGrasp(
        (float(offset[0]), float(offset[1]), float(offset[2])),
        (float(approach[0]), float(approach[1]), float(approach[2])),
        float(grasp.pregrasp_offset),
        up,
    )


def _closing_up(
    robot: RobotInterface, hand: str, closing: FloatArray, approach: FloatArray
) -> tuple[float, float, float]:
    """The grasp frame's z for fingers closing along the horizontal ``closing`` axis.

    Of the two signs, the one whose z points most along the base's heading and then to
    the hand's own side (the wrist rolls outward), which both arms reach.
    """
    forward, left = heading_vectors(robot.base_pose()[2])
    outward = left if hand == robot.hands[0] else -left
    best = max(
        (np.cross(approach, sign * closing) for sign in (1.0, -1.0)),
        key=lambda z: float(z @ forward) + 0.5 * float(z @ outward),
    )
    return (float(best[0]), float(best[1]), float(best[2]))


@dataclass(frozen=True)
class LyingGraspParams:
    """The profile's numbers for :func:`lying_grasp` (SelectArm's inputs of the same names).

    Attributes:
        lying_tilt: an object tipped further than this from its place orientation lies [rad].
        lying_step: step between the grasp points tried along a lying object's length [m].
        lying_end_keep: the fingers keep this far from its ends [m].
        finger_margin: a finger's point, this far outside the open gap, must clear the
            neighbours [m].
        opening_margin: added to the object's narrow side where its class has no side
            opening for the hand [m].
        default_pregrasp: where the class defines no grasp at all [m].
    """

    lying_tilt: float
    lying_step: float
    lying_end_keep: float
    finger_margin: float
    opening_margin: float
    default_pregrasp: float

    @classmethod
    def from_inputs(cls, inputs: Mapping[str, Any]) -> LyingGraspParams:
        """Read the fields from a state's inputs (the profile's SelectArm defaults)."""
        return cls(**{f: float(inputs[f]) for f in cls.__dataclass_fields__})


#: an object axis whose world-z component is smaller than this lies horizontal (45.6 deg from vertical)
_HORIZONTAL = 0.7


def lying_grasp(
    robot: RobotInterface, name: str, hand: str, params: LyingGraspParams
) -> tuple[TopGrasp, float] | None:
    """A grasp from above for an object that lies on its side, and its height [m] as it lies.

    None unless memory's orientation of ``name`` tips the axis that points up in its
    class's place orientation more than ``params.lying_tilt`` [rad] from vertical. Why: a side grasp
    is defined for the object standing; turned with an object that fell over, it reaches
    along the object's length or across its widest side, and closes on nothing or pushes
    the object away. From above, the fingers close across the lying object's narrowest
    horizontal extent, over its middle unless a neighbour lies there (:func:`_clear_point`).
    """
    found = modelled(robot, name)
    if found is None:
        return None
    obj, model = found
    if place_tilt(robot, obj.class_name, obj.pose.orientation) <= params.lying_tilt:
        return None
    rot = quat_matrix(tuple(float(v) for v in obj.pose.orientation))
    size = np.asarray(model.size, dtype=float)
    height = float(np.abs(rot[2]) @ size)
    flat = [i for i in range(3) if abs(float(rot[2, i])) < _HORIZONTAL]  # object axes lying horizontal
    if not flat:
        return None
    narrow = min(flat, key=lambda i: float(size[i]))
    closing = horizontal(rot[:, narrow])
    if closing is None:
        return None
    up = _closing_up(robot, hand, closing, np.array([0.0, 0.0, -1.0]))
    grasps = model.grasps_for(hand)
    pregrasp = float(grasps[0].pregrasp_offset) if grasps else params.default_pregrasp
    opening = side_opening(robot, name, hand) or float(size[narrow]) + params.opening_margin  # as pre-shaped
    offset = _clear_point(robot, name, rot, size, narrow, closing, opening, params)
    grasp = TopGrasp(offset, (0.0, 0.0, -1.0), pregrasp, up)
    return grasp, height


def _clear_point(
    robot: RobotInterface,
    name: str,
    rot: FloatArray,
    size: FloatArray,
    narrow: int,
    closing: FloatArray,
    opening: float,
    params: LyingGraspParams,
) -> tuple[float, float, float]:
    """Where along a lying object's length its fingers come down farthest from other objects.

    Objects that fall over fall onto each other: another may lie across part of the one to
    grasp, and fingers closing over its middle would come down on the other. Candidates
    step along the object's longest horizontal axis (its middle first, so a free middle
    wins ties); each is judged by the smaller distance of its two
    finger points to the boxes of the other objects memory knows. Candidates are
    ``params.lying_step`` apart and keep ``params.lying_end_keep`` from the object's ends.
    """
    flat = [i for i in range(3) if i != narrow and abs(float(rot[2, i])) < _HORIZONTAL]
    if not flat:
        return (0.0, 0.0, 0.0)
    long_axis = max(flat, key=lambda i: float(size[i]))
    along = np.array(rot[:, long_axis], dtype=float)
    along[2] = 0.0
    along /= max(float(np.linalg.norm(along)), 1e-9)
    reach = max(0.0, float(size[long_axis]) / 2 - params.lying_end_keep)
    step = params.lying_step
    candidates = [0.0] + [k * step * sign for k in range(1, int(reach // step) + 1) for sign in (1.0, -1.0)]
    working, models = robot.memory.working, robot.memory.prior.object_models
    centre = np.asarray(working.object(name).pose.position, dtype=float)
    others = []
    for o in working.objects():
        if o.name == name or o.attached_to is not None or not models.has(o.class_name):
            continue
        other = models.get(o.class_name)
        others.append(
            (
                np.asarray(o.pose.position, dtype=float),
                quat_matrix(tuple(float(v) for v in o.pose.orientation)),
                np.asarray(other.size, dtype=float) / 2,
                other.shape.kind == "cylinder",
            )
        )
    if not others:
        return (0.0, 0.0, 0.0)

    def clearance(shift: float) -> float:
        point = centre + shift * along
        fingers = [point + sign * (opening / 2 + params.finger_margin) * closing for sign in (1.0, -1.0)]
        gaps = []
        for pos, orient, half, round_ in others:
            for f in fingers:
                local = orient.T @ (f - pos)
                if round_:  # a cylinder's distance, not its box's (the bowl's corners are air)
                    radial = max(0.0, math.hypot(float(local[0]), float(local[1])) - float(half[0]))
                    axial = max(0.0, abs(float(local[2])) - float(half[2]))
                    gaps.append(math.hypot(radial, axial))
                else:
                    gaps.append(float(np.linalg.norm(np.maximum(np.abs(local) - half, 0.0))))
        return min(gaps)

    best = max(candidates, key=lambda c: (round(clearance(c), 3), -abs(c)))
    shift = best * along
    return (float(shift[0]), float(shift[1]), 0.0)


def top_depth(robot: RobotInterface, name: str, top: TopGrasp, params: Mapping[str, Any]) -> float:
    """Where a grasp from above closes, over the model's grasp point [m]: ``rim_above``, but
    never lower than ``top_clearance`` over the object's bottom (the pads reach below the
    grasp point and would hit the support under a low object such as the sponge)."""
    height = object_height(robot, name, 0.0)
    lowest = -height / 2 + float(params["top_clearance"]) - top.offset[2]
    return max(float(params["rim_above"]), lowest)


def _door_hinge(robot: RobotInterface, location: object) -> str | None:
    """The hinge side (``left``/``right``) of the door a location lies behind, or None."""
    if not location:
        return None
    world = robot.memory.scenario.world
    door = world.location(str(location)).behind
    if door is None:
        return None
    spec = next((d for d in world.doors if d.name == door), None)
    return None if spec is None else str(spec.hinge)


class SelectArm(RobotAction):
    """Inputs: ``hand`` (a hand name, or ``auto``), ``target`` (vector3: the object's centre),
    ``object``, ``above`` [m] (the grasp point's lift over the class's grasp point),
    ``min_grasp_height`` [m] (lowest grasp point over the object's bottom),
    ``min_top_width`` [m] (classes wider than this are grasped from above where their
    model defines such a grasp: the open hand could not close around them from the side),
    ``max_side_height`` [m] (classes this low are grasped from above too: the side
    grasp's pads would reach under their bottom), ``rim_above`` [m] (depth of a grasp
    from above over the model's grasp point), ``top_clearance`` [m] (the lowest a grasp
    point from above may be over the object's bottom: the pads reach below it),
    ``lying_tilt`` [rad] (an object tipped further than this from its place orientation
    lies on its side and is grasped from above, :func:`lying_grasp`; with it
    ``lying_step``, ``lying_end_keep``, ``finger_margin``, ``opening_margin``,
    ``default_pregrasp``, see :class:`LyingGraspParams`).

    With ``auto``, picks the free hand on the object's side of the base; for a
    ``location`` behind a door, the hand on the door's hinge side (the open panel blocks
    the base from stepping that way). Events:
    ``Selected`` (outputs ``hand``, ``offset``: centre to grasp point, ``grasp``: the grasp
    point, ``opening``: the class's finger gap for it), ``SelectedAbove`` (the class
    defines a grasp from above for that hand, see :func:`top_grasp`; outputs also
    ``approach``, ``pregrasp``, ``descend``: the final grasp point's height over
    ``grasp`` [m], and for a box ``hand_z``: the grasp frame's z that closes the fingers
    across its narrow side), ``NoHandFree``.
    """

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        wanted = str(ctx.input["hand"])
        free = [h for h in robot.hands if not robot.gripper(h).holding]
        if wanted != "auto":
            if wanted not in robot.hands:
                valid = ", ".join(repr(h) for h in ("auto", *robot.hands))
                raise InvalidSkillInput(f"hand {wanted!r} is not one of the robot's hands; valid: {valid}")
            if wanted not in free:
                return self.failed(ctx, "NoHandFree", f"{wanted} already holds something")
            return self._selected(ctx, robot, wanted)
        if not free:
            return self.failed(ctx, "NoHandFree", "both hands hold something")
        p = vector(ctx.input["target"], "SelectArm.target")
        x, y, yaw = robot.base_pose()
        _, left = heading_vectors(yaw)
        side = float((p[:2] - np.array([x, y])) @ left[:2])
        preferred = robot.hands[0] if side >= 0 else robot.hands[1]
        hinge = _door_hinge(robot, ctx.input.get("location"))
        if hinge is not None:  # the open panel stands on the hinge side: reach in with that hand
            preferred = robot.hands[0] if hinge == "left" else robot.hands[1]
        return self._selected(ctx, robot, preferred if preferred in free else free[0])

    @staticmethod
    def _selected(ctx: StateContext, robot: RobotInterface, hand: str) -> str:
        name = str(ctx.input["object"])
        centre = vector(ctx.input["target"], "SelectArm.target")
        lying = lying_grasp(robot, name, hand, LyingGraspParams.from_inputs(ctx.input))
        top = (
            lying[0]
            if lying is not None
            else top_grasp(
                robot,
                name,
                hand,
                min_width=float(ctx.input["min_top_width"]),
                max_side_height=float(ctx.input["max_side_height"]),
            )
        )
        if top is not None:
            ctx.set_output("hand", hand)
            ctx.set_output("offset", list(top.offset))
            ctx.set_output("grasp", (centre + np.asarray(top.offset)).tolist())
            ctx.set_output("approach", list(top.approach))
            ctx.set_output("pregrasp", top.pregrasp)
            if lying is not None:  # pre-shaped (a neighbour may have fallen too), over its bottom as it lies
                opening = side_opening(robot, name, hand)
                if opening is not None:
                    ctx.set_output("opening", opening)
                descend = max(
                    float(ctx.input["rim_above"]), -lying[1] / 2 + float(ctx.input["top_clearance"])
                )
            else:
                descend = top_depth(robot, name, top, ctx.input)
            ctx.set_output("descend", descend)
            if top.up is not None:
                ctx.set_output("hand_z", list(top.up))
            return "SelectedAbove"
        offset = grasp_offset(robot, name, hand)
        # Low objects: grasp no lower than min_grasp_height over their bottom (fingers clear the table).
        height = object_height(robot, name, 0.0)
        lowest = -height / 2 + float(ctx.input["min_grasp_height"]) - float(ctx.input["above"])
        offset[2] = max(offset[2], lowest)
        ctx.set_output("hand", hand)
        ctx.set_output("offset", offset)
        ctx.set_output("grasp", (centre + np.asarray(offset)).tolist())
        opening = side_opening(robot, name, hand)
        if opening is not None:
            ctx.set_output("opening", opening)
        return "Selected"


class CarryPose(RobotAction):
    """Bring a hand to the carry pose in front of the base.

    Inputs: ``hand``, ``forward``, ``lateral``, ``height`` [m] (relative to the base),
    ``pitch`` [rad], ``speed`` [m/s], ``tolerance`` [m]; ``approach`` (optional vector3:
    the hand keeps pointing along it, as a hand holding a bowl's rim from above does,
    instead of the pitched side-grasp orientation), ``hand_z`` (optional vector3: with
    ``approach``, the grasp frame's z, see :attr:`TopGrasp.up`); ``location`` (optional:
    where the object was taken from); ``keep_orientation`` (the hand keeps the orientation
    it has); ``keep_height`` (a hand higher than ``height`` stays at its height: what it
    holds passes back over what it was held over, as a bottle raised out of a bowl after
    pouring). Events: ``Reached``, ``Missed``.

    From a location behind a door (a fridge shelf) the hand first draws straight back,
    keeping its orientation, until it is no farther forward than the carry pose: the
    straight line to the carry pose runs sideways through the shelf, and the held carton
    swept the milk beside it over (48 of 50 juice grasps).
    """

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        hand = str(ctx.input["hand"])
        x, y, yaw = robot.base_pose()
        forward, left = heading_vectors(yaw)
        if _door_hinge(robot, ctx.input.get("location")) is not None:
            self._draw_back(ctx, robot, hand, np.array([x, y, 0.0]), forward)
        sign = 1.0 if hand == robot.hands[0] else -1.0
        height = float(ctx.input["height"])
        here, here_quat = robot.hand_pose(hand)
        if ctx.input.get("keep_height"):
            height = max(height, float(here[2]))
        pos = np.array([x, y, height]) + float(ctx.input["forward"]) * forward
        pos += sign * float(ctx.input["lateral"]) * left
        given = ctx.input.get("approach")
        if ctx.input.get("keep_orientation"):
            quat = here_quat
        elif given is not None:
            quat = approach_orientation(vector(given, "CarryPose.approach"), yaw)
            if ctx.input.get("hand_z") is not None:
                quat = hand_orientation(
                    vector(given, "CarryPose.approach"), vector(ctx.input["hand_z"], "hand_z")
                )
        else:
            quat = hand_orientation(approach_direction(yaw, float(ctx.input["pitch"])))
        res = robot.move_hand(
            hand, pos.tolist(), quat, speed=float(ctx.input["speed"]), tolerance=float(ctx.input["tolerance"])
        )
        if not res.success:
            return self.failed(ctx, "Missed", f"{hand} did not reach the carry pose: {res.reason}")
        return "Reached"

    @staticmethod
    def _draw_back(
        ctx: StateContext, robot: RobotInterface, hand: str, base: FloatArray, forward: FloatArray
    ) -> None:
        """Pull ``hand`` straight back to the carry pose's distance ahead of the base.

        A miss is noted, not fatal: the carry that follows still brings the hand out.
        """
        pos, quat = robot.hand_pose(hand)
        ahead = float(np.dot(np.asarray(pos) - base, forward)) - float(ctx.input["forward"])
        if ahead <= 0.0:
            return
        back = np.asarray(pos, dtype=float) - ahead * forward
        res = robot.move_hand(
            hand,
            back.tolist(),
            quat,
            speed=float(ctx.input["speed"]),
            tolerance=float(ctx.input["tolerance"]),
            continuous=True,
        )
        if not res.success:
            ctx.note(f"{ctx.name}: {hand} could not draw straight back out: {res.reason}")


class MakeRoom(RobotAction):
    """Move every other hand that carries something aside, out of the grasping arm's way.

    Inputs: ``hand`` (the hand about to grasp), ``forward``, ``lateral``, ``height`` [m]
    (the aside pose relative to the base, to the carrying hand's own side), ``speed``,
    ``tolerance``. The carrying hand keeps its orientation (its object stays upright).
    Why: in the carry pose both hands work close to the base's middle, and an arm reaching
    down past a carried cup finds no motion. Event: ``Done`` (a miss is noted, not fatal:
    the grasp may still find its way).
    """

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        grasping = str(ctx.input["hand"])
        x, y, yaw = robot.base_pose()
        forward, left = heading_vectors(yaw)
        for hand in robot.hands:
            if hand == grasping or not robot.gripper(hand).holding:
                continue
            sign = 1.0 if hand == robot.hands[0] else -1.0
            pos = np.array([x, y, float(ctx.input["height"])]) + float(ctx.input["forward"]) * forward
            pos += sign * float(ctx.input["lateral"]) * left
            _, quat = robot.hand_pose(hand)
            res = robot.move_hand(
                hand,
                pos.tolist(),
                quat,
                speed=float(ctx.input["speed"]),
                tolerance=float(ctx.input["tolerance"]),
            )
            if not res.success:
                ctx.note(f"{ctx.name}: {hand} could not move aside: {res.reason}")
        return "Done"


class VerifyGrasp(RobotAction):
    """Inputs: ``hand``, ``object``, ``settle`` [s], ``closed_at`` (optional: the hand's pose
    when its fingers closed, :class:`~skills.states.gripper.ShapeGripper`'s output).

    Weighs what the hand carries while it settles (:func:`skills.grip.weigh`), then checks
    that the gripper still holds something (its pads and finger gap), that a hand holding
    from the side stopped its fingers at least half the class's narrowest width apart, and
    that the wrist carries about the object's modelled mass (:func:`skills.grip.check_load`): the held
    object is the one the robot reached for, and its weight says the fingers did not close
    on something else. On success the object is attached to the hand in working memory (it
    now moves with the hand), taken where the hand closed: memory still believes the object
    where it stood, and the lift and carry since took it 20-40 cm away (attached here, its
    belief stayed that far from the hand, and every sighting of it became a new object).
    Events: ``Holding``, ``Lost``.
    """

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        hand, name = str(ctx.input["hand"]), str(ctx.input["object"])
        weight = weigh(robot, hand, max(float(ctx.input["settle"]), 0.1))
        if not robot.gripper(hand).holding:
            return self.failed(ctx, "Lost", f"{name} is not in {hand} after the lift")
        reading = robot.gripper(hand)
        known = modelled(robot, name)
        if known is not None:
            model = known[1]
            # from the side the fingers close across the object's body: a gap under half its
            # narrowest width closed on something else (from above they may pinch a rim or a handle)
            if not points_down(robot.hand_pose(hand)[1]):
                narrowest = min(model.size[0], model.size[1])
                if reading.opening < 0.5 * narrowest:
                    return self.failed(
                        ctx,
                        "Lost",
                        f"{name} is not what {hand} holds: its fingers stopped "
                        f"{reading.opening * 100:.1f} cm apart, {name} is {narrowest * 100:.1f} cm across",
                    )
            check = check_load(weight, model.mass)
            if not check.fits:
                return self.failed(ctx, "Lost", f"{name} is not what {hand} holds: {check.reason}")
        working = robot.memory.working
        if working.has_object(name):
            closed = ctx.input.get("closed_at")
            taken = None
            now = robot.memory_time()
            if closed is not None:
                values = [float(v) for v in closed]
                taken = Pose.make(values[:3], values[3:7])
                # memory's hand where the arm says it is now, so that the object is carried
                # from where the hand closed to here (perception's last update may lag)
                pos, quat = robot.hand_pose(hand)
                try:
                    working.set_hand_pose(robot.name, hand, Pose.make(pos, quat), now)
                except UnknownEntity:
                    taken = None  # memory knows no such robot: keep the object where it is
            working.attach(name, hand, now, taken_at=taken)
        return "Holding"


GRASP_BEHAVIOURS = {
    "SelectArm": SelectArm,
    "CarryPose": CarryPose,
    "MakeRoom": MakeRoom,
    "VerifyGrasp": VerifyGrasp,
}
