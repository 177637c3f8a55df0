"""Looking into an open container with the head camera's depth rays: how many grains lie in it.

The robot aims a grid of rays (``mj_multiRay``, one batch) from the camera at the inside
of a container *where memory believes it is* (the belief's pose and the class's model
shape), never at the true body. Each ray's first hit is a depth reading with noise; a
ray whose hit lies inside the believed cylinder reached the inside, one that stops on the
rim's outside, a hand or a neighbour did not. ``view`` is the share that reached it: the
rim of a tall container seen from the side hides its inside, and the robot then moves its
head or base, or relies on weight alone and says so.

Grains are told apart from the container by their look (their geoms are the grains' own:
a colour segmentation), and counted as the distinct grains the rays hit inside; each seen
grain is missed with ``grain_miss`` (a blob merged with its neighbour, a glint). Grains
under other grains are not seen at all, so the count is a lower bound of what lies there.
A closed container shows nothing: its contents can only be weighed.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from knowledge.geometry import FloatArray
from sim.camera_rays import CameraRays
from sim.errors import SimError
from sim.world import KitchenWorld

if TYPE_CHECKING:
    from sim.localization import MapFrame

__all__ = ["ContentsCamera", "ContentsConfig", "InsideLook"]


@dataclass(frozen=True)
class ContentsConfig:
    """The depth look into containers."""

    spacing: float = 0.008  #: [m] between the rays' aim points across the opening (a grain is 2 cm wide)
    fill: float = 0.85  #: share of the inner radius the aim points cover
    range_sigma: float = 0.004  #: [m] depth noise of one ray
    grain_miss: float = 0.05  #: chance a grain the rays hit is not counted
    max_range: float = 4.0  #: [m]
    wall: float = 0.012  #: [m] a hit this far inside the modelled outer radius is inside the container
    around: float = 0.25  #: [m] how far beyond a container's wall a look for spilled grains reaches

    def __post_init__(self) -> None:
        if not (0.001 <= self.spacing <= 0.05):
            raise SimError(f"contents look spacing must be in [0.001, 0.05] m, got {self.spacing}")
        if not (0.0 < self.fill <= 1.0) or not (0.0 <= self.grain_miss <= 1.0):
            raise SimError(
                f"contents look fill and grain_miss must be shares, got {self.fill}, {self.grain_miss}"
            )
        if not (self.range_sigma >= 0.0 and self.max_range > 0.0):
            raise SimError("contents look range_sigma must be >= 0 and max_range > 0")


@dataclass(frozen=True)
class InsideLook:
    """One depth look into a container: grains seen, and how much of the inside the rays reached."""

    particles: int
    view: float  #: share of the rays that reached the inside (0: not in view or hidden)
    rays: int


class ContentsCamera:
    """Depth rays from the head camera into a container's believed opening."""

    def __init__(
        self,
        world: KitchenWorld,
        rng: np.random.Generator,
        config: ContentsConfig | None = None,
        camera: str = "head_camera",
        frame: Callable[[], MapFrame] | None = None,
    ) -> None:
        self.world = world
        self.rng = rng
        self.config = config or ContentsConfig()
        self.rays = CameraRays(world, camera, self.config.max_range, frame)
        m = world.model
        # the grains' geoms -> grain index: what a colour segmentation of the image separates
        self._grain = np.full(m.ngeom, -1, dtype=np.int64)
        k = 0
        for info in world.objects.values():
            for bid in info.particle_body_ids:
                for g in range(int(m.body_geomadr[bid]), int(m.body_geomadr[bid] + m.body_geomnum[bid])):
                    self._grain[g] = k
                k += 1

    def look_into(
        self, position: FloatArray, rotation: FloatArray, radius: float, half_height: float
    ) -> InsideLook:
        """Cast the rays into an upright container believed at ``position`` (its centre) turned
        by ``rotation`` (3x3), of inner ``radius`` and ``half_height`` [m]."""
        cfg = self.config
        r = cfg.fill * radius
        ticks = np.arange(-r, r + 1e-9, cfg.spacing)
        gx, gy = np.meshgrid(ticks, ticks)
        disc = np.hypot(gx, gy) <= r
        local = np.stack([gx[disc], gy[disc], np.full(int(disc.sum()), -half_height + 0.012)], axis=1)
        points = position + local @ rotation.T
        n = len(points)
        batch = self.rays.cast(points)
        k = len(batch.geom)
        if k == 0:
            return InsideLook(0, 0.0, n)
        geomid = batch.geom
        hit = geomid >= 0
        dist = batch.distance + self.rng.normal(0.0, cfg.range_sigma, k)
        at = batch.origin + batch.directions * dist[:, None]
        inside_local = (at - position) @ rotation
        # inside the wall, not on its outer face: a ray stopped by the near wall's outside hits it
        # at the outer radius, and that is the rim hiding the inside, not a look into it
        inside = (
            hit
            & (np.hypot(inside_local[:, 0], inside_local[:, 1]) <= radius - self.config.wall)
            & (inside_local[:, 2] >= -half_height - 0.01)
            & (inside_local[:, 2] <= half_height + 0.005)
        )
        grains = {int(self._grain[g]) for g in geomid[inside] if self._grain[g] >= 0}
        return InsideLook(self._count(grains), float(inside.sum()) / n, n)

    def look_around(self, position: FloatArray, radius: float, half_height: float) -> int:
        """Grains seen lying on the surface around an upright container believed at
        ``position`` (the ring from its wall out to ``config.around`` [m] beyond it, at its
        bottom's height): grains a pour spilled, as far as they stayed in view."""
        cfg = self.config
        outer = radius + cfg.around
        ticks = np.arange(-outer, outer + 1e-9, cfg.spacing * 1.5)
        gx, gy = np.meshgrid(ticks, ticks)
        ring = (np.hypot(gx, gy) <= outer) & (np.hypot(gx, gy) > radius + 0.01)
        bottom = position[2] - half_height
        points = np.stack(
            [position[0] + gx[ring], position[1] + gy[ring], np.full(int(ring.sum()), bottom + 0.01)], 1
        )
        batch = self.rays.cast(points)
        if len(batch.geom) == 0:
            return 0
        dist = batch.distance + self.rng.normal(0.0, cfg.range_sigma, len(batch.geom))
        at = batch.origin + batch.directions * dist[:, None]
        low = (batch.geom >= 0) & (at[:, 2] <= bottom + 0.03) & (at[:, 2] >= bottom - 0.01)
        outside = np.hypot(at[:, 0] - position[0], at[:, 1] - position[1]) > radius + 0.005
        grains = {int(self._grain[g]) for g in batch.geom[low & outside] if self._grain[g] >= 0}
        return self._count(grains)

    def _count(self, grains: set[int]) -> int:
        """The grains the rays hit, each missed with ``grain_miss`` (a blob merged with its
        neighbour, a glint)."""
        return sum(1 for _ in sorted(grains) if self.rng.random() >= self.config.grain_miss)
