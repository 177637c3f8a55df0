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
from dataclasses import dataclass, field
from typing import Any

import mujoco
import numpy as np

from knowledge.errors import KnowledgeError, UnknownEntity
from knowledge.memory import RobotMemory
from knowledge.scenario.doors import DOOR_MAX_ANGLE, DoorGeometry, door_geometry
from sim.contents_camera import ContentsCamera
from sim.control import RobotControl
from sim.door_camera import DoorCamera, angle_from_hand
from sim.errors import SimError, UnknownSimEntity
from sim.faults import FaultInjector
from sim.handover import PersonTakesOffers
from sim.human import SimHuman
from sim.localization import LocalizationConfig, Localizer
from sim.observations import PerceptionConfig
from sim.perception import Perception
from sim.robot import HANDS, ROBOT_NAME, arm_joint_names, rest_posture
from sim.scene import build_world
from sim.sensors import RobotSensors, SensorNoise, grip_empty, grip_holds
from sim.stain_camera import StainCamera
from sim.world import KitchenWorld
from skills.interface import (
    ContentsReading,
    DoorReading,
    GripperReading,
    MotionOutcome,
    StainReading,
    WristReading,
)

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
    # a base that arrived in its joints' frame but stands farther than this off its target as
    # the (since corrected) estimate sees it takes a correcting step: (distance [m], turn [rad])
    base_tolerance: tuple[float, float] = (0.01, 0.02)
    base_corrections: int = 1  #: correcting steps at most
    localization: LocalizationConfig = field(default_factory=LocalizationConfig)  #: odometry, laser, filter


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
        #: the body sensors as the robot reads them: noisy, on a stream of their own
        self.sensors = RobotSensors(world, SensorNoise(), np.random.default_rng((seed, 30)))
        # the map and the starting pose come from the robot's knowledge of the world
        self.localizer = Localizer(
            world, memory.scenario.world, self.config.localization, np.random.default_rng([seed, 20])
        )
        # the depth looks aim where the map and memory say, through the base's estimate
        frame = self.localizer.frame
        self.contents_camera = ContentsCamera(world, np.random.default_rng((seed, 31)), frame=frame)
        self.stain_camera = StainCamera(world, np.random.default_rng((seed, 37)), frame=frame)
        self.door_camera = DoorCamera(world, np.random.default_rng((seed, 32)), frame=frame)
        self.perception = Perception(
            world,
            PerceptionConfig(),
            np.random.default_rng(seed),
            sensors=self.sensors,
            localizer=self.localizer,
            door_camera=self.door_camera,
            door_map={
                d.name: door_geometry(memory.scenario.world, d.name) for d in memory.scenario.world.doors
            },
        )
        self.human = SimHuman(world)
        self.faults = FaultInjector(world, control=self.control, perception=self.perception, human=self.human)
        self._offset = max(memory.working.time - world.time, 0.0)
        self._remove_perception = world.add_ticker(
            lambda _w: self.perception.update_memory(self._memory.working, self._offset),
            1.0 / self.config.background_rate,
            "background_perception",
        )
        self._doors: dict[str, DoorReading] = {}
        #: the person's side of a hand-over: a world actor, not the robot's
        self.handover = PersonTakesOffers(world, self.control, self.human, self.config)
        world.add_ticker(self.handover.react, self.config.reaction_period, "human_handover")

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
        return self.localizer.pose()

    def base_pose_covariance(self) -> tuple[tuple[float, float, float], ...]:
        cov = self.localizer.covariance()
        return tuple((float(r[0]), float(r[1]), float(r[2])) for r in cov)

    def move_base(self, x: float, y: float, yaw: float, *, speed: float, timeout: float) -> MotionOutcome:
        """Drive to (x, y, yaw) in the map frame, as the robot's estimate places it.

        The servo acts on the base's joints; the target goes to it through the estimate
        (:meth:`sim.localization.Localizer.to_joint_frame`). Scans fix the estimate on the
        way, so a base that arrived in the joints' frame may stand off the target as the
        robot now sees it: one short correcting step follows where it does.
        """
        start = self.world.time
        res = self.control.move_base(
            *self.localizer.to_joint_frame((x, y, yaw)), speed=speed, timeout=timeout
        )
        for _ in range(self.config.base_corrections):
            if not res.success:
                break
            err, turn = self._base_error(x, y, yaw)
            if err < self.config.base_tolerance[0] and turn < self.config.base_tolerance[1]:
                break
            left = timeout - (self.world.time - start)
            if left <= 0:
                break
            res = self.control.move_base(
                *self.localizer.to_joint_frame((x, y, yaw)), speed=speed, timeout=left
            )
        err, turn = self._base_error(x, y, yaw)
        ok = bool(
            res.success
            and err < 2 * self.config.base_tolerance[0]
            and turn < 2 * self.config.base_tolerance[1]
        )
        reason = res.reason if not res.success else "" if ok else f"base stopped {err:.3f} m from the goal"
        return MotionOutcome(ok, reason, err, self.world.time - start, None)

    def _base_error(self, x: float, y: float, yaw: float) -> tuple[float, float]:
        """Distance [m] and turn [rad] from the estimated pose to a target."""
        bx, by, byaw = self.localizer.pose()
        return math.hypot(x - bx, y - by), abs(math.atan2(math.sin(yaw - byaw), math.cos(yaw - byaw)))

    def stop(self) -> None:
        x, y, yaw = self.control.base_pose()
        self.control.move_base(x, y, yaw, timeout=self.config.stop_time)
        for hand in HANDS:
            self.control.move_arm_joints(hand, self.arm_joints(hand), duration=self.config.stop_time)

    # -- arms -----------------------------------------------------------------------------
    def hand_pose(self, hand: str) -> tuple[tuple[float, float, float], tuple[float, float, float, float]]:
        """The grasp point by the arm's forward kinematics, on the map through the base's estimate."""
        self._check_hand(hand)
        return self.perception.hand_pose(hand)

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
        # a target on the map, reached where the joints' frame has it through the estimate
        joint_pos, joint_quat = self.localizer.map_to_joint_pose(
            (float(position[0]), float(position[1]), float(position[2])),
            (float(orientation[0]), float(orientation[1]), float(orientation[2]), float(orientation[3])),
        )
        return _outcome(
            self.control.move_hand(
                hand,
                joint_pos,
                joint_quat,
                speed=speed,
                tolerance=tolerance,
                continuous=continuous,
                settle=settle,
                line_tolerance=line_tolerance,
            )
        )

    def arm_joints(self, hand: str) -> dict[str, float]:
        self._check_hand(hand)
        return self.sensors.joints(arm_joint_names(hand))

    def move_arm_joints(self, hand: str, values: Mapping[str, float], *, duration: float) -> MotionOutcome:
        return _outcome(self.control.move_arm_joints(hand, dict(values), duration=duration))

    def rest_posture(self, hand: str) -> dict[str, float]:
        self._check_hand(hand)
        return rest_posture(hand)

    # -- grippers --------------------------------------------------------------------------
    def gripper(self, hand: str) -> GripperReading:
        self._check_hand(hand)
        sense = self.sensors.grip(hand)
        cfg = self.perception.config
        limits = {"min_opening": cfg.grip_min_opening, "min_touch": cfg.grip_min_touch}
        return GripperReading(
            hand,
            sense.opening,
            sense.command,
            grip_holds(sense, **limits),
            sense.pads,
            grip_empty(sense, **limits),
        )

    def open_gripper(self, hand: str, width: float | None = None) -> GripperReading:
        self.control.open_gripper(hand, width)
        return self.gripper(hand)

    def close_gripper(self, hand: str, force: float) -> GripperReading:
        self.control.close_gripper(hand, force)
        return self.gripper(hand)

    def wrist(self, hand: str) -> WristReading:
        self._check_hand(hand)
        force, torque = self.sensors.wrist_load(hand)
        # the load as the robot's map frame has it (the vertical stays the vertical)
        frame = self.localizer.frame()
        force, torque = frame.turn_to_map(force), frame.turn_to_map(torque)
        return WristReading(
            hand,
            (float(force[0]), float(force[1]), float(force[2])),
            (float(torque[0]), float(torque[1]), float(torque[2])),
            self.sensors.tared(hand),
        )

    def tare_wrist(self, hand: str) -> None:
        self._check_hand(hand)
        self.sensors.tare_wrist(hand)

    # -- head and perception ------------------------------------------------------------------
    def head_position(self) -> tuple[float, float, float]:
        pos, _ = self.perception.camera_pose()
        x, y, z = (float(v) for v in self.localizer.frame().to_map(pos))
        return x, y, z

    def field_of_view(self) -> tuple[float, float]:
        return self.perception.lens.field_of_view()

    def look_at(self, point: Sequence[float]) -> MotionOutcome:
        x, y, z = (float(v) for v in self.localizer.frame().to_joint(np.asarray(point, dtype=float)[:3]))
        return _outcome(self.control.look_at((x, y, z)))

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
        """The door's angle from the camera's depth rays, or from a hand gripping its handle.

        Where it stands comes from the map (the scenario's furniture); only the angle is
        measured. A door never measured is looked for where the map puts its handle, shut,
        half open and open to the stop, until it is seen;
        a door not measured now keeps the last measured angle with ``seen`` False (NaN if it
        was never measured).
        """
        geometry = self._door_map(door)
        angle = self._measure_door(geometry)
        if angle is None and door not in self._doors:
            # where the handle is when the door is shut, half open, open to the stop: up
            # close, a door swung wide lies outside the image that shows the shut handle
            for guess in (0.0, DOOR_MAX_ANGLE / 2.0, DOOR_MAX_ANGLE):
                self.look_at(geometry.handle(guess).tolist())
                angle = self._measure_door(geometry)
                if angle is not None:
                    break
        seen = angle is not None
        if angle is None:
            angle = self._doors[door].angle if door in self._doors else math.nan
        at = angle if math.isfinite(angle) else 0.0
        handle = geometry.handle(at)
        reading = DoorReading(
            door,
            float(angle),
            (float(handle[0]), float(handle[1]), float(handle[2])),
            geometry.hinge,
            geometry.axis_sign,
            seen,
        )
        if seen:
            self._doors[door] = reading
        return reading

    def _door_map(self, door: str) -> DoorGeometry:
        try:
            return door_geometry(self._memory.scenario.world, door)
        except KnowledgeError as exc:
            raise UnknownSimEntity(door, "door", [d.name for d in self._memory.scenario.world.doors]) from exc

    def _measure_door(self, geometry: DoorGeometry) -> float | None:
        """The angle from a hand on the handle (the more precise), else from one camera look."""
        for hand in HANDS:
            if self.gripper(hand).holding:
                angle = angle_from_hand(geometry, np.array(self.hand_pose(hand)[0]))
                if angle is not None:
                    return angle
        if self.world.time < self.perception.faults.blind_until:
            return None
        return self.door_camera.look(geometry).angle

    def perceive_contents(self, container: str) -> ContentsReading:
        working = self._memory.working
        if not working.has_object(container):
            raise UnknownEntity(container, "object instance", [o.name for o in working.objects()])
        belief = working.object(container)
        model = self._memory.prior.object_models.get(belief.class_name)
        if model.shape.kind != "cylinder":
            raise SimError(
                f"{container!r} is a {belief.class_name} ({model.shape.kind}): only round open containers "
                "are looked into"
            )
        radius, half = float(model.shape.size[0]), float(model.shape.size[1])
        centre = np.asarray(belief.pose.position, dtype=float)
        rot = np.zeros(9)
        mujoco.mju_quat2Mat(rot, np.asarray(belief.pose.orientation, dtype=float))
        rot3 = rot.reshape(3, 3)
        self.look_at((centre + rot3 @ np.array([0.0, 0.0, half])).tolist())
        if self.world.time < self.perception.faults.blind_until:  # the blinded camera sees nothing
            return ContentsReading(container, 0, 0.0)
        look = self.contents_camera.look_into(centre, rot3, radius, half)
        spilled = self.contents_camera.look_around(centre, radius, half)
        return ContentsReading(container, look.particles, look.view, spilled)

    def perceive_stains(
        self, location: str, centre: Sequence[float], half: Sequence[float], yaw: float
    ) -> StainReading:
        surface = self._memory.scenario.world.location(location).surface
        if surface is None:
            raise UnknownEntity(
                location,
                "location with a surface",
                [loc.name for loc in self._memory.scenario.world.locations if loc.surface is not None],
            )
        height = float(surface.height)
        self.look_at([float(centre[0]), float(centre[1]), height])
        if self.world.time < self.perception.faults.blind_until:  # the blinded camera sees nothing
            return StainReading(location, 0.0, 0.0)
        look = self.stain_camera.look_at(
            (float(centre[0]), float(centre[1])), (float(half[0]), float(half[1])), float(yaw), height
        )
        return StainReading(location, look.view, look.stained_share)

    # -- outside the interface: the judge and the world's other actors -----------------------
    def truth_aliases(self) -> dict[str, str]:
        """For the verdict: memory instance -> the world object it was associated with, where
        the names differ (see :meth:`sim.perception.Perception.truth_aliases`)."""
        return self.perception.truth_aliases()

    def _check_hand(self, hand: str) -> None:
        if hand not in HANDS:
            raise UnknownSimEntity(hand, "robot hand", HANDS)

    def close(self) -> None:
        """Stop the background perception and the localization."""
        self._remove_perception()
        self.localizer.close()


def _outcome(res: Any) -> MotionOutcome:
    return MotionOutcome(
        bool(res.success), str(res.reason), float(res.position_error), float(res.duration), res.failed_at
    )


def open_sim_robot(memory: RobotMemory, *, seed: int = 0, world: KitchenWorld | None = None) -> SimRobot:
    """Build the scenario's world for ``memory`` (or reuse ``world``, reset) and wrap it as a robot."""
    if world is None:
        world = build_world(memory.scenario.world)  # the world is built from the simulator's own geometry
    return SimRobot(world, memory, seed=seed)
