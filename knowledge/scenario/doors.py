"""A hinged door as the robot's map knows it, and its angle read from depth hits.

The scenario says which furniture a door closes and on which side it is hinged; with the
furniture's footprint that fixes where the hinge is, how the panel lies when closed and
where the handle sits on it (the simulator builds the door from the same numbers, so the
map and the world agree as a surveyed map would). The angle is what the map cannot know:
:func:`fit_angle` finds it from points where depth rays hit the door, as the angle whose
panel and handle lie closest to them.

Frames: the furniture's frame has local ``-y`` as its front; the door's frame sits on the
hinge axis at floor height, turned by ``axis_sign * angle`` about z.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from knowledge.errors import KnowledgeError
from knowledge.scenario.model import DoorSpec, FurnitureSpec, WorldSpec

__all__ = [
    "DOOR_HANDLE_HALF",
    "DOOR_HANDLE_HEIGHT",
    "DOOR_HANDLE_INSET",
    "DOOR_HANDLE_OUT",
    "DOOR_MAX_ANGLE",
    "DOOR_PANEL_GAP",
    "DOOR_PANEL_HALF_THICKNESS",
    "DOOR_PANEL_OUT",
    "DoorGeometry",
    "door_geometry",
    "fit_angle",
]

FloatArray = npt.NDArray[np.float64]

DOOR_PANEL_OUT = 0.022  #: [m] the panel's middle plane in front of the hinge line
DOOR_PANEL_HALF_THICKNESS = 0.02  #: [m]
DOOR_PANEL_GAP = 0.005  #: [m] the panel is this much smaller than the opening on each side
DOOR_HANDLE_INSET = 0.07  #: [m] the handle bar's distance from the panel's free edge
DOOR_HANDLE_OUT = 0.09  #: [m] the bar's axis in front of the hinge line
DOOR_HANDLE_HEIGHT = 1.15  #: [m] the bar's middle above the floor
DOOR_HANDLE_HALF = (0.012, 0.012, 0.15)  #: [m] the bar's half extents
DOOR_MAX_ANGLE = 2.0  #: [rad] the hinge's stop


@dataclass(frozen=True)
class DoorGeometry:
    """Where a door is and how it is shaped, from the map.

    Attributes:
        name: the door.
        hinge: the hinge axis at floor height, world frame [m].
        axis_sign: +1 when a growing angle turns the door counter-clockwise seen from above.
        closed: unit vector (world, horizontal) from the hinge along the closed panel.
        front: unit vector (world, horizontal) out of the closed panel, toward the room.
        width, height: the panel's [m].
    """

    name: str
    hinge: tuple[float, float, float]
    axis_sign: float
    closed: tuple[float, float, float]
    front: tuple[float, float, float]
    width: float
    height: float

    def _axes(self, angle: float) -> tuple[FloatArray, FloatArray]:
        """The panel's direction and its outward normal at ``angle``."""
        c, s = math.cos(self.axis_sign * angle), math.sin(self.axis_sign * angle)
        u0, f0 = np.array(self.closed), np.array(self.front)
        u = np.array([c * u0[0] - s * u0[1], s * u0[0] + c * u0[1], 0.0])
        f = np.array([c * f0[0] - s * f0[1], s * f0[0] + c * f0[1], 0.0])
        return u, f

    def point(self, angle: float, along: float, out: float, height: float) -> FloatArray:
        """The world point ``along`` the panel from the hinge, ``out`` in front of it, at ``height``."""
        u, f = self._axes(angle)
        p = np.array(self.hinge) + along * u + out * f
        p[2] = height
        return p

    @property
    def handle_radius(self) -> float:
        """[m] the handle bar's distance from the hinge axis along the panel."""
        return self.width - DOOR_HANDLE_INSET

    def handle(self, angle: float) -> FloatArray:
        """The world position of the handle bar's middle at ``angle``."""
        return self.point(angle, self.handle_radius, DOOR_HANDLE_OUT, DOOR_HANDLE_HEIGHT)

    def to_door_frame(self, points: FloatArray, angle: float) -> FloatArray:
        """World points (n, 3) in the door's frame at ``angle``: (along, out, height)."""
        u, f = self._axes(angle)
        rel = np.asarray(points, dtype=float) - np.array(self.hinge)
        return np.stack([rel @ u, rel @ f, rel[:, 2]], axis=1)

    def aim_points(self, angles: int = 11) -> FloatArray:
        """Points (world) spread over where the panel's front and the handle can be, at
        ``angles`` angles from closed to the stop: where a look for the door aims its rays."""
        pts = []
        for angle in np.linspace(0.0, DOOR_MAX_ANGLE, angles):
            for frac in (0.25, 0.5, 0.75, 0.95):
                for hfrac in (0.35, 0.6, 0.85):
                    pts.append(
                        self.point(float(angle), frac * self.width, DOOR_PANEL_OUT, hfrac * self.height)
                    )
            pts.append(self.handle(float(angle)))
        return np.array(pts)

    def distance(self, points: FloatArray, angle: float) -> FloatArray:
        """Each point's distance [m] to the panel or the handle bar at ``angle`` (0 on a surface)."""
        q = self.to_door_frame(points, angle)
        panel = _box_distance(
            q,
            np.array([self.width / 2, DOOR_PANEL_OUT, self.height / 2]),
            np.array(
                [self.width / 2 - DOOR_PANEL_GAP, DOOR_PANEL_HALF_THICKNESS, self.height / 2 - DOOR_PANEL_GAP]
            ),
        )
        bar = _box_distance(
            q, np.array([self.handle_radius, DOOR_HANDLE_OUT, DOOR_HANDLE_HEIGHT]), np.array(DOOR_HANDLE_HALF)
        )
        return np.minimum(panel, bar)


