"""Reading a door's angle from the head camera's depth rays and from the hand on its handle.

The rays (one ``mj_multiRay`` batch) aim where the map says the door's panel and handle
can be, at angles from closed to the hinge's stop (:meth:`DoorGeometry.aim_points`); those
whose first hit is part of the door (a segmentation of the image tells the door from the
rest) give hit points with depth noise, and :func:`knowledge.scenario.doors.fit_angle`
finds the angle whose panel and handle lie closest to them. Too few hits: the door was
not seen, and nothing about its angle is known from this look.

A hand that grips the handle (its gripper's own rule on finger gap and pads) knows the
angle too: the grasp point, by forward kinematics of the arm's encoders, lies on the
handle's arc about the hinge.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from knowledge.geometry import FloatArray
from knowledge.scenario.doors import DOOR_HANDLE_HEIGHT, DOOR_MAX_ANGLE, DoorGeometry, fit_angle
from sim.camera_rays import CameraRays
from sim.errors import SimError
from sim.world import KitchenWorld

if TYPE_CHECKING:
    from sim.localization import MapFrame

__all__ = ["DoorCamera", "DoorCameraConfig", "DoorLook", "angle_from_hand"]


@dataclass(frozen=True)
class DoorCameraConfig:
    """The depth look at doors."""

    range_sigma: float = 0.004  #: [m] depth noise of one ray
    min_hits: int = 4  #: rays that must hit the door for it to count as seen
    max_rms: float = 0.03  #: [m] hits farther from the fitted door than this: not this door
    max_range: float = 4.0  #: [m]

    def __post_init__(self) -> None:
        if self.range_sigma < 0 or self.min_hits < 1 or self.max_rms <= 0 or self.max_range <= 0:
            raise SimError(
                "door look needs range_sigma >= 0, min_hits >= 1, max_rms > 0 and max_range > 0, got "
                f"{self.range_sigma}, {self.min_hits}, {self.max_rms}, {self.max_range}"
            )


@dataclass(frozen=True)
class DoorLook:
    """What one look saw of a door: its fitted angle (None: not seen), the hits and their fit."""

    angle: float | None
    hits: int
    rms: float


class DoorCamera:
    """Depth rays from the head camera at the map's door."""

    def __init__(
        self,
        world: KitchenWorld,
        rng: np.random.Generator,
        config: DoorCameraConfig | None = None,
        camera: str = "head_camera",
        frame: Callable[[], MapFrame] | None = None,
    ) -> None:
        self.world = world
        self.rng = rng
        self.config = config or DoorCameraConfig()
        self.rays = CameraRays(world, camera, self.config.max_range, frame)
        m = world.model
        # the segmentation: which geoms are part of which door
        self._door_of = np.full(m.ngeom, -1, dtype=np.int64)
        self._index = {name: i for i, name in enumerate(world.doors)}
        for i, info in enumerate(world.doors.values()):
            for g in range(m.ngeom):
                if int(m.geom_bodyid[g]) == int(m.jnt_bodyid[info.joint_id]):
                    self._door_of[g] = i

    def look(self, door: DoorGeometry) -> DoorLook:
        """One look at ``door``: cast the rays at where it can be, fit its angle to the hits."""
        if door.name not in self._index:
            raise SimError(f"the camera knows no door named {door.name!r}; doors: {sorted(self._index)}")
        cfg = self.config
        batch = self.rays.cast(door.aim_points())
        if len(batch.geom) == 0:
            return DoorLook(None, 0, 0.0)
        geomid, dist, vec, cam = batch.geom, batch.distance, batch.directions, batch.origin
        mine = (geomid >= 0) & (self._door_of[np.maximum(geomid, 0)] == self._index[door.name])
        hits = int(mine.sum())
        if hits < cfg.min_hits:
            return DoorLook(None, hits, 0.0)
        ranges = dist[mine] + self.rng.normal(0.0, cfg.range_sigma, hits)
        angle, rms = fit_angle(door, cam + vec[mine] * ranges[:, None])
        if rms > cfg.max_rms:
            return DoorLook(None, hits, rms)
        return DoorLook(angle, hits, rms)


def angle_from_hand(door: DoorGeometry, grasp_point: FloatArray, tolerance: float = 0.06) -> float | None:
    """The door's angle from a hand gripping its handle: where the grasp point lies on the
    handle's arc about the hinge. None when the hand is not at the handle's arc (farther than
    ``tolerance`` [m] from it, or outside the hinge's range)."""
    p = np.asarray(grasp_point, dtype=float)
    if abs(p[2] - DOOR_HANDLE_HEIGHT) > door.height / 2:
        return None
    best: tuple[float, float] | None = None
    for angle in np.linspace(0.0, DOOR_MAX_ANGLE, 201):
        gap = float(np.linalg.norm((door.handle(float(angle)) - p)[:2]))
        if best is None or gap < best[1]:
            best = (float(angle), gap)
    assert best is not None
    return best[0] if best[1] <= tolerance else None
