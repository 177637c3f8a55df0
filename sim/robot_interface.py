"""The simulated robot behind :class:`skills.interface.RobotInterface`.

This adapter is the only place where skills meet the simulator: it turns the interface's
calls into :class:`sim.control.RobotControl` motions (which step physics in simulated
time), runs :class:`sim.perception.Perception` into the robot's working memory, and keeps
the simulator's ground truth, the human and the fault injector at hand for the executive,
tests and benchmarks (those are *not* part of the interface: a skill cannot see them).
It imports only :mod:`skills.interface` from ``skills``.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from knowledge.memory import RobotMemory
from sim.control import RobotControl
from sim.errors import UnknownSimEntity
from sim.faults import FaultInjector
from sim.ground_truth import GroundTruth, ground_truth, particles_inside
from sim.human import SimHuman
from sim.perception import Perception, PerceptionConfig
from sim.robot import HANDS, ROBOT_NAME, arm_joint_names, rest_posture
from sim.world import KitchenWorld, build_world
from skills.interface import DoorReading, GripperReading, MotionOutcome

__all__ = ["SimRobot", "SimRobotConfig", "open_sim_robot"]

logger = logging.getLogger(__name__)


@dataclass(frozen=True)
class SimRobotConfig:
    """How the adapter runs perception: continuous rate and the rate inside :meth:`SimRobot.perceive`."""

    background_rate: float = 2.0  #: [Hz] looks while the robot does anything
    look_period: float = 0.1  #: [s] between looks inside perceive()
    stop_time: float = 0.2  #: [s] a stop command takes to settle
    handover_radius: float = (
        0.45  #: [m] the person reacts to an object held out this close to their reach point
    )
    held_radius: float = 0.08  #: [m] an object this close to a holding hand is the one held
    hand_settled: float = 0.01  #: [m] the person's hand is where it should be
    palm_below: float = 0.06  #: [m] the palm comes up from this far under an offered object (walls: 5 cm)
    offer_still: float = 0.005  #: [m] an offer moving less between two looks is held out still
    reaction_period: float = 0.1  #: [s] how often the person looks


class SimRobot:
    """The MuJoCo robot as a :class:`skills.interface.RobotInterface`.

    Args:
        world: the compiled kitchen (its current state is where the robot starts).
        memory: the robot's memory; perception writes into ``memory.working``.
        seed: seeds perception noise and the world's generator.
        config: perception rates.
    """

    def __init__(
        self, world: KitchenWorld, memory: RobotMemory, *, seed: int = 0, config: SimRobotConfig | None = None
    ) -> None:
        self.world = world
        self._memory = memory
        self.config = config or SimRobotConfig()
        world.reset(seed)
        self.control = RobotControl(world)
        self.perception = Perception(world, PerceptionConfig(), np.random.default_rng(seed))
        self.human = SimHuman(world)
        self.faults = FaultInjector(world, control=self.control, perception=self.perception, human=self.human)
        self._offset = max(memory.working.time - world.time, 0.0)
        self._remove_perception = world.add_ticker(
            lambda _w: self.perception.update_memory(self._memory.working, self._offset),
            1.0 / self.config.background_rate,
            "background_perception",
        )
        self._doors: dict[str, DoorReading] = {}
        self._human_target: np.ndarray | None = None
        self._offer_seen: dict[str, np.ndarray] = {}  # where each holding hand was at the last look
        world.add_ticker(self._human_reacts, self.config.reaction_period, "human_handover")

    # -- interface: identity, memory, clock ---------------------------------------------
    @property
    def name(self) -> str:
        return ROBOT_NAME

    @property
    def hands(self) -> tuple[str, ...]:
        return HANDS

    @property
    def memory(self) -> RobotMemory:
        return self._memory

    def now(self) -> float:
        return self.world.time

    def memory_time(self) -> float:
        return self.world.time + self._offset

    def wait(self, seconds: float) -> None:
        self.world.step(seconds)

    # -- base -------------------------------------------------------------------------------
    def base_pose(self) -> tuple[float, float, float]:
        return self.perception.base_pose()

    def move_base(self, x: float, y: float, yaw: float, *, speed: float, timeout: float) -> MotionOutcome:
        return _outcome(self.control.move_base(x, y, yaw, speed=speed, timeout=timeout))

    def stop(self) -> None:
        x, y, yaw = self.control.base_pose()
        self.control.move_base(x, y, yaw, timeout=self.config.stop_time)
        for hand in HANDS:
            self.control.move_arm_joints(hand, self.arm_joints(hand), duration=self.config.stop_time)

    # -- arms -----------------------------------------------------------------------------
    def hand_pose(self, hand: str) -> tuple[tuple[float, float, float], tuple[float, float, float, float]]:
        pos, quat = self.control.hand_pose(hand)
        return (float(pos[0]), float(pos[1]), float(pos[2])), (
            float(quat[0]),
            float(quat[1]),
            float(quat[2]),
            float(quat[3]),
        )

    def move_hand(
        self,
        hand: str,
        position: Sequence[float],
        orientation: Sequence[float],
        *,
        speed: float,
        tolerance: float,
        continuous: bool = False,
        settle: float = 1.0,
        line_tolerance: float | None = None,
    ) -> MotionOutcome:
        return _outcome(
            self.control.move_hand(
                hand,
                position,
                orientation,
                speed=speed,
                tolerance=tolerance,
                continuous=continuous,
                settle=settle,
                line_tolerance=line_tolerance,
            )
        )

    def arm_joints(self, hand: str) -> dict[str, float]:
        self._check_hand(hand)
        q = self.control.joint_positions()
        return {name: q[name] for name in arm_joint_names(hand)}

    def move_arm_joints(self, hand: str, values: Mapping[str, float], *, duration: float) -> MotionOutcome:
        return _outcome(self.control.move_arm_joints(hand, dict(values), duration=duration))

    def rest_posture(self, hand: str) -> dict[str, float]:
        self._check_hand(hand)
        return rest_posture(hand)

    # -- grippers --------------------------------------------------------------------------
    def gripper(self, hand: str) -> GripperReading:
        return _reading(self.control.gripper(hand))

    def open_gripper(self, hand: str, width: float | None = None) -> GripperReading:
        return _reading(self.control.open_gripper(hand, width))

    def close_gripper(self, hand: str, force: float) -> GripperReading:
        return _reading(self.control.close_gripper(hand, force))

    # -- head and perception ------------------------------------------------------------------
    def head_position(self) -> tuple[float, float, float]:
        pos, _ = self.perception.camera_pose()
        return float(pos[0]), float(pos[1]), float(pos[2])

    def field_of_view(self) -> tuple[float, float]:
        return math.atan(self.perception._tan_x), math.atan(self.perception._tan_y)

    def look_at(self, point: Sequence[float]) -> MotionOutcome:
        return _outcome(self.control.look_at(point))

    def perceive(self, seconds: float) -> tuple[str, ...]:
        """Look for ``seconds``; the memory instances the looks were associated with that
        plans may use (confirmed, not tentative, not lost), by memory's names."""
        seen: set[str] = set()
        end = self.world.time + seconds
        while True:
            for found in self.perception.update_memory(self._memory.working, self._offset):
                seen.add(found.instance)
            if self.world.time + 1e-9 >= end:
                break
            self.world.step(min(self.config.look_period, end - self.world.time))
        working = self._memory.working
        return tuple(sorted(n for n in seen if working.has_object(n) and working.object(n).plannable))

    def perceive_door(self, door: str) -> DoorReading:
        info = self.world.door_info(door)
        seen = any(obs.name == door for obs in self.perception.doors())
        if not seen and door in self._doors:
            return DoorReading(**{**self._doors[door].__dict__, "seen": False})
        m, d = self.world.model, self.world.data
        handle = next(
            (g for g in info.geom_ids if (m.geom(g).name or "").endswith("_handle")), info.geom_ids[-1]
        )
        noise = self.perception.rng.normal(0.0, self.perception.config.position_sigma, 3)
        hpos = np.array(d.geom_xpos[handle]) + noise
        body = int(m.jnt_bodyid[info.joint_id])
        hinge = np.array(d.xpos[body])
        axis = np.array(d.xaxis[info.joint_id])
        angle = float(d.qpos[info.qpos_adr]) + float(self.perception.rng.normal(0.0, 0.01))
        reading = DoorReading(
            door,
            angle,
            (float(hpos[0]), float(hpos[1]), float(hpos[2])),
            (float(hinge[0]), float(hinge[1]), 0.0),
            1.0 if axis[2] > 0 else -1.0,
            True,
        )
        self._doors[door] = reading
        return reading

    def perceive_contents(self, container: str) -> dict[str, int]:
        # Still ground truth's particle count (the contents issue replaces it by weight and
        # sight). Memory's names are not the world's, so the count is translated both ways
        # with perception's own record of which world object each instance's detections came
        # from: the oracle stays an oracle, and the rest of the robot keeps its own names.
        target = self._aimed_at(container)
        self.look_at(self.world.object_position(target).tolist())
        counts = particles_inside(self.world, target)
        mine = self._instances_of()
        out: dict[str, int] = {}
        for source, n in counts.items():
            name = mine.get(source, source)
            out[name] = out.get(name, 0) + n
        return out

    def _instances_of(self) -> dict[str, str]:
        """World object -> the memory instance most of its detections went to."""
        best: dict[str, tuple[int, str]] = {}
        for instance, counts in self.perception.identities.items():
            if not self._memory.working.has_object(instance):
                continue
            for truth, n in counts.items():
                if n > best.get(truth, (0, ""))[0]:
                    best[truth] = (n, instance)
        return {truth: instance for truth, (_n, instance) in best.items()}

    def _aimed_at(self, name: str) -> str:
        """The world object a sensor aimed at memory's ``name`` measures: the one its
        detections came from, else the one nearest memory's belief of it."""
        aliases = self.perception.truth_aliases()
        if name in aliases:
            return aliases[name]
        working = self._memory.working
        if name in self.world.objects or not working.has_object(name):
            self.world.object_info(name)  # UnknownSimEntity, naming what there is
            return name
        p = np.asarray(working.object(name).pose.position, dtype=float)
        best = min(self.world.objects, key=lambda n: float(np.linalg.norm(self.world.object_position(n) - p)))
        if float(np.linalg.norm(self.world.object_position(best) - p)) > 0.3:
            raise UnknownSimEntity(name, "object where memory believes it", ())
        return best

    # -- the person's part in a handover ----------------------------------------------------------
    def _human_reacts(self, _world: KitchenWorld) -> None:
        """The person puts a hand under an object the robot holds out near them, and keeps it there.

        The person waits until the offer is held still, then slides the palm in from below
        (:attr:`SimRobotConfig.palm_below`): a palm that chased a carton still moving in,
        at the height of its bottom, struck its side and tipped it out of the fingers.
        """
        point = self.human.handover_point()
        offered = False
        for hand in HANDS:
            pos, _ = self.control.hand_pose(hand)
            # the distance first: whether the fingers hold goes through every contact, and this
            # ticker runs at 10 Hz through every skill (a quarter of a pour's ticker time)
            if float(np.linalg.norm(pos[:2] - point[:2])) > self.config.handover_radius:
                continue
            if not self.control.gripper(hand).holding:
                continue
            last = self._offer_seen.get(hand)
            self._offer_seen[hand] = np.array(pos)
            if self._human_target is None and (
                last is None or float(np.linalg.norm(pos - last)) > self.config.offer_still
            ):
                offered = True  # still coming: the person waits until it is held out still
                continue
            held = [
                n
                for n in self.world.objects
                if float(np.linalg.norm(self.world.object_position(n) - pos)) < self.config.held_radius
            ]
            if not held:
                continue
            offered = True
            obj = self.world.object_info(held[0])
            # under its lowest point as it hangs now: a carton tipped 6 degrees in the fingers
            # reaches 4 mm lower than upright, and the rising palm pushed it out of the grip
            quat = self.world.data.xquat[obj.body_id]
            under = self.world.object_position(held[0]) - np.array(
                [0.0, 0.0, obj.geometry.half_height(quat) + 0.007]
            )
            if self._human_target is not None:
                # Never raise a palm already offered: pressing up under the object lifts it,
                # the object rises, a palm that followed it would push it out of the fingers.
                under[2] = min(under[2], float(self._human_target[2]))
            if (
                self._human_target is None
                or float(np.linalg.norm(self._human_target - under)) > self.config.hand_settled
            ):
                below = self.config.palm_below if self._human_target is None else 0.0
                self._human_target = under
                self.human.move_hand(under, below=below)
        if not offered:
            self._human_target = None  # the next offer is met afresh, at its own height
            self._offer_seen.clear()

    # -- outside the interface: the judge and the world's other actors -----------------------
    def ground_truth(self) -> GroundTruth:
        """The simulator's ground truth now (never shown to skills)."""
        return ground_truth(self.world)

    def truth_aliases(self) -> dict[str, str]:
        """For the verdict: memory instance -> the world object it was associated with, where
        the names differ (see :meth:`sim.perception.Perception.truth_aliases`)."""
        return self.perception.truth_aliases()

    def _check_hand(self, hand: str) -> None:
        if hand not in HANDS:
            raise UnknownSimEntity(hand, "robot hand", HANDS)

    def close(self) -> None:
        """Stop the background perception."""
        self._remove_perception()


def _outcome(res: Any) -> MotionOutcome:
    return MotionOutcome(
        bool(res.success), str(res.reason), float(res.position_error), float(res.duration), res.failed_at
    )


def _reading(state: Any) -> GripperReading:
    return GripperReading(state.hand, float(state.opening), float(state.force), bool(state.holding))


def open_sim_robot(memory: RobotMemory, *, seed: int = 0, world: KitchenWorld | None = None) -> SimRobot:
    """Build the scenario's world for ``memory`` (or reuse ``world``, reset) and wrap it as a robot."""
    if world is None:
        world = build_world(memory.scenario.world, memory.prior.object_models)
    return SimRobot(world, memory, seed=seed)
