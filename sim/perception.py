"""Simulated perception through the robot's head camera, feeding working memory.

An object is reported only if it lies in the camera's view frustum, within range, and is
not occluded: rays (``mj_multiRay``, one call per look) go from the camera to sample
points on the object, and a point counts as seen only if the first thing the ray hits
belongs to that object. A closed fridge door therefore hides what is inside, and an arm
in front of the camera hides what is behind it. Seen objects get a noisy 6D pose (noise
grows with distance) and a confidence from the visible share; false negatives and false
positives come at configurable rates from a seeded :class:`numpy.random.Generator`.

Results go into working memory only through its update interface
(``localize`` / ``not_seen`` / ``add_object`` for a first sighting, ``set_agent_pose``,
``set_joint_state``, ``tell`` for door states, ``remove_object`` + ``add_object`` for an
object memory has in a hand that the gripper senses empty): nothing is copied from
ground truth.

Grippers are sensed as a real parallel gripper senses itself: the commanded force (closing
or not) and the finger gap. A gripper that closes and whose fingers stop apart holds
something; one that is open, or closed down to touching fingers, holds nothing. The
sensor cannot tell *what* is held, so it only ever corrects memory in one direction: an
object memory has in a hand that holds nothing fell or was put down, and is released in
memory to where it would have landed.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from typing import Any, Protocol

import mujoco
import numpy as np
import numpy.typing as npt

from knowledge.errors import UnknownEntity
from knowledge.geometry import FloatArray, Pose, yaw_quaternion
from sim.errors import SimError
from sim.localization import Localizer
from sim.robot import HANDS, ROBOT_NAME, arm_joint_names, finger_joint_names
from sim.sensors import RobotSensors, grip_holds
from sim.world import DOOR_OPEN_THRESHOLD, KitchenWorld

__all__ = [
    "Detection",
    "DoorObservation",
    "GripperObservation",
    "MemorySink",
    "Perception",
    "PerceptionConfig",
]

logger = logging.getLogger(__name__)


@dataclass(frozen=True)
class PerceptionConfig:
    """Rates and noise of the simulated perception."""

    rate: float = 10.0  #: [Hz] looks per second when attached to memory
    max_range: float = 4.0  #: [m]
    false_negative: float = 0.02  #: chance a visible object is missed in a look
    false_positive: float = 0.0  #: chance per look of a spurious detection
    position_sigma: float = 0.008  #: [m] per metre of distance
    orientation_sigma: float = 0.05  #: [rad] yaw noise
    min_visible: float = 0.25  #: share of sample points that must be seen
    grip_min_opening: float = 0.006  #: [m] a closed gripper whose fingers stop wider apart holds something
    grip_min_touch: float = 1.0  #: [N] and both of whose pads feel at least this
    lost_sigma: float = 0.15  #: [m] position std of an object released from an empty hand (where it landed)

    def __post_init__(self) -> None:
        for name in ("false_negative", "false_positive", "min_visible"):
            v = getattr(self, name)
            if not 0.0 <= v <= 1.0:
                raise SimError(f"perception {name} must be in [0, 1], got {v}")
        if self.rate <= 0 or self.max_range <= 0:
            raise SimError(
                f"perception rate and max_range must be positive, got {self.rate}, {self.max_range}"
            )


@dataclass(frozen=True)
class Detection:
    """One object localization as perception reports it."""

    name: str
    class_name: str
    pose: Pose
    confidence: float
    time: float
    visible_share: float
    spurious: bool = False  #: a false positive (kept for tests and logs; memory is not told)


@dataclass(frozen=True)
class DoorObservation:
    """A door seen by the camera, with its measured hinge angle."""

    name: str
    angle: float
    open: bool


@dataclass(frozen=True)
class GripperObservation:
    """A gripper as its own sensors report it (finger gap and command, no identity of what is held)."""

    hand: str
    opening: float  #: [m] measured gap between the fingers (slightly negative when they press together)
    closing: bool  #: the gripper is commanded to close (force mode)
    holding: bool  #: closing, and the fingers stopped apart: something is between them
    position: tuple[float, float, float]  #: the hand's grasp point, by forward kinematics [m]


class MemorySink(Protocol):
    """The part of :class:`knowledge.working.WorkingMemory` perception writes to."""

    def localize(self, name: str, pose: Pose, confidence: float, time: float) -> Any: ...

    def not_seen(self, name: str, time: float) -> Any: ...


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
    ) -> None:
        self.world = world
        #: the body sensors the gripper state is read from (noiseless unless the robot passes its own)
        self.sensors = sensors if sensors is not None else RobotSensors(world, noiseless=True)
        self.config = config or PerceptionConfig()
        self.rng = rng if rng is not None else world.rng
        # self-localization (odometry + laser against the map of the robot's knowledge); its
        # own generator, so that its draws leave the camera's noise sequence as it was
        self.localizer = localizer if localizer is not None else Localizer(world, world.world)
        m = world.model
        self.camera_id = int(mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_CAMERA, camera))
        if self.camera_id < 0:
            raise SimError(f"no camera named {camera!r} in the model")
        self._head_body = int(m.cam_bodyid[self.camera_id])
        fovy = math.radians(float(m.cam_fovy[self.camera_id]))
        self._tan_y = math.tan(fovy / 2)
        self._tan_x = self._tan_y * 4.0 / 3.0  # the 640x480 image the camera renders
        self._samples = {
            name: np.array(_sample_offsets(info.geometry.kind, info.geometry.dims))
            for name, info in world.objects.items()
        }
        self.faults = _Faults()
        self.history: list[Detection] = []
        # geom -> index of the object it belongs to (its particles count as the container), else -1
        names = list(world.objects)
        self._geom_object = np.full(m.ngeom, -1, dtype=np.int64)
        for g in range(m.ngeom):
            owner = world.body_owner(int(m.geom_bodyid[g])).removesuffix(":particle")
            if owner in world.objects:
                self._geom_object[g] = names.index(owner)
        self._ray_groups = np.array([1, 1, 0, 0, 0, 0], dtype=np.uint8)  # world + robot; not the mats
        # geom -> index of the door it is part of, else -1; sample points over each door geom
        self._geom_door = np.full(m.ngeom, -1, dtype=np.int64)
        self._door_samples: list[tuple[int, FloatArray]] = []
        owner_list: list[int] = []
        for i, info in enumerate(world.doors.values()):
            for g in info.geom_ids:
                self._geom_door[g] = i
                offsets = _geom_surface_grid(int(m.geom_type[g]), np.asarray(m.geom_size[g], dtype=float))
                self._door_samples.append((g, offsets))
                owner_list += [i] * len(offsets)
        self._door_sample_owner = np.array(owner_list, dtype=np.int64)
        # per hand: the grasp site (where a released object is let go; the grip itself is the sensors')
        self._grasp_site = {
            hand: int(mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, f"{hand}_grasp")) for hand in HANDS
        }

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
        return abs(local[0]) <= self._tan_x * depth and abs(local[1]) <= self._tan_y * depth

    def _in_view_many(self, points: FloatArray) -> npt.NDArray[np.bool_]:
        """Vectorised :meth:`in_view` for an (n, 3) array of world points."""
        pos, rot = self.camera_pose()
        local = (points - pos) @ rot
        depth = -local[:, 2]
        dist = np.linalg.norm(local, axis=1)
        return (
            (depth > 0.05)
            & (dist <= self.config.max_range)
            & (np.abs(local[:, 0]) <= self._tan_x * depth)
            & (np.abs(local[:, 1]) <= self._tan_y * depth)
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
            self._head_body,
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
        """One camera image's detections, with noise, misses and spurious reports."""
        now = self.world.time
        cfg = self.config
        if now < self.faults.blind_until:
            self.faults.miss_next.clear()
            self.faults.miss_all_next = False
            return []
        shares = self.visible_shares()
        cam, _ = self.camera_pose()
        out: list[Detection] = []
        d = self.world.data
        for name, share in shares.items():
            if share < cfg.min_visible:
                continue
            if self.faults.miss_all_next or name in self.faults.miss_next:
                continue
            if self.rng.random() < cfg.false_negative:
                continue
            info = self.world.objects[name]
            true = np.array(d.xpos[info.body_id])
            distance = float(np.linalg.norm(true - cam))
            noisy = true + self.rng.normal(0.0, cfg.position_sigma * max(distance, 0.3), 3)
            quat = np.array(d.xquat[info.body_id])
            yaw_noise = yaw_quaternion(float(self.rng.normal(0.0, cfg.orientation_sigma)))
            q = np.zeros(4)
            mujoco.mju_mulQuat(q, yaw_noise, quat)
            confidence = float(np.clip(share * (1.0 - 0.1 * distance / cfg.max_range), 0.05, 1.0))
            out.append(
                Detection(
                    name, info.class_name, Pose.make(noisy, q / np.linalg.norm(q)), confidence, now, share
                )
            )
        self.faults.miss_next.clear()
        self.faults.miss_all_next = False
        if cfg.false_positive > 0 and self.rng.random() < cfg.false_positive:
            ghost = self._ghost(shares, now)
            if ghost is not None:
                out.append(ghost)
        self.history.extend(out)
        return out

    def _ghost(self, shares: dict[str, float], now: float) -> Detection | None:
        """A false positive: an object that is not in view, reported at a random point in view.

        Objects shut in behind a closed door are never used: not even a ghost comes from there.
        """
        hidden = [n for n, s in shares.items() if s == 0.0 and not self._shut_in(n)]
        if not hidden:
            return None
        name = hidden[int(self.rng.integers(len(hidden)))]
        cam, rot = self.camera_pose()
        depth = float(self.rng.uniform(0.8, 2.5))
        lx, ly = (float(v) for v in self.rng.uniform(-0.6, 0.6, 2))
        p = cam + rot @ np.array([lx * self._tan_x * depth, ly * self._tan_y * depth, -depth])
        return Detection(name, self.world.objects[name].class_name, Pose.make(p), 0.3, now, 0.0, True)

    def _shut_in(self, name: str) -> bool:
        """Whether object ``name`` lies in a placement region behind a door that is closed."""
        pos = self.world.object_position(name)
        for loc in self.world.world.locations:
            if loc.behind is None or loc.name not in self.world.regions or loc.behind not in self.world.doors:
                continue
            if (
                self.world.regions[loc.name].contains(pos)
                and self.world.door_angle(loc.behind) <= DOOR_OPEN_THRESHOLD
            ):
                return True
        return False

    def doors(self) -> list[DoorObservation]:
        """Doors of which the camera sees any part (panel or handle), with the measured hinge angle.

        Rays (one batch for all doors) aim at points spread over each door's geoms, not only
        at the handle: a door swung wide open usually shows the camera only its panel's edge
        region while the robot looks into the fridge. A door counts as seen when the first
        thing one of its rays hits is part of that door.
        """
        if self.world.time < self.faults.blind_until or not self._door_samples:
            return []
        d = self.world.data
        pos, _ = self.camera_pose()
        points = np.concatenate(
            [
                np.asarray(d.geom_xpos[g]) + offsets @ np.asarray(d.geom_xmat[g]).reshape(3, 3).T
                for g, offsets in self._door_samples
            ]
        )
        cast = self._rays_to(pos, points, self._door_sample_owner)
        if cast is None:
            return []
        owners, geomid, _dist, _dist_to = cast
        hit_door = np.where(geomid >= 0, self._geom_door[np.maximum(geomid, 0)], -1)
        seen = set(owners[hit_door == owners].tolist())
        out = []
        for i, (name, info) in enumerate(self.world.doors.items()):
            if i in seen:
                angle = float(d.qpos[info.qpos_adr]) + float(self.rng.normal(0.0, 0.02))
                out.append(DoorObservation(name, angle, angle > DOOR_OPEN_THRESHOLD))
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
        out = []
        for hand, site in self._grasp_site.items():
            sense = self.sensors.grip(hand)
            x, y, z = (float(v) for v in d.site_xpos[site])
            holding = grip_holds(
                sense, min_opening=self.config.grip_min_opening, min_touch=self.config.grip_min_touch
            )
            out.append(GripperObservation(hand, sense.opening, sense.closing, holding, (x, y, z)))
        return out

    def landing_point(self, name: str, above: tuple[float, float, float]) -> tuple[float, float, float]:
        """Where object ``name`` let go at ``above`` comes to rest: on the highest support surface
        of the map under that point, else on the floor (the object's resting height above it)."""
        x, y, z = above
        floor = 0.0
        for loc in self.world.world.locations:
            surf = loc.surface
            if surf is None or surf.height > z:
                continue
            if abs(x - surf.center[0]) <= surf.size[0] / 2 and abs(y - surf.center[1]) <= surf.size[1] / 2:
                floor = max(floor, surf.height)
        info = self.world.objects.get(name)
        half = info.geometry.rest_half_height() if info is not None else 0.05
        return (x, y, floor + half)

    def _release_from_empty_hands(self, memory: Any, now: float) -> None:
        """Objects memory holds in a hand whose gripper holds nothing are released, in memory, to
        where they would have landed, with :attr:`PerceptionConfig.lost_sigma` (a guess the next
        sighting replaces rather than being averaged with)."""
        if not hasattr(memory, "attached_to"):
            return
        for grip in self.grippers():
            if grip.holding:
                continue
            for name in memory.attached_to(grip.hand):
                obj = memory.object(name)
                where = self.landing_point(name, grip.position)
                memory.remove_object(name)
                memory.add_object(
                    name,
                    obj.class_name,
                    Pose.make(where, tuple(float(v) for v in obj.pose.orientation)),
                    np.eye(3) * self.config.lost_sigma**2,
                    existence=obj.existence,
                    priority=obj.priority,
                    time=now,
                    last_seen=obj.last_seen,
                )
                logger.info("%s senses nothing held: %s released in memory near %s", grip.hand, name, where)

    # -- memory ---------------------------------------------------------------------------
    def update_memory(self, memory: Any, time_offset: float = 0.0) -> list[Detection]:
        """One perception cycle into ``memory`` (a :class:`knowledge.working.WorkingMemory`).

        Detections are fused with ``localize`` (``add_object`` for an object seen for the
        first time); objects the memory places in view, unoccluded, that were not
        detected get ``not_seen``; the robot's pose, joints and the seen doors are updated;
        objects memory has in a hand whose gripper senses nothing held are released.
        ``time_offset`` maps simulated time onto the memory's clock.
        """
        now = self.world.time + time_offset
        self._release_from_empty_hands(memory, now)  # first: a fallen object seen now is fused where it lies
        detections = self.look()
        seen = set()
        for det in detections:
            if det.spurious and not _has(memory, det.name):
                continue
            seen.add(det.name)
            if _has(memory, det.name):
                memory.localize(det.name, det.pose, det.confidence, now)
            else:
                sigma = self.config.position_sigma * 2
                memory.add_object(
                    det.name,
                    det.class_name,
                    det.pose,
                    np.eye(3) * sigma**2,
                    existence=0.6,
                    time=now,
                    last_seen=now,
                )
        if self.world.time >= self.faults.blind_until:
            for name in self._expected_in_view(memory, seen):
                memory.not_seen(name, now)
        if hasattr(memory, "set_agent_pose"):
            x, y, yaw = self.base_pose()
            try:
                memory.set_agent_pose(ROBOT_NAME, Pose.from_xyz_yaw(x, y, 0.0, yaw), now)
                memory.set_joint_state(ROBOT_NAME, self.joint_state(), now)
            except UnknownEntity:
                pass
        if hasattr(memory, "tell"):
            for door in self.doors():
                memory.tell("open", (door.name,), door.open, source="perception", time=now)
        return detections

    def _expected_in_view(self, memory: Any, seen: set[str]) -> list[str]:
        """Objects memory believes are in view and unoccluded, yet were not detected.

        Judged as a detection is: rays to the sample points of the object's shape at its
        believed pose, and it counts as unoccluded when at least ``min_visible`` of them
        reach it (nothing else in front). A single ray to the centre was not enough: the
        bowl's centre showed past a carried bottle that hid most of the bowl, so the bowl
        was "expected but missed" ten times a second and dropped from memory in half a
        second. Objects that are not in the world (hypotheses) are judged by their centre.
        """
        if not hasattr(memory, "objects"):
            return []
        pos, _ = self.camera_pose()
        names: list[str] = []
        chunks: list[FloatArray] = []
        for obj in memory.objects():
            if obj.name in seen or getattr(obj, "attached_to", None) is not None:
                continue
            p = np.asarray(obj.pose.position, dtype=float)
            if not self.in_view(p):
                continue
            samples = self._samples.get(obj.name)
            if samples is None or len(samples) == 0:
                chunks.append(p[None, :])
            else:
                rot = np.zeros(9)
                mujoco.mju_quat2Mat(rot, np.asarray(obj.pose.orientation, dtype=float))
                chunks.append(p + samples @ rot.reshape(3, 3).T)
            names.append(obj.name)
        if not names:
            return []
        owners = np.repeat(np.arange(len(names)), [len(c) for c in chunks])
        cast = self._rays_to(pos, np.concatenate(chunks), owners)
        if cast is None:
            return []
        kept, geomid, dist, dist_to = cast
        world_index = {n: i for i, n in enumerate(self.world.objects)}
        own = np.array([world_index.get(n, -2) for n in names])[kept]
        hit_owner = np.where(geomid >= 0, self._geom_object[np.maximum(geomid, 0)], -1)
        # a ray reaches the believed spot when it hits nothing, the object itself, or
        # furniture within 6 cm of the spot (belief noise); another object there blocks it
        reach = (geomid < 0) | (hit_owner == own) | ((hit_owner < 0) & (dist >= dist_to - 0.06))
        counts = np.bincount(kept[reach], minlength=len(names))
        totals = [len(c) for c in chunks]
        return [n for i, n in enumerate(names) if counts[i] / totals[i] >= self.config.min_visible]

    def attach(self, memory: Any, time_offset: float = 0.0) -> Callable[[], None]:
        """Run :meth:`update_memory` at ``config.rate`` on simulated time; returns a detacher."""

        def tick(_world: KitchenWorld) -> None:
            self.update_memory(memory, time_offset)

        return self.world.add_ticker(tick, 1.0 / self.config.rate, "perception")


