"""Simulated perception through the robot's head camera, feeding working memory.

The camera's recognizer is modelled, not its pixels. The simulator uses its object list
to decide what the camera can see and to draw the recognizer's errors: an object is
detectable only if it lies in the camera's view frustum, within range, and is not
occluded: rays (``mj_multiRay``, one call per look) go from the camera to sample points
on the object, and a point counts as seen only if the first thing the ray hits belongs to
that object. A closed fridge door therefore hides what is inside, and an arm in front of
the camera hides what is behind it.

What the recognizer reports is what a real one reports: a class (now and then a similar
class instead: a cup taken for a mug), a colour where the instance is painted in one, a
6D pose noisy on every axis (position noise growing with distance, orientation noise
about all three axes), the position's covariance and a confidence from the visible share.
It misses visible objects and reports ghosts (a plausible class on a surface in view) at
configurable rates, drawn from a seeded :class:`numpy.random.Generator`. It never reports
*which* object it saw: :class:`Detection` keeps the simulator's name only in
``truth_name``, for tests and benches to score against; what memory receives is a
:class:`~knowledge.working.association.Sighting`, which has no field for a name, and
memory decides identity itself by association (``WorkingMemory.observe``).

Results go into working memory only through its update interface (``observe`` for a
look's sightings, ``not_seen`` for what memory expected in view that was not detected,
``set_agent_pose``, ``set_joint_state``, ``tell`` for door states, ``remove_object`` +
``add_object`` for an object memory has in a hand that the gripper senses empty): nothing
is copied from ground truth.

Grippers are sensed as a real parallel gripper senses itself: the commanded force (closing
or not) and the finger gap. A gripper that closes and whose fingers stop apart holds
something; one that is open, or closed down to touching fingers, holds nothing. The
sensor cannot tell *what* is held, so it only ever corrects memory in one direction: an
object memory has in a hand that holds nothing fell or was put down, and is released in
memory to where it would have landed.

One idea: the recognizer's sensor model, from the world to detections and into memory.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field

import mujoco
import numpy as np
import numpy.typing as npt

from knowledge.errors import UnknownEntity
from knowledge.geometry import FloatArray, Pose
from knowledge.scenario.doors import DoorGeometry, door_geometry
from sim.arm_ik import site_pose
from sim.camera_rays import CameraLens
from sim.door_camera import DoorCamera
from sim.localization import Localizer, MapFrame
from sim.objects import colour_word
from sim.observations import (
    Detection,
    DoorObservation,
    GripperObservation,
    MemorySink,
    PerceptionConfig,
    Seen,
)
from sim.robot import HANDS, ROBOT_NAME, arm_joint_names, finger_joint_names
from sim.sensors import RobotSensors, grip_empty, grip_holds
from sim.world import DOOR_OPEN_THRESHOLD, KitchenWorld

__all__ = ["Perception"]


logger = logging.getLogger(__name__)


@dataclass
class _Faults:
    blind_until: float = -1.0
    miss_next: set[str] = field(default_factory=set)
    miss_all_next: bool = False


class Perception:
    """The head camera's object localizer, self-localization and proprioception."""

    def __init__(
        self,
        world: KitchenWorld,
        config: PerceptionConfig | None = None,
        rng: np.random.Generator | None = None,
        camera: str = "head_camera",
        sensors: RobotSensors | None = None,
        localizer: Localizer | None = None,
        door_camera: DoorCamera | None = None,
        door_map: Mapping[str, DoorGeometry] | None = None,
    ) -> None:
        self.world = world
        #: the body sensors the gripper state is read from (noiseless unless the robot passes its own)
        self.sensors = sensors if sensors is not None else RobotSensors(world, noiseless=True)
        self.config = config or PerceptionConfig()
        self.rng = rng if rng is not None else world.rng
        # self-localization (odometry + laser against the map of the robot's knowledge); its
        # own generator, so that its draws leave the camera's noise sequence as it was
        if localizer is None:
            # a camera without a robot around it (tests, benches): localized where the base's
            # joints stand, so that the map and the joints' frame are one, as at the start
            localizer = Localizer(world, world.world)
            localizer.place(localizer.read_encoders())
        self.localizer = localizer
        m = world.model
        self.lens = CameraLens.of(m, camera)
        self.camera_id = self.lens.camera_id
        self._samples = {
            name: np.array(_sample_offsets(info.geometry.kind, info.geometry.dims))
            for name, info in world.objects.items()
        }
        # the same per class, for judging a belief (memory names are not the world's), and
        # each class's resting half height
        self._class_samples: dict[str, FloatArray] = {}
        self._class_half: dict[str, float] = {}
        self._colour: dict[str, str | None] = {}
        for name, obj in world.objects.items():
            self._colour[name] = colour_word(obj.geometry.rgba)
            if obj.class_name not in self._class_samples:
                self._class_samples[obj.class_name] = self._samples[name]
                self._class_half[obj.class_name] = obj.geometry.rest_half_height()
        self._similar: dict[str, tuple[str, ...]] = {}
        for a, b in self.config.similar:
            self._similar[a] = (*self._similar.get(a, ()), b)
            self._similar[b] = (*self._similar.get(b, ()), a)
        self._ghost_classes = sorted(self._class_samples)
        self.faults = _Faults()
        self.history: list[Detection] = []
        # the judge's record, never read by the robot: memory instance -> the world objects
        # behind the detections memory associated with it, counted
        self.identities: dict[str, dict[str, int]] = {}
        # geom -> index of the object it belongs to (its particles count as the container), else -1
        names = list(world.objects)
        self._geom_object = np.full(m.ngeom, -1, dtype=np.int64)
        for g in range(m.ngeom):
            owner = world.body_owner(int(m.geom_bodyid[g])).removesuffix(":particle")
            if owner in world.objects:
                self._geom_object[g] = names.index(owner)
        self._ray_groups = np.array([1, 1, 0, 0, 0, 0], dtype=np.uint8)  # world + robot; not the mats
        # doors are measured by the depth rays of the door camera against the map's doors
        # (the robot's knowledge); the world it was built from is the map where none is given
        if door_camera is None:
            jumped = getattr(self.rng.bit_generator, "jumped", None)  # a stream of its own again
            door_camera = DoorCamera(
                world,
                np.random.Generator(jumped(2)) if jumped else self.rng.spawn(1)[0],
                frame=self.localizer.frame,
            )
        self.door_camera = door_camera
        if door_map is None:
            door_map = {d.name: door_geometry(world.world, d.name) for d in world.world.doors}
        self._door_map = dict(door_map)
        # per hand: the grasp site (where a released object is let go; the grip itself is the sensors')
        self._grasp_site = {
            hand: int(mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, f"{hand}_grasp")) for hand in HANDS
        }

    @property
    def rng(self) -> np.random.Generator:
        """The generator of the sensor noise (positions, yaw, misses, doors, self-localization)."""
        return self._rng

    @rng.setter
    def rng(self, value: np.random.Generator) -> None:
        # The recognizer's other errors (tilt noise, class confusions, ghosts) draw from a
        # stream of their own, split off without drawing from this one: a seeded run's
        # position noise and misses stay what they were before those errors were modelled,
        # so figures measured before and after compare seed by seed.
        self._rng = value
        jumped = getattr(value.bit_generator, "jumped", None)
        self._errors = np.random.Generator(jumped()) if jumped is not None else value.spawn(1)[0]

    # -- faults -------------------------------------------------------------------------
    def blind(self, seconds: float) -> None:
        """The camera sees nothing for ``seconds`` of simulated time (a fault)."""
        self.faults.blind_until = self.world.time + seconds

    def miss_next(self, name: str | None = None) -> None:
        """The next look misses ``name`` (or everything when None) even if visible (a fault)."""
        if name is None:
            self.faults.miss_all_next = True
        else:
            self.faults.miss_next.add(name)

    # -- geometry -----------------------------------------------------------------------
    def camera_pose(self) -> tuple[FloatArray, FloatArray]:
        """Camera position and rotation matrix (columns: image x, image y, backwards)."""
        d = self.world.data
        return np.array(d.cam_xpos[self.camera_id]), np.array(d.cam_xmat[self.camera_id]).reshape(3, 3)

    def in_view(self, point: Iterable[float]) -> bool:
        """Whether a world point lies in the camera's view frustum and range."""
        pos, rot = self.camera_pose()
        local = rot.T @ (np.asarray(list(point), dtype=float) - pos)
        depth = -local[2]
        if depth <= 0.05 or np.linalg.norm(local) > self.config.max_range:
            return False
        return abs(local[0]) <= self.lens.tan_x * depth and abs(local[1]) <= self.lens.tan_y * depth

    def _in_view_many(self, points: FloatArray) -> npt.NDArray[np.bool_]:
        """Vectorised :meth:`in_view` for an (n, 3) array of world points."""
        pos, rot = self.camera_pose()
        local = (points - pos) @ rot
        depth = -local[:, 2]
        dist = np.linalg.norm(local, axis=1)
        return (
            (depth > 0.05)
            & (dist <= self.config.max_range)
            & (np.abs(local[:, 0]) <= self.lens.tan_x * depth)
            & (np.abs(local[:, 1]) <= self.lens.tan_y * depth)
        )

    def _rays_to(
        self, pos: np.ndarray, points: np.ndarray, owners: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray] | None:
        """One ray batch from the camera at ``pos`` to the ``points`` in its view.

        Returns the kept points' ``owners``, the first geom each ray hits (-1: none), the
        hit distance and the distance to the point; None when no point is in view.
        """
        mask = self._in_view_many(points)
        if not mask.any():
            return None
        points, owners = points[mask], owners[mask]
        vec = points - pos
        dist_to = np.linalg.norm(vec, axis=1)
        vec = vec / dist_to[:, None]
        n = len(points)
        geomid = np.zeros(n, dtype=np.int32)
        dist = np.zeros(n)
        mujoco.mj_multiRay(
            self.world.model,
            self.world.data,
            pos,
            vec.flatten(),
            self._ray_groups,
            1,
            self.lens.body,
            geomid,
            dist,
            None,
            n,
            self.config.max_range,
        )
        return owners, geomid, dist, dist_to

    def visible_shares(self) -> dict[str, float]:
        """For each object, the share of its sample points the camera sees unoccluded (one ray batch)."""
        d = self.world.data
        pos, _ = self.camera_pose()
        names = list(self.world.objects)
        ids = [self.world.objects[n].body_id for n in names]
        centres = np.asarray(d.xpos[ids])
        rots = np.asarray(d.xmat[ids]).reshape(-1, 3, 3)
        points = (
            np.concatenate([centres[i] + self._samples[n] @ rots[i].T for i, n in enumerate(names)])
            if names
            else np.zeros((0, 3))
        )
        owners = np.repeat(np.arange(len(names)), [len(self._samples[n]) for n in names])
        shares = {name: 0.0 for name in names}
        cast = self._rays_to(pos, points, owners)
        if cast is None:
            return shares
        owners, geomid, dist, dist_to = cast
        hit_owner = np.where(geomid >= 0, self._geom_object[np.maximum(geomid, 0)], -1)
        seen = (geomid >= 0) & ((hit_owner == owners) | (dist >= dist_to - 0.005))
        counts = np.bincount(owners[seen], minlength=len(names))
        for i, name in enumerate(names):
            shares[name] = float(counts[i]) / len(self._samples[name])
        return shares

    # -- sensing --------------------------------------------------------------------------
    def look(self) -> list[Detection]:
        """One camera image's detections, with noise, misses, confusions and ghosts."""
        now = self.world.time
        cfg = self.config
        if now < self.faults.blind_until:
            self.faults.miss_next.clear()
            self.faults.miss_all_next = False
            return []
        shares = self.visible_shares()
        cam, _ = self.camera_pose()
        frame = self.localizer.frame()  # the camera sees in the joints' frame; memory is the map's
        out: list[Detection] = []
        d = self.world.data
        rng = self.rng
        for name, share in shares.items():
            if share < cfg.min_visible:
                continue
            if self.faults.miss_all_next or name in self.faults.miss_next:
                continue
            if rng.random() < cfg.false_negative:
                continue
            info = self.world.objects[name]
            true = np.array(d.xpos[info.body_id])
            distance = float(np.linalg.norm(true - cam))
            sigma = cfg.position_sigma * max(distance, 0.3)
            noisy = true + rng.normal(0.0, sigma, 3)
            yaw = float(rng.normal(0.0, cfg.orientation_sigma))
            tilt = self._errors.normal(0.0, cfg.orientation_sigma, 2)
            q = _turned(np.array(d.xquat[info.body_id]), np.array([tilt[0], tilt[1], yaw]))
            confidence = float(np.clip(share * (1.0 - 0.1 * distance / cfg.max_range), 0.05, 1.0))
            class_name, confused = info.class_name, False
            similar = self._similar.get(class_name)
            if similar and cfg.confusion > 0 and self._errors.random() < cfg.confusion:
                # a recognizer scores the wrong class lower than the right one
                class_name, confused = similar[int(self._errors.integers(len(similar)))], True
                confidence *= 0.5
            out.append(
                Detection(
                    class_name,
                    self._colour[name],
                    Pose.make(
                        frame.to_map(noisy),
                        frame.quat_to_map((float(q[0]), float(q[1]), float(q[2]), float(q[3]))),
                    ),
                    np.eye(3) * sigma**2,
                    confidence,
                    now,
                    share,
                    truth_name=name,
                    confused=confused,
                )
            )
        self.faults.miss_next.clear()
        self.faults.miss_all_next = False
        if cfg.false_positive > 0 and self._errors.random() < cfg.false_positive:
            ghost = self._ghost(cam, now, frame)
            if ghost is not None:
                out.append(ghost)
        self.history.extend(out)
        return out

    def _ghost(self, cam: FloatArray, now: float, frame: MapFrame) -> Detection | None:
        """A false positive: some object class, standing on a surface in view where nothing is.

        Spots on the support surfaces of the map (a grid of each) that are in view; never
        one behind a closed door: not even a ghost is seen in there.
        """
        spots: list[tuple[float, float, float]] = []
        for loc in self.world.world.locations:
            surf = loc.surface
            if surf is None:
                continue
            for u in (-0.35, 0.0, 0.35):
                for v in (-0.35, 0.0, 0.35):
                    p = (surf.center[0] + u * surf.size[0], surf.center[1] + v * surf.size[1], surf.height)
                    if self.in_view(p) and not self._shut_in_at(p):
                        spots.append(p)
        if not spots or not self._ghost_classes:
            return None
        rng = self._errors
        x, y, z = spots[int(rng.integers(len(spots)))]
        class_name = self._ghost_classes[int(rng.integers(len(self._ghost_classes)))]
        x, y = x + float(rng.uniform(-0.05, 0.05)), y + float(rng.uniform(-0.05, 0.05))
        centre = np.array([x, y, z + self._class_half[class_name]])
        sigma = self.config.position_sigma * max(float(np.linalg.norm(centre - cam)), 0.3)
        yaw = float(rng.uniform(-math.pi, math.pi))
        # reported on the map as the robot places it, as a real detection is
        pose = Pose.make(
            frame.to_map(centre), frame.quat_to_map((math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)))
        )
        confidence = float(rng.uniform(0.2, 0.5))  # a ghost is a weak match
        return Detection(class_name, None, pose, np.eye(3) * sigma**2, confidence, now, 0.0, None, True)

    def _shut_in_at(self, pos: Iterable[float]) -> bool:
        """Whether ``pos`` lies in a placement region behind a door that is closed."""
        point = tuple(pos)
        for loc in self.world.world.locations:
            if loc.behind is None or loc.name not in self.world.regions or loc.behind not in self.world.doors:
                continue
            if (
                self.world.regions[loc.name].contains(point, margin=0.05)
                and self.world.door_angle(loc.behind) <= DOOR_OPEN_THRESHOLD
            ):
                return True
        return False

    def doors(self) -> list[DoorObservation]:
        """Doors of the map the camera sees now, each with its angle fitted to the depth rays'
        hits (:class:`sim.door_camera.DoorCamera`); a door whose rays hit too little of it is
        not reported. A door swung wide open usually shows the camera only its panel's edge
        region while the robot looks into the fridge; the rays aim over the whole panel at
        every angle it can stand at, so that is enough."""
        if self.world.time < self.faults.blind_until:
            return []
        out = []
        for name, geometry in self._door_map.items():
            angle = self.door_camera.look(geometry).angle
            if angle is not None:
                out.append(DoorObservation(name, float(angle), bool(angle > DOOR_OPEN_THRESHOLD)))
        return out

    def base_pose(self) -> tuple[float, float, float]:
        """Self-localization: the base pose (x, y, yaw) as :class:`sim.localization.Localizer` has it."""
        return self.localizer.pose()

    def joint_state(self) -> dict[str, float]:
        """Proprioception: arm joints, head joints and each gripper's opening [m]."""
        q = self.world.data.qpos
        out = {j: float(q[self.world.joint_qpos_adr(j)]) for j in ("head_pan", "head_tilt")}
        for hand in HANDS:
            for j in arm_joint_names(hand):
                out[j] = float(q[self.world.joint_qpos_adr(j)])
            a, b = finger_joint_names(hand)
            out[f"{hand}_opening"] = float(q[self.world.joint_qpos_adr(a)] + q[self.world.joint_qpos_adr(b)])
        return out

    def grippers(self) -> list[GripperObservation]:
        """Each gripper's sensed state: finger gap, whether it is closing, whether it holds something."""
        d = self.world.data
        frame = self.localizer.frame()  # the grasp point on the robot's map
        out = []
        for hand, site in self._grasp_site.items():
            sense = self.sensors.grip(hand)
            x, y, z = (float(v) for v in d.site_xpos[site])
            limits = {"min_opening": self.config.grip_min_opening, "min_touch": self.config.grip_min_touch}
            mx, my, mz = (float(v) for v in frame.to_map(np.array([x, y, z])))
            out.append(
                GripperObservation(
                    hand,
                    sense.opening,
                    sense.closing,
                    grip_holds(sense, **limits),
                    grip_empty(sense, **limits),
                    (mx, my, mz),
                )
            )
        return out

    def landing_point(
        self, name: str, above: tuple[float, float, float], class_name: str | None = None
    ) -> tuple[float, float, float]:
        """Where object ``name`` (of ``class_name``) let go at ``above`` comes to rest: on the
        highest support surface of the map under that point, else on the floor (the object's
        resting height above it, from its class's shape)."""
        x, y, z = above
        floor = 0.0
        for loc in self.world.world.locations:
            surf = loc.surface
            if surf is None or surf.height > z:
                continue
            if abs(x - surf.center[0]) <= surf.size[0] / 2 and abs(y - surf.center[1]) <= surf.size[1] / 2:
                floor = max(floor, surf.height)
        half = self._class_half.get(class_name) if class_name is not None else None
        if half is None:
            info = self.world.objects.get(name)
            half = info.geometry.rest_half_height() if info is not None else 0.05
        return (x, y, floor + half)

    def _release_from_empty_hands(self, memory: MemorySink, now: float) -> None:
        """Objects memory holds in a hand whose gripper senses empty are released, in memory, to
        where they would have landed, with :attr:`PerceptionConfig.lost_sigma` (a guess the next
        sighting replaces rather than being averaged with). A reading that is neither holding
        nor empty releases nothing."""
        for grip in self.grippers():
            if not grip.empty:
                continue
            for name in memory.attached_to(grip.hand):
                where = self.landing_point(name, grip.position, memory.object(name).class_name)
                memory.let_go(name, where, self.config.lost_sigma**2, now)
                logger.info("%s senses nothing held: %s released in memory near %s", grip.hand, name, where)

    # -- memory ---------------------------------------------------------------------------
    def update_memory(self, memory: MemorySink, time_offset: float = 0.0) -> list[Seen]:
        """One perception cycle into ``memory`` (a :class:`knowledge.working.WorkingMemory`).

        The look's sightings go to ``memory.observe``, which associates them with its
        instances (or makes new, tentative ones); instances memory places in view,
        unoccluded, that no sighting went to get ``not_seen``; the robot's pose, joints
        and the seen doors are updated; objects memory has in a hand whose gripper senses
        nothing held are released. ``time_offset`` maps simulated time onto the memory's
        clock. Returns each detection with the instance memory took it for.
        """
        now = self.world.time + time_offset
        self._release_from_empty_hands(memory, now)  # first: a fallen object seen now is fused where it lies
        # then where the body is: what a hand holds is believed where the hand is, so that
        # the look below finds it there (a belief that followed only the base would take
        # each sighting of an object the arm moved for a new object)
        self._update_body(memory, now)
        detections = self.look()
        names: Sequence[str | None] = ()
        if detections:
            names = memory.observe(
                [det.sighting() for det in detections], now, in_view=self._believed_in_view(memory)
            )
        seen = {n for n in names if n is not None}
        if self.world.time >= self.faults.blind_until:
            index = {n: i for i, n in enumerate(self.world.objects)}
            segmented = {index[d.truth_name] for d in detections if d.truth_name is not None}
            for name in self._expected_in_view(memory, seen, segmented):
                memory.not_seen(name, now)
        for door in self.doors():
            memory.tell("open", (door.name,), door.open, source="perception", time=now)
        kept = [(det, name) for det, name in zip(detections, names, strict=True) if name is not None]
        for det, name in kept:
            if det.truth_name is not None:
                counts = self.identities.setdefault(name, {})
                counts[det.truth_name] = counts.get(det.truth_name, 0) + 1
        return [Seen(det, name) for det, name in kept]

    def hand_pose(self, hand: str) -> tuple[tuple[float, float, float], tuple[float, float, float, float]]:
        """Where the hand's grasp point is on the robot's map: the arm's forward kinematics
        (the grasp site, which the joints place relative to the base) through the base's
        estimated pose."""
        pos, quat = site_pose(self.world, self._grasp_site[hand])
        x, y, z = (float(v) for v in pos)
        w, qx, qy, qz = (float(v) for v in quat)
        return self.localizer.joint_to_map_pose((x, y, z), (w, qx, qy, qz))

    def _update_body(self, memory: MemorySink, now: float) -> None:
        """The robot's base pose, joints and hand poses into memory (held objects follow)."""
        x, y, yaw = self.base_pose()
        try:
            memory.set_agent_pose(ROBOT_NAME, Pose.from_xyz_yaw(x, y, 0.0, yaw), now)
            memory.set_joint_state(ROBOT_NAME, self.joint_state(), now)
            for hand in HANDS:
                pos, quat = self.hand_pose(hand)
                memory.set_hand_pose(ROBOT_NAME, hand, Pose.make(pos, quat), now)
        except UnknownEntity:
            pass

    def truth_aliases(self) -> dict[str, str]:
        """For the judge only: each memory instance -> the world object most of its
        associated detections came from, where the names differ (``cooking_oil_bottle_1``
        -> ``oil``). The robot's side never reads it: its names are its own."""
        out = {}
        for name, counts in self.identities.items():
            truth = max(sorted(counts), key=lambda n: counts[n])
            if truth != name:
                out[name] = truth
        return out

    def _believed_in_view(self, memory: MemorySink) -> list[str]:
        """Instances memory believes inside the image (occluded or not), not held."""
        free = [o for o in memory.objects() if o.attached_to is None]
        if not free:
            return []
        believed = np.array([np.asarray(o.pose.position, dtype=float) for o in free])
        mask = self._in_view_many(self.localizer.frame().to_joint(believed))
        return [o.name for o, m in zip(free, mask, strict=True) if m]

    def _expected_in_view(
        self, memory: MemorySink, seen: set[str], segmented: Iterable[int] = ()
    ) -> list[str]:
        """Instances memory believes are in view and unoccluded, yet no sighting went to.

        Judged as a detection is: rays to the sample points of the instance's class shape
        at its believed pose, and it counts as unoccluded when at least ``min_visible`` of
        them reach it. A single ray to the centre is not enough: the centre can show past
        something that hides most of the object, which would then be "expected but missed"
        in every look and dropped from memory within a second. Instances of a class the
        world has no shape for are judged by their centre.

        A ray *reaches* the believed spot when it hits nothing, or when what it hits lies at
        most 6 cm before the sample point (the surface the object stood on, the object's own
        near side, whatever stands at the spot now) and is not part of an object detected in
        this look: a recognizer knows which pixels each of its detections covers
        (``segmented``: the world objects behind this look's detections, the sensor model's
        own bookkeeping), and those pixels show another object, not the believed one (a cup
        standing in the bowl). Anything hit farther in front hides the spot (a carried
        bottle), and the instance is not judged. Nothing here maps memory's names onto the
        world's.
        """
        pos, _ = self.camera_pose()
        frame = self.localizer.frame()  # memory's beliefs are on the map; the rays in the joints' frame
        names: list[str] = []
        chunks: list[FloatArray] = []
        for obj in memory.objects():
            if obj.name in seen or obj.attached_to is not None:
                continue
            p = frame.to_joint(np.asarray(obj.pose.position, dtype=float))
            if not self.in_view(p):
                continue
            samples = self._class_samples.get(obj.class_name)
            rot = np.zeros(9)
            o = obj.pose.orientation
            turned = frame.quat_to_joint((float(o[0]), float(o[1]), float(o[2]), float(o[3])))
            mujoco.mju_quat2Mat(rot, np.asarray(turned, dtype=float))
            r = rot.reshape(3, 3)
            if samples is None or len(samples) == 0:
                chunks.append(p[None, :])
            else:
                chunks.append(p + samples @ r.T)
            names.append(obj.name)
        if not names:
            return []
        owners = np.repeat(np.arange(len(names)), [len(c) for c in chunks])
        cast = self._rays_to(pos, np.concatenate(chunks), owners)
        if cast is None:
            return []
        kept, geomid, dist, dist_to = cast
        hit_object = np.where(geomid >= 0, self._geom_object[np.maximum(geomid, 0)], -1)
        other = np.isin(hit_object, np.array(sorted(set(segmented)), dtype=np.int64))
        reach = (geomid < 0) | ((dist >= dist_to - 0.06) & ~other)
        counts = np.bincount(kept[reach], minlength=len(names))
        totals = [len(ch) for ch in chunks]
        return [n for i, n in enumerate(names) if counts[i] / totals[i] >= self.config.min_visible]

    def attach(self, memory: MemorySink, time_offset: float = 0.0) -> Callable[[], None]:
        """Run :meth:`update_memory` at ``config.rate`` on simulated time; returns a detacher."""

        def tick(_world: KitchenWorld) -> None:
            self.update_memory(memory, time_offset)

        return self.world.add_ticker(tick, 1.0 / self.config.rate, "perception")


