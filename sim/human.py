"""The simulated person: takes handed-over objects, moves things, closes doors, answers questions.

The person's hand ``human_hand`` is a kinematic (mocap) cradle: it reaches out to a
handover point and comes up under the object the robot holds out. Once the hand is there
and touches the object, the person's fingers close on it: a weld between hand and object,
made at the pose they touch in, so a tall carton cannot tip out over the cradle's walls
when the robot lets go. The weld is the person's grip, not a fact anybody reads: who
holds what is measured from contacts (sim.ground_truth), never from the weld. Moving an
object from one place to another and closing a door are scripted kinematic acts; every act
is written to the world's event log with ``actor="human"`` so that nobody mistakes it for
the robot's doing.

Questions go to a pluggable :class:`Responder`; responders are registered by name in
:data:`RESPONDERS` (``scripted`` for tests, ``knows`` from the scenario, ``prompt`` for the
command line).
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Protocol

import mujoco
import numpy as np

from knowledge.geometry import FloatArray
from sim.errors import SimError, UnknownSimEntity
from sim.scene import human_grip_name, human_hand_rest
from sim.world import HUMAN_HAND, DoorInfo, KitchenWorld, yaw_quat

__all__ = [
    "RESPONDERS",
    "KnowsResponder",
    "PromptResponder",
    "Responder",
    "ScriptedResponder",
    "SimHuman",
    "register_responder",
]

logger = logging.getLogger(__name__)

HUMAN_TICK = 0.02  #: [s] period of the person's motions (hand and doors)
DOOR_CLEARANCE = 0.05  #: [m] a door the person swings waits while the robot is this close to it
#: the grip's angular stiffness against its linear one (MuJoCo's weld torquescale): at 1,
#: friction on a carton's bottom from the palm tilted it 50 degrees in a 0.3 m/s motion
GRIP_TORQUESCALE = 10.0


class Responder(Protocol):
    """Answers a question put to the person."""

    def answer(self, question: str) -> str: ...


@dataclass
class ScriptedResponder:
    """Answers from a table: the first key contained in the question (case-insensitive) wins.

    Without a table (``ScriptedResponder()``, the command line's ``--responder scripted``)
    every question gets the default.
    """

    answers: Mapping[str, str] = field(default_factory=dict)
    default: str = "I don't know"
    asked: list[str] = field(default_factory=list)

    def answer(self, question: str) -> str:
        """The scripted answer to ``question``."""
        self.asked.append(question)
        q = question.lower()
        for key, reply in self.answers.items():
            if key.lower() in q:
                return reply
        return self.default


@dataclass
class KnowsResponder:
    """Answers "where is X?" from what the scenario says the person knows (object -> location)."""

    knows: Mapping[str, str] = field(default_factory=dict)
    default: str = "I don't know"

    def answer(self, question: str) -> str:
        """The location of the first object named in ``question``, else the default."""
        words = question.lower().replace("?", " ").replace(",", " ").split()
        for obj, where in self.knows.items():
            if obj.lower() in words or obj.lower().replace("_", " ") in question.lower():
                return where
        return self.default


@dataclass
class PromptResponder:
    """Asks the person at the terminal (the CLI's responder); ``ask`` is injectable for tests."""

    ask: Callable[[str], str] = input

    def answer(self, question: str) -> str:
        """Whatever the person types."""
        return self.ask(f"{question} ").strip()


RESPONDERS: dict[str, Callable[..., Responder]] = {}


def register_responder(name: str, factory: Callable[..., Responder]) -> None:
    """Make a responder available by name (the command line's ``--responder NAME``).

    The command line calls ``factory()`` without arguments, except for ``knows`` (the
    scenario's beliefs, :class:`SimHuman`'s default) and ``prompt`` (given an ``ask`` that
    reads the terminal).
    """
    RESPONDERS[name] = factory


register_responder("scripted", ScriptedResponder)
register_responder("knows", KnowsResponder)
register_responder("prompt", PromptResponder)


class SimHuman:
    """The person in the kitchen; all acts run on simulated time and are logged as the human's."""

    def __init__(self, world: KitchenWorld, name: str = "human", responder: Responder | None = None) -> None:
        self.world = world
        self.name = name
        try:
            agent = world.world.agent(name)
        except StopIteration:
            raise UnknownSimEntity(
                name, "human", [a.name for a in world.world.agents if a.kind == "human"]
            ) from None
        self.pose = world.world.agent_pose(name)
        self.responder: Responder = responder or KnowsResponder(dict(agent.knows))
        self._hand_body = world.body_id(HUMAN_HAND)
        self._mocap = int(world.model.body_mocapid[self._hand_body])
        self._grip_ids = {
            obj: int(mujoco.mj_name2id(world.model, mujoco.mjtObj.mjOBJ_EQUALITY, human_grip_name(obj)))
            for obj in world.objects
        }
        self._reach_for: str | None = None  # the object the hand came up under, to grip at touch
        self.gripping: str | None = None  #: the object the person's fingers are closed on
        self._motion: tuple[float, float, FloatArray, FloatArray] | None = None
        self._queue: list[tuple[FloatArray, float]] = []  # waypoints after the current motion
        self._door_motion: tuple[str, float, float, float, float] | None = None
        self._robot_geoms: list[int] | None = None  # geoms a closing door keeps clear of
        self._remove = world.add_ticker(self._tick, HUMAN_TICK, "human")
        self.questions: list[tuple[str, str]] = []

    def reattach(self) -> None:
        """Register the human's ticker again after :meth:`KitchenWorld.reset`."""
        self._motion = None
        self._queue = []
        self._door_motion = None
        self._reach_for = None
        self.gripping = None  # the reset cleared the welds (mjData.eq_active)
        self._remove = self.world.add_ticker(self._tick, HUMAN_TICK, "human")

    # -- questions ------------------------------------------------------------------------
    def ask(self, question: str) -> str:
        """Put a question to the person; the answer is logged."""
        reply = self.responder.answer(question)
        self.questions.append((question, reply))
        self.world.record(self.name, "answered", question=question, answer=reply)
        return reply

    # -- hand -------------------------------------------------------------------------------
    @property
    def hand_position(self) -> FloatArray:
        """Where the cradle of the person's hand is now."""
        return np.array(self.world.data.mocap_pos[self._mocap])

    def rest_position(self) -> FloatArray:
        """Where the hand rests."""
        return np.array(human_hand_rest(self.pose))

    def handover_point(self, reach: float = 0.8) -> FloatArray:
        """The point the hand reaches out to when taking something: ``reach`` ahead of the body
        (over the middle of a dining table), in front of the person's right shoulder."""
        x, y, yaw = self.pose
        return np.array(
            [
                x + reach * math.cos(yaw) + 0.15 * math.sin(yaw),
                y + reach * math.sin(yaw) - 0.15 * math.cos(yaw),
                1.0,
            ]
        )

    def move_hand(self, target: FloatArray, speed: float = 0.3, *, below: float = 0.0) -> float:
        """Start moving the hand to ``target``; returns how long it takes [s].

        With ``below`` [m] the hand first goes that far under the target and then rises
        to it, as a person slides a palm under an object held out to them: a palm that
        went straight to just under a carton's bottom struck its side on the way and
        tipped it out of the robot's fingers.
        """
        goal = np.asarray(target, dtype=float)
        stops = [goal - np.array([0.0, 0.0, below]), goal] if below > 0.0 else [goal]
        self._queue = [(p, speed) for p in stops[1:]]
        duration = self._start(stops[0], speed)
        here = stops[0]
        for p, _ in self._queue:
            duration += max(float(np.linalg.norm(p - here)) / speed, 0.1)
            here = p
        return duration

    def _start(self, target: FloatArray, speed: float) -> float:
        start = self.hand_position
        duration = max(float(np.linalg.norm(np.asarray(target) - start)) / speed, 0.1)
        self._motion = (self.world.time, duration, start, np.asarray(target, dtype=float))
        return duration

    def reach_out(self) -> FloatArray:
        """Hold the hand out for a handover and wait until it is there; returns the cradle's top centre."""
        point = self.handover_point()
        self.world.step(self.move_hand(point) + 0.1)
        return point + np.array([0.0, 0.0, 0.006])

    def reach_for(self, name: str) -> None:
        """Grip ``name`` as soon as the hand, at rest where it was sent, touches it."""
        if self.gripping is None:
            self._reach_for = name

    def grip(self, name: str) -> None:
        """Close the fingers on ``name`` where it is now relative to the hand (logged)."""
        eq = self._grip_ids.get(name, -1)
        if eq < 0:
            raise UnknownSimEntity(name, "object the person can grip", sorted(self._grip_ids))
        m, d = self.world.model, self.world.data
        obj = self.world.object_info(name).body_id
        inv = np.zeros(4)
        mujoco.mju_negQuat(inv, d.xquat[self._hand_body])
        rel = np.zeros(3)
        mujoco.mju_rotVecQuat(rel, d.xpos[obj] - d.xpos[self._hand_body], inv)
        relq = np.zeros(4)
        mujoco.mju_mulQuat(relq, inv, d.xquat[obj])
        m.eq_data[eq][:3] = 0.0  # anchor at the object's origin
        m.eq_data[eq][3:6] = rel
        m.eq_data[eq][6:10] = relq
        m.eq_data[eq][10] = GRIP_TORQUESCALE
        d.eq_active[eq] = 1
        self.gripping, self._reach_for = name, None
        self.world.record(self.name, "gripped", object=name)

    def let_go(self) -> str | None:
        """Open the fingers; returns what they held (logged), or None."""
        name, self.gripping, self._reach_for = self.gripping, None, None
        if name is not None:
            self.world.data.eq_active[self._grip_ids[name]] = 0
            self.world.record(self.name, "let_go", object=name)
        return name

    def _touches(self, name: str) -> bool:
        m, d = self.world.model, self.world.data
        obj = self.world.object_info(name).body_id
        for i in range(d.ncon):
            b1, b2 = int(m.geom_bodyid[d.contact[i].geom1]), int(m.geom_bodyid[d.contact[i].geom2])
            if {b1, b2} == {obj, self._hand_body}:
                return True
        return False

    def take(self) -> str | None:
        """Draw the hand back with whatever lies in it; returns the object's name, or None.

        Logged as the human taking the object. The robot must have let go first.
        """
        from sim.ground_truth import ground_truth

        held = [n for n, o in ground_truth(self.world).objects.items() if o.held_by == HUMAN_HAND]
        self.world.step(self.move_hand(self.rest_position(), speed=0.2) + 0.2)
        took = held[0] if held else None
        self.world.record(self.name, "took", object=took)
        return took

    def _tick(self, world: KitchenWorld) -> None:
        # The fingers close only on a hand at rest: a palm rising past a carton's side
        # touches it too, and a grip there would drag it up out of the robot's fingers.
        if self._reach_for is not None and self._motion is None and self._touches(self._reach_for):
            self.grip(self._reach_for)
        if self._motion is not None:
            t0, duration, a, b = self._motion
            s = min((world.time - t0) / duration, 1.0)
            s = 0.5 - 0.5 * math.cos(math.pi * s)
            world.data.mocap_pos[self._mocap] = a + s * (b - a)
            world.data.mocap_quat[self._mocap] = yaw_quat(self.pose[2])
            if s >= 1.0:
                self._motion = None
                if self._queue:
                    target, speed = self._queue.pop(0)
                    self._start(target, speed)
        if self._door_motion is not None:
            door, t0, duration, a0, a1 = self._door_motion
            info = world.doors[door]
            closing = a1 < a0
            if closing and self._door_meets_something(info):
                # The person does not shut a door on the robot: while its arm (or what it
                # carries) is within reach of the panel, the door waits, free to give way,
                # and swings on from where it is once the way is clear. Swung on regardless,
                # the panel went through the arm reaching into the fridge and shoved it 20 cm
                # aside; held where it met the arm, it pinned the arm.
                here = float(world.data.qpos[info.qpos_adr])
                left = abs(a1 - here) / max(abs(a1 - a0), 1e-6)
                self._door_motion = (door, world.time, max(duration * left, HUMAN_TICK), here, a1)
                return
            s = min((world.time - t0) / duration, 1.0)
            world.data.qpos[info.qpos_adr] = a0 + s * (a1 - a0)
            world.data.qvel[info.dof_adr] = 0.0
            if s >= 1.0:
                self._door_motion = None

    def _door_meets_something(self, info: DoorInfo) -> bool:
        """Whether the door's panel touches anything but the furniture it closes, or comes
        within :data:`DOOR_CLEARANCE` of the robot."""
        m, d = self.world.model, self.world.data
        panel = set(info.geom_ids)
        for i in range(d.ncon):
            c = d.contact[i]
            for mine, other in ((c.geom1, c.geom2), (c.geom2, c.geom1)):
                if int(mine) in panel and int(other) not in panel:
                    owner = self.world.body_owner(int(m.geom_bodyid[other]))
                    if owner not in (info.of, "world", ""):
                        return True
        if self._robot_geoms is None:
            self._robot_geoms = [
                g for g in range(m.ngeom) if self.world.body_owner(int(m.geom_bodyid[g])) == "robot"
            ]
        return any(
            mujoco.mj_geomDistance(m, d, g, r, DOOR_CLEARANCE, None) < DOOR_CLEARANCE
            for g in info.geom_ids
            for r in self._robot_geoms
        )

    # -- acts on the world -------------------------------------------------------------------
    def move_object(self, name: str, to: str, xy: tuple[float, float] | None = None) -> None:
        """Put an object on placement location ``to`` (kinematic; logged as the human's act)."""
        info = self.world.object_info(name)
        region = self.world.region(to)
        if xy is None:
            xy = (region.center[0], region.center[1])
        if not region.contains((xy[0], xy[1], region.center[2])):
            raise SimError(
                f"({xy[0]}, {xy[1]}) is not on {to!r} (centre {region.center[:2]}, "
                f"half size {region.half_extents[:2]})"
            )
        top = region.center[2] - region.half_extents[2] + 0.02
        z = top + info.geometry.rest_half_height() + 0.002
        before = self.world.object_position(name)
        if self.gripping == name:
            self.let_go()
        self.world.set_object_pose(name, (xy[0], xy[1], z), info.geometry.place_quat)
        self.world.record(self.name, "moved_object", object=name, to=to, frm=before.tolist())

    def set_door(self, door: str, angle: float, duration: float = 1.0) -> None:
        """Swing a door to ``angle`` over ``duration`` seconds (logged as the human's act)."""
        info = self.world.door_info(door)
        lo, hi = (float(v) for v in self.world.model.jnt_range[info.joint_id])
        if not lo <= angle <= hi:
            raise SimError(f"door {door!r}: angle {angle} outside its range [{lo}, {hi}]")
        self._door_motion = (
            door,
            self.world.time,
            duration,
            float(self.world.data.qpos[info.qpos_adr]),
            angle,
        )
        self.world.record(self.name, "closed_door" if angle <= 0.01 else "opened_door", door=door)

    def close_door(self, door: str, duration: float = 1.0) -> None:
        """Close a door (logged as the human's act)."""
        self.set_door(door, 0.0, duration)

    def open_door(self, door: str, angle: float = 1.75, duration: float = 1.0) -> None:
        """Open a door (logged as the human's act)."""
        self.set_door(door, angle, duration)
