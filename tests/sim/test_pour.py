"""Tilting the corn can over the salad bowl pours particles into it; how the grains are sized and laid out."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from knowledge.scenario import load_scenario_text
from sim.errors import SceneError
from sim.ground_truth import particles_inside
from sim.objects import PARTICLE_RADIUS, PARTICLE_RADIUS_MIN, WALL, ObjectGeometry
from sim.particles import particle_layer, particle_layout, particle_radius_for
from sim.scene import build_world
from sim.session import Simulation

CORN_ON_COUNTER = """
scenario: corn_on_counter
extends: dinner
world:
  objects:
    - {name: corn, on: counter, xy: [2.2, 2.0], particles: 12}
"""
OIL_ON_COUNTER = """
scenario: oil_on_counter
extends: dinner
world:
  objects:
    - {name: oil, on: counter, xy: [2.2, 2.0], particles: 8}
"""


def test_tilting_corn_over_the_bowl_moves_particles_into_it() -> None:
    sim = Simulation.from_world(load_scenario_text(CORN_ON_COUNTER).world)
    assert sim.truth().objects["salad_bowl"].contains == ()
    assert particles_inside(sim.world, "corn") == {"corn": 12}
    assert sim.control.move_base(2.0, 1.25, 1.5708).success
    assert sim.manipulation.pick("right_hand", sim.world.object_position("corn")).success
    # carried upright, nothing spills
    assert particles_inside(sim.world, "corn")["corn"] >= 11
    bowl = sim.world.object_position("salad_bowl")
    assert sim.manipulation.pour("right_hand", bowl + np.array([0.0, 0.0, 0.1]), mouth=0.04).success
    sim.world.step(1.0)
    poured = particles_inside(sim.world, "salad_bowl").get("corn", 0)
    assert poured >= 10  # >= 80 % of the 12 grains, by physics
    assert "corn" in sim.truth().objects["salad_bowl"].contains
    assert particles_inside(sim.world, "corn").get("corn", 0) <= 12 - poured
    # real bodies that fell: every poured grain is a free body resting in the bowl, lower than the rim
    bowl = sim.world.object_info("salad_bowl")
    bowl_top = sim.world.object_position("salad_bowl")[2] + bowl.geometry.dims[1]
    low = [sim.world.data.xpos[b][2] < bowl_top for b in sim.world.objects["corn"].particle_body_ids]
    assert sum(low) >= poured


def test_pouring_oil_from_the_tall_bottle() -> None:
    sim = Simulation.from_world(load_scenario_text(OIL_ON_COUNTER).world)
    assert sim.control.move_base(2.0, 1.25, 1.5708).success
    assert sim.manipulation.pick("right_hand", sim.world.object_position("oil")).success
    bowl = sim.world.object_position("salad_bowl")
    half = sim.world.object_info("salad_bowl").geometry.rest_half_height()
    rim = bowl + np.array([0.0, 0.0, half - 0.01])
    assert sim.manipulation.pour("right_hand", rim, mouth=0.115).success
    sim.world.step(1.0)
    assert particles_inside(sim.world, "salad_bowl").get("oil", 0) >= 7
    assert "oil" in sim.truth().objects["salad_bowl"].contains


def test_grains_are_full_size_when_they_fit_and_smaller_when_not() -> None:
    can = ObjectGeometry("open_cylinder", (0.037, 0.055), 0.4)
    assert particle_radius_for(can, 12) == PARTICLE_RADIUS
    small = particle_radius_for(can, 24)
    assert PARTICLE_RADIUS_MIN <= small < PARTICLE_RADIUS
    assert len(particle_layout(can, 24, small)) == 24
    assert len(particle_layout(can, 24, PARTICLE_RADIUS)) < 24


def test_too_many_particles_is_a_scene_error() -> None:
    text = CORN_ON_COUNTER.replace("particles: 12", "particles: 400")
    with pytest.raises(SceneError, match="400 particles do not fit"):
        build_world(load_scenario_text(text).world)


def test_particle_contacts_are_frictionless_single_rows() -> None:
    """Every contact of a grain, with the can's walls too, takes the grain's condim 1."""
    sim = Simulation.from_world(load_scenario_text(CORN_ON_COUNTER).world)
    m, d = sim.world.model, sim.world.data
    grains = {int(m.body_geomadr[b]) for b in sim.world.objects["corn"].particle_body_ids}
    sim.world.step(0.1)
    mujoco.mj_forward(m, d)
    touching = [c for c in d.contact[: d.ncon] if c.geom[0] in grains or c.geom[1] in grains]
    assert touching  # the grains rest on the can's bottom and against its walls
    assert all(c.dim == 1 for c in touching)


def _geom_names_in_contact(sim: Simulation) -> list[tuple[str, str]]:
    m, d = sim.world.model, sim.world.data
    mujoco.mj_forward(m, d)

    def name(g: int) -> str:  # a grain's one geom is unnamed: its body's name
        return m.geom(g).name or m.body(int(m.geom_bodyid[g])).name

    return [(name(int(c.geom[0])), name(int(c.geom[1]))) for c in d.contact[: d.ncon]]


def test_a_held_can_is_gripped_by_its_shell_while_its_grains_meet_only_its_walls() -> None:
    """The fingers, the counter and the grains each touch the layer of the can meant for
    them: pads and supports its one solid shell (two contact points a pad, not four per
    wall box), grains its walls and bottom. A grain that met the shell would be pushed out
    of the can; a pad that met the walls would be the twelve-box grip again."""
    sim = Simulation.from_world(load_scenario_text(CORN_ON_COUNTER).world)
    grains = {f"corn_p{i}_geom" for i in range(12)}
    inner = {f"corn_wall{i}" for i in range(12)} | {"corn_geom"}
    standing = _geom_names_in_contact(sim)
    assert any("corn_shell" in pair and "counter_top" in pair for pair in standing), standing
    assert sim.control.move_base(2.0, 1.25, 1.5708).success
    assert sim.manipulation.pick("right_hand", sim.world.object_position("corn")).success
    held = _geom_names_in_contact(sim)
    pads = [pair for pair in held if any(name.endswith("_pad") for name in pair)]
    assert pads and all("corn_shell" in pair for pair in pads), pads
    for a, b in standing + held:
        if a in inner or b in inner:  # the inner layer meets grains and nothing else
            assert (a if b in inner else b) in grains, (a, b)
        assert not ({a, b} & grains and {a, b} & {"corn_shell"}), (a, b)
    assert any({a, b} & grains and {a, b} & inner for a, b in held)
    assert particles_inside(sim.world, "corn")["corn"] == 12


def test_a_wide_bowl_has_no_shell_its_rim_grasp_takes_the_walls() -> None:
    sim = Simulation.from_world(load_scenario_text(CORN_ON_COUNTER).world)
    m = sim.world.model
    names = {m.geom(g).name for g in range(m.ngeom)}
    assert "salad_bowl_shell" not in names and "corn_shell" in names and "oil_shell" in names
    wall = m.geom("salad_bowl_wall0")
    pad = m.geom("right_hand_finger_a_pad")
    assert int(wall.contype[0]) & int(pad.conaffinity[0]) or int(pad.contype[0]) & int(wall.conaffinity[0])


@given(
    inner=st.floats(min_value=0.004, max_value=0.13),
    radius=st.floats(min_value=0.005, max_value=0.012),
)
def test_a_layer_of_grains_never_overlaps_nor_leaves_the_container(inner: float, radius: float) -> None:
    spots = np.array(particle_layer(inner, radius))
    if inner < radius:
        assert len(spots) == 0
        return
    assert len(spots) >= 1
    assert np.all(np.linalg.norm(spots, axis=1) <= inner - radius + 1e-9)
    gaps = np.linalg.norm(spots[:, None, :] - spots[None, :, :], axis=2)
    np.fill_diagonal(gaps, np.inf)
    assert gaps.min() >= 2 * radius


def test_layout_stays_inside_the_walls() -> None:
    can = ObjectGeometry("open_cylinder", (0.037, 0.055), 0.4)
    for x, y, z in particle_layout(can, 12, PARTICLE_RADIUS):
        assert np.hypot(x, y) + PARTICLE_RADIUS <= can.dims[0] - 2 * WALL
        assert -can.dims[1] + 2 * WALL + PARTICLE_RADIUS <= z <= can.dims[1] - PARTICLE_RADIUS
