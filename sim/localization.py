"""Where the robot is: odometry from the base's encoders, fixed by a laser scan matched against the map.

The robot's self-localization, as the seed's robot does it (odometry fused with laser
scans): the base's joint encoders are read from MuJoCo sensors declared on the model
(``jointpos`` on ``base_x``, ``base_y``, ``base_yaw``, read from ``mjData.sensordata``);
their increments, in the base frame, are corrupted the way a wheeled base's odometry is
(:class:`sim.pose_filter.OdometryNoise`: a calibration error drawn once per run, plus
noise per metre driven and radian turned) and drive the prediction of an EKF
(:class:`sim.pose_filter.PoseEKF`). A 360 degree planar laser scanner on the base (the
merged scan of two corner scanners, 0.2 m above the floor; one ``mj_multiRay`` call,
the robot's own geoms left out) gives ranges with Gaussian noise, dropouts and a
maximum range; :func:`sim.scan_match.match_scan` fits them to the robot's floor map and
the fix updates the filter.

The floor map comes from the robot's knowledge, never from the simulated model: the
scenario's furniture (position, yaw, size, class, movable) and doors, cut at the
scanner's height (:func:`floor_map`). Nothing here reads a true pose: the only
simulator state it reads is ``sensordata`` and ray results.

Frames: the *map frame* is the frame of the robot's knowledge (the world frame of the
scenario); the *joint frame* is the one the base's servo acts in (its joints' zero).
They coincide at the start; the estimate is the robot's belief of its pose in the map
frame, and :meth:`Localizer.to_joint_frame` turns a target in the map frame into the
servo's frame through the estimate, so that the base goes where the robot believes the
target is.
"""

from __future__ import annotations

import logging
import math
import time as _time
from collections.abc import Callable
from dataclasses import dataclass, field

import mujoco
import numpy as np

from knowledge.geometry import FloatArray
from knowledge.scenario.model import WorldSpec
from sim.errors import SimError
from sim.pose_filter import OdometryNoise, PoseEKF, compose, relative
from sim.robot import BASE_ENCODERS, ROBOT_GEOM_GROUP, ROBOT_NAME
from sim.scan_match import FloorMap, MapBox, MapDoor, MatchConfig, ScanMatch, match_scan
from sim.world import KitchenWorld

__all__ = ["LASER_HEIGHT", "LocalizationConfig", "Localizer", "MapFrame", "floor_map"]

logger = logging.getLogger(__name__)

LASER_HEIGHT = 0.2  #: [m] above the floor: under table tops and chair seats, over what lies on the floor
# How the furniture of each kind stands on the floor at the scanner's height: the robot's
# map knows a table by its four legs, a chair by its four legs and a cabinet by its
# footprint with its door shut in front (sim/world.py builds the furniture to the same
# description; tests/sim/test_localization.py checks that the laser sees what the map says).
# A door that stands open is what the map lacks: the scan matcher tells from the beams
# that see past the shut panel, and leaves out the floor it sweeps (sim.scan_match). (Leaving
# the door out of the map instead cost the fridge's landmark its best surface: 21 matched
# beams there, and fixes 2 cm off.)
TABLE_LEG = (0.025, 0.06)  #: half width, inset of the centre from the footprint's edge [m]
CHAIR_LEG = (0.02, 0.03)
DOOR_PANEL = (0.02, 0.022)  #: half thickness, centre in front of the footprint [m]
DOOR_SWEEP_MARGIN = 0.05  #: [m] beyond the door's width, the floor it sweeps


