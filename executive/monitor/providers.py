"""The predicate providers the executive plans and checks with (a stopgap, see below).

``domains``' ``robotAt`` provider names only the nearest *landmark*, yet its operators
let the planner ``move`` to a *placement* location (``fridge_shelf``, reached from the
landmark ``fridge``) and require ``(robotAt ?r fridge_shelf)`` to grasp there or to open
the door in front of it. Such a plan can never be confirmed: after the move, memory shows
``(robotAt robot fridge)``, the monitor sees the effect missing, and no plan reaches
anything behind the fridge door. Until ``domains`` settles it, the executive registers a
``robotAt`` that also holds for every placement reached from the landmark the robot
stands at, through the provider registry's documented replacement point, and uses the
same registry for planning and for its checks so the two never disagree.
"""

from __future__ import annotations

import logging
from collections.abc import Iterable
from dataclasses import dataclass

from domains.providers import ProviderRegistry, default_registry
from domains.providers.base import PredicateSignature, ProviderContext, distance_xy
from domains.providers.standard import STANDARD_SIGNATURES

__all__ = ["PlacementRobotAtProvider", "executive_registry"]

logger = logging.getLogger(__name__)


@dataclass(frozen=True)
class PlacementRobotAtProvider:
    """``robotAt(r, l)`` for the nearest landmark within range and every placement reached from it."""

    signature: PredicateSignature = STANDARD_SIGNATURES["robotAt"]

    def facts(self, context: ProviderContext) -> Iterable[tuple[str, ...]]:
        nav = context.prior.navigation
        landmarks = nav.landmarks()
        limit = context.config.robot_at_distance
        for agent in context.snapshot.agents.values():
            if agent.kind != "robot" or not landmarks:
                continue
            p = agent.pose.position
            best = min(landmarks, key=lambda n: distance_xy((n.x, n.y), (p[0], p[1])))
            if distance_xy((best.x, best.y), (p[0], p[1])) > limit:
                continue
            yield (agent.name, best.name)
            for node in nav.placements():
                if node.landmark == best.name and node.name != best.name:
                    yield (agent.name, node.name)


def executive_registry() -> ProviderRegistry:
    """``domains``' default providers with :class:`PlacementRobotAtProvider` for ``robotAt``."""
    registry = default_registry()
    registry.register(PlacementRobotAtProvider(), replace=True)
    return registry
