"""The simulated kitchen while it runs: the compiled MuJoCo model and data, stepped on
simulated time, with control callbacks (tickers), the record of the world's events, and
look-ups by the scenario's names. :mod:`sim.scene` builds it from a scenario's world.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np

from knowledge.geometry import FloatArray
from knowledge.scenario.model import (
    WorldSpec,
)
from sim.errors import UnknownSimEntity
from sim.objects import (
    ObjectGeometry,
)

__all__ = [
    "DoorInfo",
    "KitchenWorld",
    "ObjectInfo",
    "Region",
    "WorldEvent",
    "yaw_quat",
]

logger = logging.getLogger(__name__)

TIMESTEP = 0.004  #: [s] physics step (4 ms: grasps and particles stay stable, twice the speed of 2 ms)
CONTROL_DT = 0.02  #: [s] period of control callbacks (50 Hz)
DOOR_OPEN_ANGLE = 1.75  #: [rad] hinge angle of a door the scenario says is open
DOOR_OPEN_THRESHOLD = 0.3  #: [rad] a door counts as open beyond this angle
HUMAN_HAND = "human_hand"


def yaw_quat(yaw: float) -> list[float]:
    """Quaternion (w, x, y, z) of a rotation by ``yaw`` about z."""
    return [math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)]


@dataclass(frozen=True)
class Region:
    """An axis-aligned box in the world [m]: a placement location's volume above its surface."""

    name: str
    center: tuple[float, float, float]
    half_extents: tuple[float, float, float]
    support: str  #: the physical surface this region lies on

    def contains(self, point: Iterable[float], margin: float = 0.0) -> bool:
        """Whether ``point`` lies inside the box (grown by ``margin``)."""
        p = tuple(point)
        return all(abs(p[i] - self.center[i]) <= self.half_extents[i] + margin for i in range(3))

    @property
    def volume(self) -> float:
        """Volume [m^3], used to pick the most specific region."""
        hx, hy, hz = self.half_extents
        return 8.0 * hx * hy * hz


@dataclass(frozen=True)
class DoorInfo:
    """A hinged door: its joint and the furniture it closes."""

    name: str
    of: str
    joint_id: int
    qpos_adr: int
    dof_adr: int
    geom_ids: tuple[int, ...]


@dataclass(frozen=True)
class ObjectInfo:
    """A graspable object in the model."""

    name: str
    class_name: str
    body_id: int
    qpos_adr: int
    dof_adr: int
    geometry: ObjectGeometry
    particle_body_ids: tuple[int, ...] = ()
    particle_qpos_adrs: tuple[int, ...] = ()


@dataclass(frozen=True)
class WorldEvent:
    """Something that changed the world, and who did it (``robot``, ``human``, ``injector``)."""

    time: float
    actor: str
    kind: str
    details: dict[str, Any]


Ticker = Callable[["KitchenWorld"], object]  # return values are ignored


@dataclass
class _TickerEntry:
    period: float
    next_time: float
    callback: Ticker
    name: str