@dataclass(frozen=True)
class MapFrame:
    """Where the joints' frame lies on the robot's map, by the base's estimate, at one moment.

    The arm's and head's forward kinematics, and the rays a camera casts, work in the frame
    of the base's joints; the robot's knowledge (the map, memory's beliefs, the skills'
    targets) is in the map's. The base believes it stands at ``estimate`` while its joints
    read ``joints`` (both x [m], y [m], yaw [rad]); a point ``p`` of the joints' frame lies
    on the map at ``R(d) (p - J) + E`` with ``d`` the difference of the yaws. Heights are
    the same in both.
    """

    estimate: tuple[float, float, float]
    joints: tuple[float, float, float]

    @property
    def turn(self) -> float:
        """[rad] how far the map frame is turned from the joints' frame."""
        d = self.estimate[2] - self.joints[2]
        return math.atan2(math.sin(d), math.cos(d))

    def _move(
        self, points: FloatArray, src: tuple[float, ...], dst: tuple[float, ...], turn: float
    ) -> FloatArray:
        p = np.array(points, dtype=float)
        c, s_ = math.cos(turn), math.sin(turn)
        x, y = p[..., 0] - src[0], p[..., 1] - src[1]
        p[..., 0] = c * x - s_ * y + dst[0]
        p[..., 1] = s_ * x + c * y + dst[1]
        return p

    def to_map(self, points: FloatArray) -> FloatArray:
        """Points (..., 3) of the joints' frame on the map."""
        return self._move(points, self.joints, self.estimate, self.turn)

    def to_joint(self, points: FloatArray) -> FloatArray:
        """Points (..., 3) of the map in the joints' frame."""
        return self._move(points, self.estimate, self.joints, -self.turn)

    def turn_to_map(self, vectors: FloatArray) -> FloatArray:
        """Directions (..., 3) of the joints' frame as the map sees them (turned, not moved)."""
        zero = (0.0, 0.0, 0.0)
        return self._move(vectors, zero, zero, self.turn)

    def quat_to_map(self, quat: tuple[float, float, float, float]) -> tuple[float, float, float, float]:
        """An orientation (w, x, y, z) of the joints' frame on the map."""
        return _yawed(quat, self.turn)

    def quat_to_joint(self, quat: tuple[float, float, float, float]) -> tuple[float, float, float, float]:
        """An orientation (w, x, y, z) of the map in the joints' frame."""
        return _yawed(quat, -self.turn)


@dataclass(frozen=True)
class LocalizationConfig:
    """The scanner, the odometry's errors and the filter's rates.

    ``beams``: beams per scan over 360 degrees. ``max_range`` [m]. ``range_sigma`` [m]:
    Gaussian range noise. ``dropout``: share of beams that return nothing. ``scan_period``
    [s] between scans, ``odometry_period`` [s] between encoder readings. ``initial_sigma``
    (x, y [m], yaw [rad]): how well the robot knows its starting pose.
    """

    beams: int = 180
    max_range: float = 8.0
    range_sigma: float = 0.01
    dropout: float = 0.02
    scan_period: float = 0.25
    odometry_period: float = 0.05
    initial_sigma: tuple[float, float, float] = (0.01, 0.01, 0.01)
    gate_chi2: float = 25.0  #: a fix farther than this (Mahalanobis², 3 dof) from the prediction is refused
    doubt_after: int = 4  #: scans in a row without a fix after which the filter doubts its pose
    doubt_factor: float = 2.0  #: ... and multiplies its covariance by this, per scan
    # ... up to these sds (x, y [m], yaw [rad]): no wider, for a local match cannot find a pose
    # farther off, and wider gates let in false matches (with 0.3 m, a scan at the open fridge
    # jumped the estimate 34 cm and 12 degrees, where nothing matched again)
    doubt_cap: tuple[float, float, float] = (0.06, 0.06, 0.04)
    # a fix less sure than this (sd of position [m], of yaw [rad]) is no fix: the scan saw too
    # little of the map (odometry alone drifts 2 % of the way meanwhile)
    max_fix_sigma: tuple[float, float] = (0.03, 0.03)
    odometry: OdometryNoise = field(default_factory=OdometryNoise)
    match: MatchConfig = field(default_factory=MatchConfig)
    laser: bool = True  #: False: odometry alone (for comparison)

    def __post_init__(self) -> None:
        if self.beams < 8 or self.max_range <= 0 or self.range_sigma < 0:
            raise SimError(
                f"laser: beams must be >= 8, max_range > 0 and range_sigma >= 0; got "
                f"{self.beams}, {self.max_range}, {self.range_sigma}"
            )
        if not 0.0 <= self.dropout < 1.0:
            raise SimError(f"laser dropout must be in [0, 1), got {self.dropout}")
        if self.scan_period <= 0 or self.odometry_period <= 0:
            raise SimError(
                f"scan_period and odometry_period must be positive, got "
                f"{self.scan_period}, {self.odometry_period}"
            )


