"""Tilting the corn can over the salad bowl pours particles into it."""

from __future__ import annotations

import numpy as np

from knowledge.scenario import load_scenario_text
from sim.ground_truth import particles_inside
from sim.session import Simulation

CORN_ON_COUNTER = """
scenario: corn_on_counter
extends: dinner
world:
  objects:
    - {name: corn, on: counter, xy: [2.2, 2.0]}
"""


def test_tilting_corn_over_the_bowl_moves_particles_into_it() -> None:
    sim = Simulation.from_world(load_scenario_text(CORN_ON_COUNTER).world)
    assert sim.truth().objects["salad_bowl"].contains == ()
    assert particles_inside(sim.world, "corn") == {"corn": 24}
    assert sim.control.move_base(2.0, 1.25, 1.5708).success
    assert sim.manipulation.pick("right_hand", sim.world.object_position("corn")).success
    # carried upright, nothing spills
    assert particles_inside(sim.world, "corn")["corn"] >= 22
    bowl = sim.world.object_position("salad_bowl")
    assert sim.manipulation.pour("right_hand", bowl + np.array([0.0, 0.0, 0.1]), mouth=0.04).success
    sim.world.step(1.0)
    poured = particles_inside(sim.world, "salad_bowl").get("corn", 0)
    assert poured >= 5
    assert "corn" in sim.truth().objects["salad_bowl"].contains
    assert particles_inside(sim.world, "corn").get("corn", 0) < 24 - poured + 1


def test_pouring_oil_from_the_tall_bottle() -> None:
    sim = Simulation.from_world(load_scenario_text(CORN_ON_COUNTER.replace("corn", "oil")).world)
    assert sim.control.move_base(2.0, 1.25, 1.5708).success
    assert sim.manipulation.pick("right_hand", sim.world.object_position("oil")).success
    bowl = sim.world.object_position("salad_bowl")
    half = sim.world.object_info("salad_bowl").geometry.rest_half_height()
    rim = bowl + np.array([0.0, 0.0, half - 0.01])
    assert sim.manipulation.pour("right_hand", rim, mouth=0.115).success
    sim.world.step(1.0)
    assert particles_inside(sim.world, "salad_bowl").get("oil", 0) >= 8
    assert "oil" in sim.truth().objects["salad_bowl"].contains
