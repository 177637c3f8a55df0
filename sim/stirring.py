"""How much a stir moved the grains in a container: the world's own measure of ``mixed``.

A :class:`StirTracker` follows every grain (particle body) that lies inside one open
container, in the container's own frame, from when tracking starts: a stir moves grains
*relative to the bowl*, while carrying or pushing the bowl moves them with it and counts
for nothing. Each tick adds the grain's displacement in the container's frame to its path;
a grain counts as *moved* when its net displacement from where it was first seen inside
reaches :data:`STIR_MOVED`.

The world observing itself, like ground truth: the robot's side never reads it (``mixed``
is unobservable to the robot). Ground truth reports each tracker's figures.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from knowledge.geometry import FloatArray
from sim.errors import SceneError
from sim.world import CONTROL_DT, KitchenWorld

__all__ = ["STIR_MOVED", "StirTracker", "stir_trackers", "track_stirring"]

#: [m] net displacement relative to the container for a grain to count as moved: a grain's
#: radius (about 1 cm); settling after a pour shifts grains by a few millimetres
STIR_MOVED = 0.01
_KEY = "stir:"


@dataclass
class StirTracker:
    """The grains inside ``container`` and how far each moved relative to it."""

    container: str
    start: dict[int, FloatArray] = field(default_factory=dict)
    last: dict[int, FloatArray] = field(default_factory=dict)
    path: dict[int, float] = field(default_factory=dict)

    @property
    def grains(self) -> int:
        """Grains inside the container now."""
        return len(self.last)

    @property
    def moved_share(self) -> float:
        """Share of the grains inside now that moved at least :data:`STIR_MOVED` relative to it."""
        if not self.last:
            return 0.0
        moved = sum(1 for b, p in self.last.items() if float(np.linalg.norm(p - self.start[b])) >= STIR_MOVED)
        return moved / len(self.last)

    @property
    def mean_path(self) -> float:
        """Mean path [m] the grains inside now travelled relative to the container."""
        return sum(self.path[b] for b in self.last) / len(self.last) if self.last else 0.0

    def tick(self, world: KitchenWorld) -> None:
        """Follow every grain inside the container one tick further."""
        info = world.objects[self.container]
        d = world.data
        centre = np.array(d.xpos[info.body_id])
        rot = np.array(d.xmat[info.body_id]).reshape(3, 3)
        r, h = info.geometry.dims[0], info.geometry.dims[1]
        for source in world.objects.values():
            for bid in source.particle_body_ids:
                local = rot.T @ (np.array(d.xpos[bid]) - centre)
                # the same volume ground truth's particles_inside counts as inside
                if not (math.hypot(local[0], local[1]) < r and -h < local[2] < h + 0.01):
                    self.last.pop(bid, None)
                    continue
                before = self.last.get(bid)
                if before is None:
                    self.start[bid] = local
                    self.path[bid] = 0.0
                else:
                    self.path[bid] += float(np.linalg.norm(local - before))
                self.last[bid] = local


@dataclass(frozen=True)
class _Registered:
    """A tracker in ``world.measures`` with the remover of its ticker."""

    tracker: StirTracker
    stop: Callable[[], None]


def track_stirring(world: KitchenWorld, container: str) -> StirTracker:
    """Start following the grains in the open container ``container`` (anew, if it was followed).

    Raises:
        SceneError: ``container`` is not an open container.
        UnknownSimEntity: there is no such object.
    """
    info = world.object_info(container)
    if not info.geometry.is_open_container:
        raise SceneError(f"{container!r} is a {info.class_name}, not an open container: it holds no grains")
    old = world.measures.pop(_KEY + container, None)
    if isinstance(old, _Registered):
        old.stop()
    tracker = StirTracker(container)
    tracker.tick(world)
    stop = world.add_ticker(tracker.tick, CONTROL_DT, _KEY + container)
    world.measures[_KEY + container] = _Registered(tracker, stop)
    return tracker


def stir_trackers(world: KitchenWorld) -> dict[str, StirTracker]:
    """The stir trackers running on ``world`` since its last reset, by container."""
    return {
        key[len(_KEY) :]: value.tracker
        for key, value in world.measures.items()
        if key.startswith(_KEY) and isinstance(value, _Registered)
    }