def _has(memory: Any, name: str) -> bool:
    if hasattr(memory, "has_object"):
        return bool(memory.has_object(name))
    try:
        memory.object(name)
        return True
    except UnknownEntity:
        return False


def _geom_surface_grid(geom_type: int, size: FloatArray) -> FloatArray:
    """Points (geom frame) spread over a geom, for rays that look for any visible part of it.

    A box gets a 4 x 5 grid over its two largest extents (in its middle plane: a ray aimed
    there meets the box's face first when nothing is in front); other geoms their centre.
    """
    if geom_type != int(mujoco.mjtGeom.mjGEOM_BOX):
        return np.zeros((1, 3))
    a, b = (int(i) for i in np.argsort(size)[::-1][:2])
    if size[b] < 0.03:  # a bar or a handle: points along its length
        fractions = [(u, 0.0) for u in (-0.8, -0.4, 0.0, 0.4, 0.8)]
    else:
        fractions = [(u, v) for u in (-0.85, -0.3, 0.3, 0.85) for v in (-0.85, -0.42, 0.0, 0.42, 0.85)]
    pts = np.zeros((len(fractions), 3))
    for k, (u, v) in enumerate(fractions):
        pts[k, a] = u * size[a]
        pts[k, b] = v * size[b]
    return pts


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
