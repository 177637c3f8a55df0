"""The person's side of a hand-over: a hand slid under what the robot holds out to them.

This is the world acting (the simulated person watching the robot), not the robot: it
may read the world's truth (where the robot's hands are, whether they grip, which object
is near), and it never writes the robot's memory.
"""

from __future__ import annotations

import math
from typing import Any

import mujoco
import numpy as np

from sim.control import RobotControl
from sim.human import SimHuman
from sim.robot import HANDS
from sim.world import KitchenWorld

__all__ = ["PersonTakesOffers"]


#: [m] the cradle's walls rise this far above its hand body's origin (sim/world.py builds them)
CRADLE_WALL_TOP = 0.05
#: [m] the cradle's walls stand this far from its centre, and are this thick (sim/world.py)
CRADLE_WALL_RADIUS = 0.085
CRADLE_WALL_THICKNESS = 0.012
#: [m] kept between the walls' tops and the robot's hand above them
WALL_CLEARANCE = 0.008


class PersonTakesOffers:
    """Reacts, ticker by ticker, to an object held out near the person's reach point.

    Args:
        world: the world.
        control: the robot's controller, read for where its hands are and whether they grip.
        human: the person, whose hand it moves.
        config: the reaction's distances and rates (:class:`sim.robot_interface.SimRobotConfig`).
    """

    def __init__(self, world: KitchenWorld, control: RobotControl, human: SimHuman, config: Any) -> None:
        self.world = world
        self.control = control
        self.human = human
        self.config = config
        self._human_target: np.ndarray | None = None
        self._offer_seen: dict[str, np.ndarray] = {}  # where each holding hand was at the last look
        self._geoms: dict[str, np.ndarray] = {}

    def _hand_geoms(self, hand: str) -> np.ndarray:
        """The geoms of the robot's ``hand``: the bodies named after it (palm, fingers, pads)."""
        if hand not in self._geoms:
            m = self.world.model
            self._geoms[hand] = np.array(
                [g for g in range(m.ngeom) if m.body(int(m.geom_bodyid[g])).name.startswith(hand)],
                dtype=np.int64,
            )
        return self._geoms[hand]

    def _lowest_hand_point(self, hand: str, centre: np.ndarray) -> float:
        """[m] the lowest point of the robot's ``hand`` over the ring of the cradle's walls
        centred at ``centre`` (each geom's axis-aligned box; a bounding sphere where the geom
        is no box); inf if none. Fingers inside the ring, around the object, are not in the
        walls' way: the palm stops under the object's bottom."""
        d, m = self.world.data, self.world.model
        geoms = self._hand_geoms(hand)
        pos = np.asarray(d.geom_xpos[geoms])
        half = np.repeat(np.asarray(m.geom_rbound[geoms])[:, None], 3, axis=1)
        boxes = np.asarray(m.geom_type[geoms]) == mujoco.mjtGeom.mjGEOM_BOX
        if np.any(boxes):
            rot = np.asarray(d.geom_xmat[geoms[boxes]]).reshape(-1, 3, 3)
            half[boxes] = np.einsum("nij,nj->ni", np.abs(rot), np.asarray(m.geom_size[geoms[boxes]]))
        rel = pos[:, :2] - centre[:2]
        nearest = np.linalg.norm(np.maximum(np.abs(rel) - half[:, :2], 0.0), axis=1)
        farthest = np.linalg.norm(np.abs(rel) + half[:, :2], axis=1)
        ring = (CRADLE_WALL_RADIUS - CRADLE_WALL_THICKNESS, CRADLE_WALL_RADIUS + CRADLE_WALL_THICKNESS)
        over = (nearest <= ring[1]) & (farthest >= ring[0])
        if not np.any(over):
            return math.inf
        return float(np.min(pos[over, 2] - half[over, 2]))

    def react(self, _world: KitchenWorld) -> None:
        """The person puts a hand under an object the robot holds out near them, and keeps it there.

        The person waits until the offer is held still, then slides the palm in from below
        (:attr:`sim.robot_interface.SimRobotConfig.palm_below`): a palm that chased a carton still moving in,
        at the height of its bottom, struck its side and tipped it out of the fingers.
        """
        point = self.human.handover_point()
        offered = False
        for hand in HANDS:
            pos, _ = self.control.hand_pose(hand)
            # the distance first: whether the fingers hold goes through every contact, and this
            # ticker runs at 10 Hz through every skill (a quarter of a pour's ticker time)
            if float(np.linalg.norm(pos[:2] - point[:2])) > self.config.handover_radius:
                continue
            if not self.control.gripper(hand).holding:
                continue
            last = self._offer_seen.get(hand)
            self._offer_seen[hand] = np.array(pos)
            if self._human_target is None and (
                last is None or float(np.linalg.norm(pos - last)) > self.config.offer_still
            ):
                offered = True  # still coming: the person waits until it is held out still
                continue
            held = [
                n
                for n in self.world.objects
                if float(np.linalg.norm(self.world.object_position(n) - pos)) < self.config.held_radius
            ]
            if not held:
                continue
            offered = True
            obj = self.world.object_info(held[0])
            # under its lowest point as it hangs now: a carton tipped 6 degrees in the fingers
            # reaches 4 mm lower than upright, and the rising palm pushed it out of the grip
            quat = self.world.data.xquat[obj.body_id]
            under = self.world.object_position(held[0]) - np.array(
                [0.0, 0.0, obj.geometry.half_height(quat) + 0.007]
            )
            if self._human_target is not None:
                # Never raise a palm already offered: pressing up under the object lifts it,
                # the object rises, a palm that followed it would push it out of the fingers.
                under[2] = min(under[2], float(self._human_target[2]))
            # The cradle's walls stay under the robot's hand: rising against its palm or a
            # finger, they lifted the hand and pushed the cup out of its fingers. A palm
            # kept lower than the object's bottom lets it drop that little on the release.
            under[2] = min(under[2], self._lowest_hand_point(hand, under) - CRADLE_WALL_TOP - WALL_CLEARANCE)
            if (
                self._human_target is None
                or float(np.linalg.norm(self._human_target - under)) > self.config.hand_settled
            ):
                below = self.config.palm_below if self._human_target is None else 0.0
                self._human_target = under
                self.human.move_hand(under, below=below)
        if not offered:
            self._human_target = None  # the next offer is met afresh, at its own height
            self._offer_seen.clear()