def floor_map(world: WorldSpec, height: float = LASER_HEIGHT) -> FloorMap:
    """The robot's floor map at ``height``: its furniture as the scenario describes it, cut there.

    Tables and chairs are their legs below the top or seat; other furniture is its
    footprint, with the panel of a closed door in front of it. Where a door stands open
    the scan sees what the map lacks, and the matcher leaves those beams out.
    """
    boxes: list[MapBox] = []
    doors: list[MapDoor] = []
    for f in world.furniture:
        w, d, h = f.size
        if height >= h:
            continue
        c, s = math.cos(f.yaw), math.sin(f.yaw)

        def place(
            px: float,
            py: float,
            hx: float,
            hy: float,
            name: str,
            fx: float = f.position[0],
            fy: float = f.position[1],
            fc: float = c,
            fs: float = s,
            fyaw: float = f.yaw,
        ) -> MapBox:
            return MapBox((fx + fc * px - fs * py, fy + fs * px + fc * py), (hx, hy), fyaw, name)

        legs = CHAIR_LEG if f.movable else TABLE_LEG if "table" in f.class_name else None
        if legs is not None:
            half, inset = legs
            for sx in (-1, 1):
                for sy in (-1, 1):
                    boxes.append(
                        place(
                            sx * (w / 2 - inset), sy * (d / 2 - inset), half, half, f"{f.name}_leg_{sx}_{sy}"
                        )
                    )
            continue
        boxes.append(place(0.0, 0.0, w / 2, d / 2, f.name))
        cabinet = len(boxes) - 1
        for door in world.doors:
            if door.of == f.name and door.side == "front":
                thick, ahead = DOOR_PANEL
                boxes.append(place(0.0, -d / 2 - ahead, w / 2, thick, door.name))
                hinge = place((-1.0 if door.hinge == "left" else 1.0) * w / 2, -d / 2, thick, thick, "")
                doors.append(MapDoor(len(boxes) - 1, cabinet, hinge.center, w + DOOR_SWEEP_MARGIN))
    return FloorMap(boxes, tuple(doors))


