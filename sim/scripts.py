"""Scripted robot runs used by the tests, the benchmark and ``taskexec sim render --video``.

Scripts take their targets the way a skill would: the object's position from a look of
the perception (not from ground truth), the placement from the location's region.
"""

from __future__ import annotations

import logging

import numpy as np

from sim.control import MotionResult
from sim.errors import SimError
from sim.session import Simulation

__all__ = ["go_to", "perceived_position", "pick_and_place"]

logger = logging.getLogger(__name__)


def go_to(sim: Simulation, location: str) -> MotionResult:
    """Drive the base to a landmark's stand pose."""
    loc = sim.world.world.location(location)
    if loc.stand_at is None:
        loc = sim.world.world.location(loc.landmark)
    assert loc.stand_at is not None
    x, y, yaw = loc.stand_at
    return sim.control.move_base(x, y, yaw)


def perceived_position(sim: Simulation, name: str, looks: int = 5) -> np.ndarray:
    """Look toward where ``name`` is believed and average a few detections of it."""
    found = []
    for _ in range(looks):
        found += [d.pose.position for d in sim.perception.look() if d.truth_name == name]
        sim.world.step(0.1)
    if not found:
        raise SimError(f"{name!r} was not seen from where the robot stands")
    return np.mean(np.array(found), axis=0)


def pick_and_place(
    sim: Simulation, name: str, hand: str, source: str, target: str
) -> tuple[MotionResult, ...]:
    """Go to ``source``, look, pick ``name`` with ``hand``, go to ``target``'s landmark, place it there."""
    results = [go_to(sim, source)]
    region = sim.world.region(source)
    sim.control.look_at((*region.center[:2], region.center[2] - region.half_extents[2]))
    position = perceived_position(sim, name)
    results.append(sim.manipulation.pick(hand, position))
    if not results[-1].success:
        return tuple(results)
    results.append(go_to(sim, target))
    goal = sim.world.region(target)
    half = sim.world.object_info(name).geometry.rest_half_height()
    top = goal.center[2] - goal.half_extents[2] + 0.02
    results.append(sim.manipulation.place(hand, (goal.center[0], goal.center[1], top + half)))
    return tuple(results)