def _box_distance(q: FloatArray, centre: FloatArray, half: FloatArray) -> FloatArray:
    """Unsigned distance of points ``q`` (n, 3) to the surface of an axis-aligned box."""
    d = np.abs(q - centre) - half
    outside = np.linalg.norm(np.maximum(d, 0.0), axis=1)
    inside = np.minimum(np.max(d, axis=1), 0.0)
    return np.asarray(outside - inside, dtype=float)


def door_geometry(world: WorldSpec, door: str) -> DoorGeometry:
    """The map's geometry of ``door`` in ``world``.

    Raises:
        KnowledgeError: no such door, or its furniture is not in the map.
    """
    spec: DoorSpec | None = next((d for d in world.doors if d.name == door), None)
    if spec is None:
        raise KnowledgeError(f"no door named {door!r} in the map; doors: {[d.name for d in world.doors]}")
    furniture: FurnitureSpec | None = next((f for f in world.furniture if f.name == spec.of), None)
    if furniture is None:
        raise KnowledgeError(f"door {door!r} closes {spec.of!r}, which is not furniture in the map")
    w, depth, h = furniture.size
    hinge_sign = -1.0 if spec.hinge == "left" else 1.0
    c, s = math.cos(furniture.yaw), math.sin(furniture.yaw)

    def world_dir(x: float, y: float) -> tuple[float, float, float]:
        return (c * x - s * y, s * x + c * y, 0.0)

    hx, hy = hinge_sign * w / 2, -depth / 2
    hinge = (furniture.position[0] + c * hx - s * hy, furniture.position[1] + s * hx + c * hy, 0.0)
    return DoorGeometry(
        name=door,
        hinge=hinge,
        axis_sign=hinge_sign,
        closed=world_dir(-hinge_sign, 0.0),
        front=world_dir(0.0, -1.0),
        width=w,
        height=h,
    )


def fit_angle(geometry: DoorGeometry, points: FloatArray, step: float = 0.01) -> tuple[float, float]:
    """The door angle [rad] whose panel and handle lie closest to the hit ``points`` (n, 3),
    and the points' RMS distance [m] from that door.

    A grid over the hinge's range, refined by a parabola through the best grid point and
    its neighbours: one angle, so no local search can go astray.
    """
    pts = np.asarray(points, dtype=float)
    if pts.ndim != 2 or pts.shape[1] != 3 or len(pts) == 0:
        raise KnowledgeError(f"fit_angle needs an (n, 3) array of points, got shape {pts.shape}")
    grid = np.arange(0.0, DOOR_MAX_ANGLE + 1e-9, step)
    costs = np.array([float(np.mean(geometry.distance(pts, float(a)) ** 2)) for a in grid])
    k = int(np.argmin(costs))
    best = float(grid[k])
    if 0 < k < len(grid) - 1:
        c0, c1, c2 = costs[k - 1], costs[k], costs[k + 1]
        denom = c0 - 2 * c1 + c2
        if denom > 0:
            best += 0.5 * step * (c0 - c2) / denom
    best = min(max(best, 0.0), DOOR_MAX_ANGLE)
    return best, math.sqrt(float(np.mean(geometry.distance(pts, best) ** 2)))
