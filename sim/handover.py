"""The person's side of a hand-over: a hand slid under what the robot holds out to them.

This is the world acting (the simulated person watching the robot), not the robot: it
may read the world's truth (where the robot's hands are, whether they grip, which object
is near), and it never writes the robot's memory.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from sim.control import RobotControl
from sim.human import SimHuman
from sim.robot import HANDS
from sim.world import KitchenWorld

__all__ = ["PersonTakesOffers"]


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
            if self.human.gripping is not None:
                continue  # the fingers have closed: the hand stays where it holds the object
            obj = self.world.object_info(held[0])
            # under its lowest point as it hangs now: an object tipped a few degrees in the
            # fingers reaches lower than upright, and a palm rising to the upright bottom would
            # push it out of the grip
            quat = self.world.data.xquat[obj.body_id]
            under = self.world.object_position(held[0]) - np.array(
                [0.0, 0.0, obj.geometry.half_height(quat) + 0.007]
            )
            if self._human_target is not None:
                # Never raise a palm already offered: pressing up under the object lifts it,
                # the object rises, a palm that followed it would push it out of the fingers.
                under[2] = min(under[2], float(self._human_target[2]))
            if (
                self._human_target is None
                or float(np.linalg.norm(self._human_target - under)) > self.config.hand_settled
            ):
                below = self.config.palm_below if self._human_target is None else 0.0
                self._human_target = under
                self.human.move_hand(under, below=below)
            self.human.reach_for(held[0])
        if not offered:
            self._human_target = None  # the next offer is met afresh, at its own height
            self._offer_seen.clear()
