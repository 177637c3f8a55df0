"""Judging a grip and weighing with the wrist's force/torque sensor.

The gripper's own rule (:attr:`skills.interface.GripperReading.holding`) says that
*something* is between the pads. Which object that is, is what the robot reached for;
whether it is plausibly that object is what the wrist says: once the arm is still, a held
object of modelled mass m loads the wrist with about m g. A grip on nothing the fingers
could close around (a fold of a neighbour, the table's edge) carries far less or pushes
instead; a grip on the wrong, much heavier object carries far more.

A weight is the mean of several readings taken while the robot waits (one reading has
the sensor's noise, about 0.06 N per axis; 15 readings over 0.3 s bring it to about
0.015 N, a third of one 4.6 g grain's weight).
"""

from __future__ import annotations

import math
import statistics
from dataclasses import dataclass

from skills.errors import InvalidSkillInput
from skills.interface import RobotInterface

__all__ = ["GRAVITY", "LoadCheck", "Weight", "check_load", "weigh"]

#: [m/s^2]
GRAVITY = 9.81


@dataclass(frozen=True)
class Weight:
    """A weight measured at the wrist: the mean vertical load and its uncertainty.

    Attributes:
        load: [N] downward load on the hand (a held object of mass m: about m g).
        sigma: [N] standard error of the mean.
        samples: how many readings were averaged.
        tared: whether the sensor had been tared (else its bias is in ``load``).
    """

    load: float
    sigma: float
    samples: int
    tared: bool

    @property
    def mass(self) -> float:
        """[kg] the load as a mass."""
        return self.load / GRAVITY


def weigh(robot: RobotInterface, hand: str, seconds: float = 0.3, period: float = 0.02) -> Weight:
    """Weigh what ``hand`` carries: average the wrist's vertical load over ``seconds``.

    The robot waits meanwhile (physics goes on), so the caller holds the arm still.
    """
    if not (seconds > 0.0 and period > 0.0 and math.isfinite(seconds) and math.isfinite(period)):
        raise InvalidSkillInput(
            f"weigh needs positive finite seconds and period, got {seconds}, {period} "
            "(a state's 'weigh' or 'settle' input)"
        )
    loads: list[float] = []
    tared = True
    for _ in range(max(2, round(seconds / period))):
        robot.wait(period)
        reading = robot.wrist(hand)
        loads.append(-float(reading.force[2]))
        tared = tared and reading.tared
    sigma = statistics.stdev(loads) / math.sqrt(len(loads))
    return Weight(statistics.fmean(loads), sigma, len(loads), tared)


@dataclass(frozen=True)
class LoadCheck:
    """Whether a measured load fits an object's modelled mass, and why not."""

    fits: bool
    reason: str


def check_load(
    weight: Weight, mass: float, *, low: float = 0.5, high: float = 1.6, margin: float = 0.3
) -> LoadCheck:
    """Compare a weight with an object's modelled ``mass`` [kg].

    It fits when the load lies in ``[low * m g - margin, high * m g + margin]``: the
    margin [N] covers the sensor's tare error and the arm's last sway; the bounds cover a
    container's unknown contents (a can of corn weighs less once poured) and models that
    are a guess. An untared sensor cannot judge a weight; the check then says so and fits.
    """
    if not weight.tared:
        return LoadCheck(True, "the wrist sensor was not tared: the weight was not judged")
    expected = mass * GRAVITY
    lo, hi = low * expected - margin, high * expected + margin
    if weight.load < lo:
        return LoadCheck(
            False, f"the wrist carries {weight.load:.2f} N, less than {lo:.2f} N for {mass:.3f} kg"
        )
    if weight.load > hi:
        return LoadCheck(
            False, f"the wrist carries {weight.load:.2f} N, more than {hi:.2f} N for {mass:.3f} kg"
        )
    return LoadCheck(True, "")
