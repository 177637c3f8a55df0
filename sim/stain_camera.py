"""Seeing dirt on a surface: the head camera's colour, where its depth rays reach the surface.

A wipe is judged by looking. The robot aims a grid of rays from the head camera at a patch
of a surface *where the map puts it* (a rectangle at the surface's height); a ray whose
first hit lies on that plane within ``reach`` of its aim point saw the surface there, one
stopped by the held sponge, the arm or a neighbour did not. ``view`` is the share that saw
it. At each point seen, the colour tells a stain from the bare surface (a colour
segmentation, as the contents camera tells grains from a bowl): the point reads dirty when
a spot of the world's dirt (:mod:`sim.dirt`) still lies under it, missed with ``miss``, and
a clean point reads dirty with ``false_stain`` (a reflection, a seam in the worktop).

This is a sensor model: it reads the world's dirt to make the image, with noise, as
:mod:`sim.contents_camera` reads which geom a ray hit. The robot gets shares, never the
dirt field.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from knowledge.geometry import FloatArray
from sim.camera_rays import CameraRays
from sim.dirt import dirt_fields
from sim.errors import SimError
from sim.world import KitchenWorld

if TYPE_CHECKING:
    from sim.localization import MapFrame

__all__ = ["StainCamera", "StainConfig", "StainLook"]


@dataclass(frozen=True)
class StainConfig:
    """The look for stains."""

    spacing: float = 0.015  #: [m] between the rays' aim points across the patch
    range_sigma: float = 0.004  #: [m] depth noise of one ray
    reach: float = 0.012  #: [m] a hit this near its aim point (on the plane) saw the surface there
    miss: float = 0.1  #: chance a stained point reads clean
    false_stain: float = 0.02  #: chance a clean point reads stained
    max_range: float = 4.0  #: [m]

    def __post_init__(self) -> None:
        if not (0.002 <= self.spacing <= 0.1):
            raise SimError(f"stain look spacing must be in [0.002, 0.1] m, got {self.spacing}")
        if not (0.0 <= self.miss <= 1.0 and 0.0 <= self.false_stain <= 1.0):
            raise SimError(
                f"stain look miss and false_stain must be shares, got {self.miss}, {self.false_stain}"
            )
        if not (self.range_sigma >= 0.0 and self.reach > 0.0 and self.max_range > 0.0):
            raise SimError("stain look range_sigma must be >= 0, reach and max_range > 0")


@dataclass(frozen=True)
class StainLook:
    """One look at a patch: how much of it was seen, and how much of that read stained."""

    points: int  #: aim points on the patch
    seen: int  #: of them, where a ray reached the surface
    stained: int  #: of those, the points that read stained

    @property
    def view(self) -> float:
        """Share of the patch seen (0 to 1)."""
        return self.seen / self.points if self.points else 0.0

    @property
    def stained_share(self) -> float:
        """Share of the seen points that read stained (0 where nothing was seen)."""
        return self.stained / self.seen if self.seen else 0.0


class StainCamera:
    """Depth rays and colour from the head camera on a patch of a surface."""

    def __init__(
        self,
        world: KitchenWorld,
        rng: np.random.Generator,
        config: StainConfig | None = None,
        camera: str = "head_camera",
        frame: Callable[[], MapFrame] | None = None,
    ) -> None:
        self.world = world
        self.rng = rng
        self.config = config or StainConfig()
        self.frame = frame
        self.rays = CameraRays(world, camera, self.config.max_range, frame)

    def look_at(
        self, centre: tuple[float, float], half: tuple[float, float], yaw: float, height: float
    ) -> StainLook:
        """Look at the rectangle of half extents ``half`` (along, across ``yaw``) centred on
        ``centre`` (map x, y) at ``height`` [m], a surface's top."""
        cfg = self.config
        along = np.arange(-half[0], half[0] + 1e-9, cfg.spacing)
        across = np.arange(-half[1], half[1] + 1e-9, cfg.spacing)
        ga, gc = np.meshgrid(along, across)
        c, s = np.cos(yaw), np.sin(yaw)
        xs = centre[0] + c * ga.ravel() - s * gc.ravel()
        ys = centre[1] + s * ga.ravel() + c * gc.ravel()
        aims = np.stack([xs, ys, np.full(xs.size, height)], axis=1)
        n = len(aims)
        batch = self.rays.cast(aims)
        k = len(batch.geom)
        if k == 0:
            return StainLook(n, 0, 0)
        dist = batch.distance + self.rng.normal(0.0, cfg.range_sigma, k)
        at = batch.origin + batch.directions * dist[:, None]
        target = aims[batch.aimed]
        seen = (batch.geom >= 0) & (np.linalg.norm(at - target, axis=1) <= cfg.reach)
        if not seen.any():
            return StainLook(n, 0, 0)
        world_at = self.frame().to_joint(at[seen]) if self.frame is not None else at[seen]
        truly = self._stained(np.asarray(world_at, dtype=float)[:, :2])
        draw = self.rng.random(len(truly))
        reads = np.where(truly, draw >= cfg.miss, draw < cfg.false_stain)
        return StainLook(n, int(seen.sum()), int(reads.sum()))

    def _stained(self, points: FloatArray) -> np.ndarray:
        """Which world points (x, y) have a dirt spot still under them (within half a grid cell)."""
        out = np.zeros(len(points), dtype=bool)
        for dirt in dirt_fields(self.world).values():
            spots = dirt.spots[dirt.present]
            if not len(spots):
                continue
            near = np.abs(points[:, None, :] - spots[None, :, :]).max(axis=2) <= dirt.spacing / 2 + 1e-9
            out |= near.any(axis=1)
        return out
