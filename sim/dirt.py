"""Dirt on a surface, and how wiping takes it off: the world's own measure of ``cleaned``.

A :class:`DirtField` is a grid of dirt spots on a placement location's surface, put there
by whoever sets up the world (a bench, a test, a scenario run). A world ticker removes a
spot when an object in contact with that surface slides over it: the spot lies inside
the object's shape (grown by :data:`WIPE_TOLERANCE`) while the object touches the surface
in MuJoCo's contact list and has moved along it since the last tick. A sponge pressed
down and stroked takes the spots under its path; one held in the air, or only set down,
takes none. Any object sliding over dirt wipes it, as a dragged cup would smear it off:
physics decides, not which tool the robot holds.

This is the world observing itself, like ground truth: the robot's side never reads it.
The robot sees stains through the stain camera (:mod:`sim.stain_camera`), which reads a
field's spots only where its rays reach the surface, with noise. Ground truth reports each
field's share removed (:func:`sim.ground_truth.ground_truth`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from knowledge.geometry import FloatArray
from sim.errors import SceneError
from sim.objects import ObjectGeometry
from sim.world import CONTROL_DT, KitchenWorld

__all__ = [
    "DIRT_SPACING",
    "WIPE_SLIDE",
    "WIPE_TOLERANCE",
    "DirtField",
    "dirt_fields",
    "spread_dirt",
]

DIRT_SPACING = 0.01  #: [m] between neighbouring spots (each spot stands for spacing^2 of surface)
#: [m] how far beyond its shape an object takes dirt: the sponge sinks a millimetre or two into
#: its contact, and a spot half a grid cell off its edge is under its rounded rim
WIPE_TOLERANCE = 0.004
#: [m] least movement along the surface between two ticks for an object to wipe (resting
#: contacts jitter by far less; a 0.1 m/s stroke moves 2 mm per 20 ms tick)
WIPE_SLIDE = 0.0005
_KEY = "dirt:"


@dataclass
class DirtField:
    """Dirt spots on one location's surface and which of them are still there.

    Attributes:
        location: the placement location the dirt lies on.
        spots: (n, 2) spot positions [m], world x, y.
        present: which spots are still dirty.
        top: the surface's height [m].
        surface_geoms: the geoms of the physical surface the location lies on.
        spacing: the grid spacing [m].
    """

    location: str
    spots: FloatArray
    present: npt.NDArray[np.bool_]
    top: float
    surface_geoms: frozenset[int]
    spacing: float
    _last: dict[str, FloatArray] = field(default_factory=dict, repr=False)

    @property
    def count(self) -> int:
        """Spots laid."""
        return int(self.spots.shape[0])

    @property
    def removed(self) -> int:
        """Spots wiped off."""
        return int(self.count - np.count_nonzero(self.present))

    @property
    def share_removed(self) -> float:
        """Share of the spots wiped off (0 to 1)."""
        return self.removed / self.count if self.count else 0.0

    @property
    def area_removed(self) -> float:
        """Surface wiped clean [m^2]: the removed spots times each spot's cell."""
        return self.removed * self.spacing**2

    def tick(self, world: KitchenWorld) -> None:
        """Remove the spots under objects sliding along the surface now."""
        m, d = world.model, world.data
        touching: set[str] = set()
        for i in range(d.ncon):
            c = d.contact[i]
            g1, g2 = int(c.geom1), int(c.geom2)
            if g1 in self.surface_geoms:
                other = g2
            elif g2 in self.surface_geoms:
                other = g1
            else:
                continue
            owner = world.body_owner(int(m.geom_bodyid[other]))
            if owner in world.objects:
                touching.add(owner)
        for name in list(self._last):  # lifted: the next touch starts a new slide
            if name not in touching:
                del self._last[name]
        for name in touching:
            info = world.objects[name]
            pos = np.array(d.xpos[info.body_id])
            last = self._last.get(name)
            self._last[name] = pos
            if last is None or math.hypot(*(pos[:2] - last[:2])) < WIPE_SLIDE:
                continue
            idx = np.flatnonzero(self.present)
            if idx.size == 0:
                return
            points = np.column_stack([self.spots[idx], np.full(idx.size, self.top)])
            rot = np.array(d.xmat[info.body_id]).reshape(3, 3)
            local = (points - pos) @ rot  # each row: rot.T @ (p - centre)
            self.present[idx[_inside(info.geometry, local, WIPE_TOLERANCE)]] = False