class KitchenWorld:
    """The compiled kitchen: model, data, name index, event log, seeded randomness.

    :meth:`step` advances physics and calls the registered tickers (controllers,
    perception, faults, the human) at their periods, so that everything runs on
    simulated time. :meth:`reset` returns to the settled initial state with a new seed.
    """

    def __init__(
        self,
        world: WorldSpec,
        spec: mujoco.MjSpec,
        model: mujoco.MjModel,
        objects: dict[str, ObjectInfo],
        surfaces: dict[int, str],
        regions: dict[str, Region],
        doors: dict[str, DoorInfo],
        furniture_geoms: dict[int, str],
        build_seconds: float,
    ) -> None:
        self.world = world
        self.spec = spec
        self.model = model
        self.data = mujoco.MjData(model)
        self.objects = objects
        self.surfaces = surfaces
        self.regions = regions
        self.doors = doors
        self.furniture_geoms = furniture_geoms
        self.build_seconds = build_seconds
        self.events: list[WorldEvent] = []
        #: the world's measures of itself (sim.dirt, sim.stirring), read by ground truth only;
        #: cleared on reset with the tickers that keep them
        self.measures: dict[str, object] = {}
        self.rng = np.random.default_rng(0)
        self._tickers: list[_TickerEntry] = []
        self._pre_step: list[Callable[[KitchenWorld], None]] = []
        self._body_root = self._compute_body_roots()
        self._initial_qpos = np.zeros(model.nq)
        self._initial_ctrl = np.zeros(model.nu)
        self._initial_mocap_pos = np.zeros((model.nmocap, 3))
        self._initial_mocap_quat = np.zeros((model.nmocap, 4))

    # -- names ---------------------------------------------------------------------
    def _compute_body_roots(self) -> list[str]:
        """For each body, the name of the named entity it belongs to (object, robot, furniture)."""
        m = self.model
        roots: list[str] = []
        particle_owner = {bid: info.name for info in self.objects.values() for bid in info.particle_body_ids}
        for b in range(m.nbody):
            if b in particle_owner:
                roots.append(f"{particle_owner[b]}:particle")
                continue
            cur = b
            while m.body_parentid[cur] != 0 and cur != 0:
                cur = int(m.body_parentid[cur])
            roots.append(mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY, cur) or "world")
        return roots

    def body_owner(self, body_id: int) -> str:
        """The top-level entity a body belongs to: an object name, ``robot``, ``human``, furniture."""
        return self._body_root[body_id]

    def object_info(self, name: str) -> ObjectInfo:
        """The object named ``name``, or :class:`UnknownSimEntity`."""
        try:
            return self.objects[name]
        except KeyError:
            raise UnknownSimEntity(name, "object", self.objects) from None

    def door_info(self, name: str) -> DoorInfo:
        """The door named ``name``, or :class:`UnknownSimEntity`."""
        try:
            return self.doors[name]
        except KeyError:
            raise UnknownSimEntity(name, "door", self.doors) from None

    def region(self, name: str) -> Region:
        """The placement region named ``name``, or :class:`UnknownSimEntity`."""
        try:
            return self.regions[name]
        except KeyError:
            raise UnknownSimEntity(name, "placement location", self.regions) from None

    def body_id(self, name: str) -> int:
        """Id of a named body; :class:`UnknownSimEntity` lists the bodies when it is missing."""
        bid = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, name)
        if bid < 0:
            names = [
                mujoco.mj_id2name(self.model, mujoco.mjtObj.mjOBJ_BODY, i) or ""
                for i in range(self.model.nbody)
            ]
            raise UnknownSimEntity(name, "body", names)
        return int(bid)

    def joint_qpos_adr(self, name: str) -> int:
        """qpos address of a named joint."""
        jid = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_JOINT, name)
        if jid < 0:
            raise UnknownSimEntity(name, "joint", [])
        return int(self.model.jnt_qposadr[jid])

    def actuator_id(self, name: str) -> int:
        """Id of a named actuator."""
        aid = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_ACTUATOR, name)
        if aid < 0:
            names = [
                mujoco.mj_id2name(self.model, mujoco.mjtObj.mjOBJ_ACTUATOR, i) or ""
                for i in range(self.model.nu)
            ]
            raise UnknownSimEntity(name, "actuator", names)
        return int(aid)

    @property
    def time(self) -> float:
        """Simulated time [s]."""
        return float(self.data.time)

    # -- state -----------------------------------------------------------------------
    def _store_initial(self) -> None:
        self._initial_qpos = self.data.qpos.copy()
        self._initial_ctrl = self.data.ctrl.copy()
        self._initial_mocap_pos = self.data.mocap_pos.copy()
        self._initial_mocap_quat = self.data.mocap_quat.copy()

    def reset(self, seed: int = 0) -> None:
        """Return to the initial (settled) state, clear events and tickers, reseed the generator."""
        mujoco.mj_resetData(self.model, self.data)
        self.data.qpos[:] = self._initial_qpos
        self.data.ctrl[:] = self._initial_ctrl
        self.data.mocap_pos[:] = self._initial_mocap_pos
        self.data.mocap_quat[:] = self._initial_mocap_quat
        mujoco.mj_forward(self.model, self.data)
        self.events.clear()
        self.measures.clear()
        self._tickers.clear()
        self._pre_step.clear()
        self.rng = np.random.default_rng(seed)

    def record(self, actor: str, kind: str, **details: Any) -> WorldEvent:
        """Log a change of the world done by ``actor``."""
        event = WorldEvent(self.time, actor, kind, dict(details))
        self.events.append(event)
        logger.info("t=%.2f %s: %s %s", event.time, actor, kind, details)
        return event

    def add_ticker(self, callback: Ticker, period: float, name: str = "") -> Callable[[], None]:
        """Call ``callback(world)`` every ``period`` simulated seconds; returns a remover."""
        entry = _TickerEntry(period, self.time, callback, name or getattr(callback, "__name__", "ticker"))
        self._tickers.append(entry)

        def remove() -> None:
            if entry in self._tickers:
                self._tickers.remove(entry)

        return remove

    def step(self, seconds: float) -> None:
        """Advance the simulation by ``seconds``, running the tickers on their periods."""
        end = self.time + seconds - 1e-9
        m, d = self.model, self.data
        while self.time < end:
            now = self.time
            for entry in list(self._tickers):
                if now + 1e-9 >= entry.next_time:
                    entry.next_time = now + entry.period
                    entry.callback(self)
            next_tick = min([e.next_time for e in self._tickers] + [end])
            n = max(1, round((min(next_tick, end) - now) / m.opt.timestep))
            mujoco.mj_step(m, d, nstep=n)

    def run_until(self, done: Callable[[], bool], timeout: float, poll: float = CONTROL_DT) -> bool:
        """Step until ``done()`` holds (checked every ``poll`` s) or ``timeout`` passes; returns done()."""
        end = self.time + timeout
        while self.time < end:
            if done():
                return True
            self.step(poll)
        return done()

    # -- convenience readers ---------------------------------------------------------------
    def object_position(self, name: str) -> FloatArray:
        """World position of an object's centre [m]."""
        info = self.object_info(name)
        return np.array(self.data.xpos[info.body_id])

    def object_quat(self, name: str) -> FloatArray:
        """World orientation (w, x, y, z) of an object."""
        info = self.object_info(name)
        return np.array(self.data.xquat[info.body_id])

    def door_angle(self, name: str) -> float:
        """Hinge angle [rad] of a door (0 closed)."""
        return float(self.data.qpos[self.door_info(name).qpos_adr])

    def set_object_pose(
        self, name: str, position: Iterable[float], quat: Iterable[float] | None = None
    ) -> None:
        """Move an object kinematically (for the human and the fault injector only), zeroing its velocity.

        Particles inside an open container travel with it (their offset is kept).
        """
        info = self.object_info(name)
        adr, dof = info.qpos_adr, info.dof_adr
        old = self.data.qpos[adr : adr + 3].copy()
        new = np.asarray(list(position), dtype=float)
        self.data.qpos[adr : adr + 3] = new
        if quat is not None:
            self.data.qpos[adr + 3 : adr + 7] = np.asarray(list(quat), dtype=float)
        self.data.qvel[dof : dof + 6] = 0.0
        for padr in info.particle_qpos_adrs:
            offset = self.data.qpos[padr : padr + 3] - old
            if (
                np.linalg.norm(offset[:2]) < info.geometry.radius + 0.02
                and abs(offset[2]) < info.geometry.height
            ):
                self.data.qpos[padr : padr + 3] = new + offset
        for bid in info.particle_body_ids:
            dadr, ndof = int(self.model.body_dofadr[bid]), int(self.model.body_dofnum[bid])
            self.data.qvel[dadr : dadr + ndof] = 0.0
        mujoco.mj_forward(self.model, self.data)

    def set_door_angle(self, name: str, angle: float) -> None:
        """Put a door at ``angle`` kinematically (for the human and the fault injector)."""
        info = self.door_info(name)
        lo, hi = self.model.jnt_range[info.joint_id]
        self.data.qpos[info.qpos_adr] = float(np.clip(angle, lo, hi))
        self.data.qvel[info.dof_adr] = 0.0
        mujoco.mj_forward(self.model, self.data)

    def to_xml(self) -> str:
        """The scene as MJCF text (for MuJoCo's viewer)."""
        return str(self.spec.to_xml())


# ----------------------------------------------------------------------------------------
# building