def _turned(quat: FloatArray, rotvec: FloatArray) -> FloatArray:
    """``quat`` turned by the small rotation ``rotvec`` [rad] (axis times angle), unit (w, x, y, z)."""
    angle = float(np.linalg.norm(rotvec))
    if angle < 1e-12:
        return quat / np.linalg.norm(quat)
    axis = rotvec / angle
    dq = np.array([math.cos(angle / 2), *(axis * math.sin(angle / 2))])
    q = np.zeros(4)
    mujoco.mju_mulQuat(q, dq, quat)
    return q / np.linalg.norm(q)


def _sample_offsets(kind: str, dims: tuple[float, ...]) -> list[FloatArray]:
    """Points on and in an object (object frame) that rays aim at."""
    if kind == "box":
        hx, hy, hz = dims
    elif kind == "capsule":
        r, half = dims
        hx, hy, hz = half + r, r, r
    else:
        r, h = dims
        hx, hy, hz = r, r, h
    pts = [np.zeros(3)]
    for sz in (-0.6, 0.6):
        for sx, sy in ((0.7, 0.0), (-0.7, 0.0), (0.0, 0.7), (0.0, -0.7)):
            pts.append(np.array([sx * hx, sy * hy, sz * hz]))
    pts.append(np.array([0.0, 0.0, 0.9 * hz]))
    return pts
