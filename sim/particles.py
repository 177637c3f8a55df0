"""Grains inside a container: their size, mass and how they are laid out at the start.

A container's contents are free spheres (``<container>_p<i>``) that the simulator moves by
physics; their size is chosen so that the scenario's count fits the container's inside,
and they start in layers of rings on its bottom.
"""

from __future__ import annotations

import math

from sim.objects import (
    PARTICLE_DENSITY,
    PARTICLE_RADIUS,
    PARTICLE_RADIUS_MIN,
    WALL,
    ObjectGeometry,
)

__all__ = ["particle_layer", "particle_layout", "particle_mass", "particle_radius_for"]


def particle_mass(radius: float) -> float:
    """Mass [kg] of a grain of ``radius`` [m] at :data:`sim.objects.PARTICLE_DENSITY`."""
    return PARTICLE_DENSITY * 4.0 / 3.0 * math.pi * radius**3


def particle_layout(geometry: ObjectGeometry, n: int, radius: float) -> list[tuple[float, float, float]]:
    """Start positions of up to ``n`` grains of ``radius`` in an open container, layer by layer,
    relative to the container's centre [m]; fewer than ``n`` when they do not all fit."""
    r, h = geometry.dims
    spots = particle_layer(r - 2 * WALL - 0.001, radius)
    if not spots:
        return []
    z0 = -h + 2 * WALL + radius + 0.001
    out: list[tuple[float, float, float]] = []
    for i in range(n):
        layer, idx = divmod(i, len(spots))
        dz = z0 + layer * 2.05 * radius
        if dz > h - radius:
            break
        out.append((spots[idx][0], spots[idx][1], dz))
    return out


def particle_radius_for(geometry: ObjectGeometry, n: int) -> float:
    """The grain radius for ``n`` particles in ``geometry``: :data:`PARTICLE_RADIUS`, or smaller
    (down to :data:`PARTICLE_RADIUS_MIN`, in 0.5 mm steps) when that many do not fit at full size."""
    radius = PARTICLE_RADIUS
    while radius > PARTICLE_RADIUS_MIN + 1e-9 and len(particle_layout(geometry, n, radius)) < n:
        radius -= 0.0005
    return max(radius, PARTICLE_RADIUS_MIN)


def particle_layer(inner_radius: float, particle_radius: float) -> list[tuple[float, float]]:
    """Centres (x, y) of one layer of particles in a round container of ``inner_radius`` [m].

    Two packings are tried and the fuller one kept: a centre with rings around it (wide
    containers), and one ring against the wall with none in the middle (narrow ones: five
    2 cm grains around the wall of the 6.6 cm wide can, where a centred packing fits one).
    Neighbours keep about a 2.5 % gap so that the particles start without overlap.
    """
    pr, gap = particle_radius, 1.025
    free = inner_radius - pr  # where a centre may lie
    if free < 0:
        return []
    centred = [(0.0, 0.0)]
    ring = 1
    while ring * 2 * gap * pr <= free:
        rad = ring * 2 * gap * pr
        k = int(2 * math.pi * rad / (2 * gap * pr))
        centred += _ring(rad, k)
        ring += 1
    walled: list[tuple[float, float]] = []
    if free >= gap * pr:
        k = int(math.pi / math.asin(min(1.0, gap * pr / free)))
        walled = _ring(free, k)
    return walled if len(walled) > len(centred) else centred


def _ring(radius: float, k: int) -> list[tuple[float, float]]:
    return [
        (radius * math.cos(2 * math.pi * i / k), radius * math.sin(2 * math.pi * i / k)) for i in range(k)
    ]