def _inside(geometry: ObjectGeometry, local: FloatArray, tol: float) -> npt.NDArray[np.bool_]:
    """Which points (object frame, one per row) lie inside the object's shape grown by ``tol``."""
    if geometry.kind == "box":
        half = np.asarray(geometry.dims[:3], dtype=float) + tol
        return np.asarray(np.all(np.abs(local) <= half, axis=1))
    if geometry.kind == "capsule":  # lying along its x axis
        r, half_len = geometry.dims
        along = np.maximum(np.abs(local[:, 0]) - half_len, 0.0)
        return np.asarray(np.sqrt(along**2 + local[:, 1] ** 2 + local[:, 2] ** 2) <= r + tol)
    r, h = geometry.dims  # cylinders and open containers: radius, half height
    return np.asarray((np.hypot(local[:, 0], local[:, 1]) <= r + tol) & (np.abs(local[:, 2]) <= h + tol))


def spread_dirt(
    world: KitchenWorld, location: str, *, spacing: float = DIRT_SPACING, margin: float = 0.0
) -> DirtField:
    """Lay a grid of dirt over ``location``'s surface (``margin`` [m] kept from its edges) and
    start wiping it off by physics; replaces an earlier field on the same location.

    Raises:
        SceneError: ``location`` has no surface, ``spacing`` is not positive, or the margin
            leaves no room for a spot.
    """
    if not spacing > 0:
        raise SceneError(f"dirt spacing must be a positive length [m], got {spacing!r}")
    region = world.region(location)
    spec = next((loc for loc in world.world.locations if loc.name == location), None)
    if spec is None or spec.surface is None:
        raise SceneError(f"dirt lies on a surface; location {location!r} has none")
    hx, hy = region.half_extents[0] - margin, region.half_extents[1] - margin
    if hx < 0 or hy < 0:
        raise SceneError(
            f"a margin of {margin} m leaves no room for dirt on {location!r} "
            f"({2 * region.half_extents[0]:.2f} x {2 * region.half_extents[1]:.2f} m)"
        )
    xs = np.arange(-hx, hx + 1e-9, spacing) + region.center[0]
    ys = np.arange(-hy, hy + 1e-9, spacing) + region.center[1]
    grid = np.array([(x, y) for x in xs for y in ys], dtype=float)
    geoms = frozenset(g for g, loc in world.surfaces.items() if loc == region.support)
    if not geoms:
        raise SceneError(f"location {location!r}: no surface geom for its support {region.support!r}")
    dirt = DirtField(
        location,
        grid,
        np.ones(len(grid), dtype=bool),
        float(spec.surface.height),
        geoms,
        spacing,
    )
    remove = world.measures.pop(_KEY + location, None)
    if isinstance(remove, _Registered):
        remove.stop()
    stop = world.add_ticker(dirt.tick, CONTROL_DT, _KEY + location)
    world.measures[_KEY + location] = _Registered(dirt, stop)
    return dirt


@dataclass(frozen=True)
class _Registered:
    """A field in ``world.measures`` with the remover of its ticker."""

    field: DirtField
    stop: Callable[[], None]


def dirt_fields(world: KitchenWorld) -> dict[str, DirtField]:
    """The dirt fields laid on ``world`` since its last reset, by location."""
    return {
        key[len(_KEY) :]: value.field
        for key, value in world.measures.items()
        if key.startswith(_KEY) and isinstance(value, _Registered)
    }
