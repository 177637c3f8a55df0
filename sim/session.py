"""One simulated run: the world with its robot control, manipulation, perception, human and faults.

Bundles the parts that share the world's tickers and seeded generator, so that a caller
(the executive, a test, the benchmark) builds them once and returns to a clean, seeded
start with :meth:`Simulation.reset` — rebuilding the model would cost far more.
"""

from __future__ import annotations

import logging
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from knowledge.scenario.model import WorldSpec
from sim.control import RobotControl
from sim.faults import FaultInjector
from sim.ground_truth import GroundTruth, ground_truth
from sim.human import Responder, SimHuman
from sim.localization import Localizer
from sim.motions import Manipulation
from sim.objects import ObjectGeometry
from sim.observations import PerceptionConfig
from sim.perception import Perception
from sim.scene import build_world
from sim.world import KitchenWorld

__all__ = ["Simulation"]

logger = logging.getLogger(__name__)


class Simulation:
    """World + control + manipulation + perception + human + fault injector."""

    def __init__(
        self,
        world: KitchenWorld,
        *,
        seed: int = 0,
        perception: PerceptionConfig | None = None,
        responder: Responder | None = None,
    ) -> None:
        self.world = world
        self.world.reset(seed)
        self.control = RobotControl(world)
        self.manipulation = Manipulation(self.control)
        localizer = Localizer(world, world.world, rng=np.random.default_rng([seed, 20]))
        self.perception = Perception(world, perception, localizer=localizer)
        humans = [a.name for a in world.world.agents if a.kind == "human"]
        self.human = SimHuman(world, humans[0], responder) if humans else None
        self.faults = FaultInjector(world, control=self.control, perception=self.perception, human=self.human)

    @classmethod
    def from_world(
        cls,
        spec: WorldSpec,
        *,
        geometry: Mapping[str, ObjectGeometry] | None = None,
        seed: int = 0,
        perception: PerceptionConfig | None = None,
        responder: Responder | None = None,
    ) -> Simulation:
        """Build the world from a scenario's world part."""
        return cls(
            build_world(spec, geometry=geometry), seed=seed, perception=perception, responder=responder
        )

    @classmethod
    def from_scenario(cls, scenario: str | Path = "dinner", **kwargs: object) -> Simulation:
        """Load a scenario (shipped name or file) and build its simulation."""
        from knowledge.scenario import load_scenario

        return cls.from_world(load_scenario(scenario).world, **kwargs)  # type: ignore[arg-type]

    def reset(self, seed: int = 0) -> None:
        """Back to the initial state with a new seed; every part is re-registered on the world."""
        self.world.reset(seed)
        self.control.reattach()
        self.perception.rng = self.world.rng
        self.perception.faults.blind_until = -1.0
        self.perception.faults.miss_next.clear()
        self.perception.faults.miss_all_next = False
        self.perception.history.clear()
        self.perception.localizer.reset(np.random.default_rng([seed, 20]))
        self.perception.identities.clear()
        if self.human is not None:
            self.human.reattach()
            self.human.questions.clear()
        self.faults.pending.clear()
        self.faults.fired.clear()
        self.faults.reattach()

    def truth(self) -> GroundTruth:
        """Ground truth now."""
        return ground_truth(self.world)
