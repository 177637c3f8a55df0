"""Hypothesis-aware action costs: prefer objects the robot has seen over guesses.

The dissertation treated a location hypothesis like a seen object. Here acting on a
hypothesis costs extra, growing as its existence certainty ``p`` falls: the expected
number of extra attempts until the object is found is ``(1 - p) / p`` (a geometric
model), so the penalty is ``weight * (1 - p) / p`` in tenths of a unit operator cost
(Fast Downward needs integer costs; operator base costs are scaled by 10 as well).
"""

from __future__ import annotations

import math

__all__ = ["MAX_PENALTY", "PENALTY_WEIGHT", "hypothesis_penalty", "instance_cost"]

#: penalty, in base-cost units, of one expected failed attempt
PENALTY_WEIGHT = 3.0
#: cap [tenths of a unit cost], so a near-zero certainty does not overflow the planner
MAX_PENALTY = 10_000


def instance_cost(existence: float, weight: float = PENALTY_WEIGHT) -> float:
    """Extra cost [unit operator costs] of acting on an instance with this existence certainty."""
    p = min(max(existence, 1e-6), 1.0)
    return weight * (1.0 - p) / p


def hypothesis_penalty(existence: float, weight: float = PENALTY_WEIGHT) -> int:
    """:func:`instance_cost` in the planner's integer units (tenths), capped at :data:`MAX_PENALTY`."""
    value = instance_cost(existence, weight) * 10.0
    return int(min(MAX_PENALTY, math.ceil(value)))