class Localizer:
    """The base's pose estimate from its encoders and its laser scanner, on the world's tickers.

    Args:
        world: the running world (read through sensors and rays only).
        knowledge: the robot's description of the world (the map and where it starts).
        config: scanner, odometry and filter settings.
        rng: draws the odometry's calibration and noise and the scanner's noise.
    """

    def __init__(
        self,
        world: KitchenWorld,
        knowledge: WorldSpec,
        config: LocalizationConfig | None = None,
        rng: np.random.Generator | None = None,
    ) -> None:
        self.world = world
        self.knowledge = knowledge
        self.config = config or LocalizationConfig()
        self.rng = rng if rng is not None else np.random.default_rng(0)
        self.map = floor_map(knowledge)
        m = world.model
        self._sensor_adr: list[int] = []
        for name in BASE_ENCODERS:
            sid = int(mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SENSOR, name))
            if sid < 0:
                raise SimError(
                    f"the model has no sensor {name!r}; the robot's base encoders are {BASE_ENCODERS}"
                )
            self._sensor_adr.append(int(m.sensor_adr[sid]))
        self._base_body = int(mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, ROBOT_NAME))
        groups = np.ones(6, dtype=np.uint8)
        groups[ROBOT_GEOM_GROUP] = 0  # the scanner does not see the robot's own body and arms
        groups[2:] = 0  # nor the mats drawn on surfaces
        self._groups = groups
        n = self.config.beams
        self.angles = np.linspace(-math.pi, math.pi, n, endpoint=False)
        self._directions = np.zeros((n, 3))
        self.scan_seconds: list[float] = []  #: wall time of each scan + match + update [s]
        self.last_match: ScanMatch | None = None
        self.fixes = 0
        self.refused = 0
        self._remove: list[Callable[[], None]] = []
        self.reset()

    # -- life cycle -------------------------------------------------------------------------
    def reset(self, rng: np.random.Generator | None = None) -> None:
        """Start again where the robot's knowledge says it stands, with a fresh calibration error.

        Registers the tickers on the world (again, after :meth:`KitchenWorld.reset` cleared
        them). ``rng``: a new generator (a seeded run draws the same odometry errors each time).
        """
        if rng is not None:
            self.rng = rng
        for remove in self._remove:
            remove()
        odo = self.config.odometry
        self._scale = 1.0 + self.rng.normal(0.0, [odo.scale_sigma, odo.scale_sigma, odo.yaw_scale_sigma])
        self._curvature = float(self.rng.normal(0.0, odo.curvature_sigma))
        robot = next(a for a in self.knowledge.agents if a.kind == "robot")
        start = np.array(self.knowledge.agent_pose(robot.name), dtype=float)
        self.filter = PoseEKF(start, np.diag(np.square(self.config.initial_sigma)))
        self._misses = 0
        self.odometry = start.copy()  #: the odometry's own pose, never corrected (for comparison)
        self._encoders = self.read_encoders()
        self._encoders_time = self.world.time
        self._remove = [
            self.world.add_ticker(lambda _w: self.integrate(), self.config.odometry_period, "odometry"),
        ]
        if self.config.laser:
            self._remove.append(
                self.world.add_ticker(lambda _w: self.correct(), self.config.scan_period, "laser")
            )

    def place(self, pose: FloatArray) -> None:
        """The robot is told where it stands now (x, y, yaw): the estimate starts there, as
        sure as at the start."""
        self.integrate()
        self.filter = PoseEKF(
            np.asarray(pose, dtype=float).copy(), np.diag(np.square(self.config.initial_sigma))
        )
        self.odometry = np.asarray(pose, dtype=float).copy()

    def close(self) -> None:
        """Stop reading the sensors."""
        for remove in self._remove:
            remove()
        self._remove = []

    # -- sensors ----------------------------------------------------------------------------
    def read_encoders(self) -> FloatArray:
        """The base's joint encoders (x [m], y [m], yaw [rad]) from ``sensordata``."""
        data = self.world.data.sensordata
        return np.array([float(data[a]) for a in self._sensor_adr])

    def scan(self) -> FloatArray:
        """One laser scan: a range per beam of :attr:`angles` [m], ``inf`` where nothing returned."""
        # the scanner rides on the base: its beams turn with the base's yaw joint, and leave
        # from where the base is, both of which the ray caster takes from the body's frame
        d = self.world.data
        origin = np.array(d.xpos[self._base_body]) + np.array([0.0, 0.0, LASER_HEIGHT])
        rot = np.array(d.xmat[self._base_body]).reshape(3, 3)
        local = np.column_stack([np.cos(self.angles), np.sin(self.angles), np.zeros(len(self.angles))])
        self._directions[:] = local @ rot.T
        n = len(self.angles)
        geomid = np.zeros(n, dtype=np.int32)
        dist = np.zeros(n)
        mujoco.mj_multiRay(
            self.world.model,
            d,
            origin,
            self._directions.reshape(-1),
            self._groups,
            1,
            self._base_body,
            geomid,
            dist,
            None,
            n,
            self.config.max_range,
        )
        cfg = self.config
        ranges = np.where(geomid >= 0, dist + self.rng.normal(0.0, cfg.range_sigma, n), np.inf)
        ranges[self.rng.random(n) < cfg.dropout] = np.inf
        ranges[ranges >= cfg.max_range] = np.inf
        return ranges

    # -- the filter -------------------------------------------------------------------------
    def integrate(self) -> None:
        """Read the encoders and predict the filter by the (corrupted) increment since the last reading."""
        enc = self.read_encoders()
        now = self.world.time
        dt = now - self._encoders_time
        if dt <= 0.0 and np.array_equal(enc, self._encoders):
            return
        true_delta = relative(self._encoders, enc)  # the base's motion in its own frame
        odo = self.config.odometry
        dist = math.hypot(float(true_delta[0]), float(true_delta[1]))
        turn = abs(float(true_delta[2]))
        noise = self.rng.normal(0.0, 1.0, 3) * np.sqrt(
            [
                odo.translation_sigma**2 * dist,
                odo.translation_sigma**2 * dist,
                odo.rotation_sigma**2 * turn + odo.drive_yaw_sigma**2 * dist,
            ]
        )
        measured = true_delta * self._scale + noise
        measured[2] += self._curvature * dist
        self.filter.predict(measured, odo.covariance(measured, dt))
        self.odometry = compose(self.odometry, measured)
        self._encoders, self._encoders_time = enc, now

    def correct(self) -> ScanMatch | None:
        """Scan, match against the map near the prediction and update the filter; returns the fix used."""
        start = _time.perf_counter()
        self.integrate()
        ranges = self.scan()
        fix = match_scan(
            self.map,
            self.filter.mean,
            self.angles,
            ranges,
            self.config.max_range,
            self.config.match,
            self.filter.covariance,
        )
        used = None
        if (
            fix is not None
            and _sure_enough(fix.covariance, self.config.max_fix_sigma)
            and self.filter.mahalanobis2(fix.pose, fix.covariance) <= self.config.gate_chi2
        ):
            self.filter.update(fix.pose, fix.covariance)
            self.fixes += 1
            self._misses = 0
            used = fix
        else:
            self.refused += 1
            self._misses += 1
            logger.debug("scan gave no fix near the prediction %s", self.filter.mean)
            if self._misses >= self.config.doubt_after:
                # Scans that keep disagreeing with a confident prediction mean the prediction
                # is wrong, not every scan: the filter doubts itself, which widens the
                # matcher's gates and the fix's acceptance until the map is found again.
                cov = self.filter.covariance * self.config.doubt_factor
                cap = np.square(self.config.doubt_cap)
                scale = np.sqrt(np.minimum(np.diag(cov), cap) / np.diag(cov))
                self.filter.covariance = cov * np.outer(scale, scale)
        self.last_match = used
        self.scan_seconds.append(_time.perf_counter() - start)
        return used

    # -- readings -----------------------------------------------------------------------------
    def pose(self) -> tuple[float, float, float]:
        """The estimated base pose (x [m], y [m], yaw [rad]) in the map frame, up to now."""
        self.integrate()
        x, y, yaw = (float(v) for v in self.filter.mean)
        return x, y, yaw

    def covariance(self) -> FloatArray:
        """The estimate's 3x3 covariance (x, y [m], yaw [rad])."""
        self.integrate()
        return self.filter.covariance.copy()

    def frame(self) -> MapFrame:
        """Where the joints' frame lies on the map now, by the estimate."""
        self.integrate()
        e, j = self.filter.mean, self._encoders
        return MapFrame((float(e[0]), float(e[1]), float(e[2])), (float(j[0]), float(j[1]), float(j[2])))

    def joint_to_map_pose(
        self, position: tuple[float, float, float], quat: tuple[float, float, float, float]
    ) -> tuple[tuple[float, float, float], tuple[float, float, float, float]]:
        """A pose (position, unit quaternion w x y z) of the joints' frame on the robot's map."""
        f = self.frame()
        x, y, z = (float(v) for v in f.to_map(np.asarray(position, dtype=float)))
        return (x, y, z), f.quat_to_map(quat)

    def map_to_joint_pose(
        self, position: tuple[float, float, float], quat: tuple[float, float, float, float]
    ) -> tuple[tuple[float, float, float], tuple[float, float, float, float]]:
        """The inverse of :meth:`joint_to_map_pose`: where the joints must put a pose the map gives."""
        f = self.frame()
        x, y, z = (float(v) for v in f.to_joint(np.asarray(position, dtype=float)))
        return (x, y, z), f.quat_to_joint(quat)

    def to_joint_frame(self, target: tuple[float, float, float]) -> tuple[float, float, float]:
        """A base target in the map frame as the servo's joint values, through the estimate.

        The robot believes it stands at ``E`` while its encoders read ``J``; the target
        ``T`` lies ``E⁻¹ ⊕ T`` from it in its own frame, which the joints reach at
        ``J ⊕ (E⁻¹ ⊕ T)``.
        """
        self.integrate()
        joints = compose(self._encoders, relative(self.filter.mean, np.asarray(target, dtype=float)))
        # keep the yaw joint's turn the short way from where it stands
        joints[2] = float(self._encoders[2]) + math.atan2(
            math.sin(float(joints[2]) - float(self._encoders[2])),
            math.cos(float(joints[2]) - float(self._encoders[2])),
        )
        return float(joints[0]), float(joints[1]), float(joints[2])


def _sure_enough(covariance: FloatArray, limit: tuple[float, float]) -> bool:
    """Whether a fix's position and yaw standard deviations are within ``limit``."""
    pos = float(np.max(np.linalg.eigvalsh(covariance[:2, :2])))
    return pos <= limit[0] ** 2 and float(covariance[2, 2]) <= limit[1] ** 2


def _yawed(quat: tuple[float, float, float, float], angle: float) -> tuple[float, float, float, float]:
    """``quat`` (w, x, y, z) turned by ``angle`` [rad] about the vertical, in the outer frame."""
    c, s = math.cos(angle / 2.0), math.sin(angle / 2.0)
    w, x, y, z = (float(v) for v in quat)
    return (c * w - s * z, c * x - s * y, c * y + s * x, c * z + s * w)
