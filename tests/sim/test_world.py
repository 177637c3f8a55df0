"""Scene building: every shipped scenario compiles, names are kept, variants and bad input."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from knowledge.prior.object_models import ObjectModelLibrary
from knowledge.scenario import load_scenario, load_scenario_text, shipped_scenarios
from sim.errors import SceneError, UnknownSimEntity
from sim.scene import build_world
from sim.world import KitchenWorld


@pytest.mark.parametrize("name", shipped_scenarios())
def test_every_shipped_scenario_compiles(name: str) -> None:
    scenario = load_scenario(name)
    world = build_world(scenario.world)
    assert set(world.objects) == {o.name for o in scenario.world.objects}
    assert set(world.doors) == {d.name for d in scenario.world.doors}
    for door in scenario.world.doors:
        assert (world.door_angle(door.name) > 0.3) == door.open


def test_what_stands_on_the_floor_is_where_the_map_says(kitchen_world) -> None:  # type: ignore[no-untyped-def]
    """The map's floor footprints (what the base keeps clear of) are the simulator's bodies: a
    table's four legs, a sideboard's whole box; every other geom of a table is above the base."""
    from knowledge.scenario.model import floor_footprints, stands_on_legs

    world = kitchen_world.world
    m, d = world.model, world.data
    tables = [f for f in world.world.furniture if stands_on_legs(f) and not f.movable]
    assert tables
    for f in tables:
        leg_geoms = [
            g
            for g in range(m.ngeom)
            if (mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_GEOM, g) or "").startswith(f"{f.name}_leg")
        ]
        legs = sorted(tuple(round(float(v), 4) for v in d.geom_xpos[g][:2]) for g in leg_geoms)
        feet = floor_footprints(f)
        assert legs == sorted((round(c[0], 4), round(c[1], 4)) for c, _, _ in feet)
        assert {round(float(m.geom_size[g][0]), 4) for g in leg_geoms} == {round(h[0], 4) for _, _, h in feet}
        top = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, f"{f.name}_top")
        assert float(d.geom_xpos[top][2] - m.geom_size[top][2]) > 0.5  # the base (31 cm) fits under it
    sideboard = next(f for f in world.world.furniture if f.name == "sideboard")
    assert floor_footprints(sideboard) == ((sideboard.position, sideboard.yaw, (0.7, 0.25)),)


def test_dinner_scene_has_the_fixed_names(kitchen_world) -> None:  # type: ignore[no-untyped-def]
    world = kitchen_world.world
    m = world.model
    for body in ("robot", "left_hand", "right_hand", "human_hand", "fridge_door", "chair", "green_cup"):
        assert mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, body) >= 0, body
    assert mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_CAMERA, "head_camera") >= 0
    assert mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "fridge_door_handle") >= 0
    assert {
        "fridge_shelf",
        "sideboard",
        "counter",
        "dining_table",
        "placesetting_1",
        "placesetting_2",
    } <= set(world.regions)
    assert set(world.surfaces.values()) == {"fridge_shelf", "sideboard", "counter", "dining_table"}
    wanted = {o.name: o.particles for o in load_scenario("dinner").world.objects if o.particles}
    assert set(wanted) == {"corn", "oil"}
    for name, count in wanted.items():
        assert len(world.objects[name].particle_body_ids) == count


def test_grains_slide_and_travel_with_their_container(kitchen) -> None:  # type: ignore[no-untyped-def]
    """A grain has three sliding dofs whose positions are its world coordinates (a frictionless
    sphere never turns, so a free joint's other three would only cost), and a container moved
    kinematically takes its grains along."""
    world = kitchen.world
    m, d = world.model, world.data
    corn = world.objects["corn"]
    for bid, adr in zip(corn.particle_body_ids, corn.particle_qpos_adrs, strict=True):
        assert int(m.body_dofnum[bid]) == 3
        slide = int(mujoco.mjtJoint.mjJNT_SLIDE)
        assert {int(m.jnt_type[m.body_jntadr[bid] + k]) for k in range(3)} == {slide}
        assert np.allclose(d.qpos[adr : adr + 3], d.xpos[bid], atol=1e-9)
    before = world.object_position("corn")
    grains = np.array([d.xpos[b] for b in corn.particle_body_ids])
    shift = np.array([0.0, -0.1, 0.0])
    world.set_object_pose("corn", (before + shift).tolist())
    moved = np.array([d.xpos[b] for b in corn.particle_body_ids])
    assert np.allclose(moved - grains, shift, atol=1e-9)


def test_objects_rest_on_their_support_at_real_sizes(kitchen) -> None:  # type: ignore[no-untyped-def]
    world = kitchen.world
    scenario = load_scenario("dinner")
    for obj in scenario.world.objects:
        pos = world.object_position(obj.name)
        height = scenario.support_height(obj.on)
        half = world.objects[obj.name].geometry.rest_half_height()
        assert pos[2] == pytest.approx(height + half, abs=0.01), obj.name
        assert pos[:2] == pytest.approx(obj.xy, abs=0.01), obj.name
    # a cup is 8 cm wide and about a quarter kilogram
    cup = world.objects["green_cup"].geometry
    assert cup.radius == pytest.approx(0.04, abs=0.01)
    assert 0.15 < cup.mass < 0.5


def test_a_nudged_whisk_rolls_to_a_stop_on_the_counter(kitchen) -> None:  # type: ignore[no-untyped-def]
    """The whisk lies on its round side. Set rolling at 0.3 m/s (what a withdrawing finger gave
    it) it stops within a few centimetres; without rolling friction it rolled on, 30 cm to the
    counter's end and off it."""
    world = kitchen.world
    d = world.data
    info = world.objects["whisk"]
    assert info.geometry.rolls
    start = world.object_position("whisk").copy()
    rot = d.xmat[info.body_id].reshape(3, 3)
    up = np.array([0.0, 0.0, 1.0])
    along = np.cross(up, rot[:, 2])  # across the whisk's axis, on the counter
    velocity = -0.3 * along / np.linalg.norm(along)
    spin = np.cross(up, velocity) / info.geometry.radius  # rolling, not sliding
    d.qvel[info.dof_adr : info.dof_adr + 3] = velocity
    d.qvel[info.dof_adr + 3 : info.dof_adr + 6] = rot.T @ spin  # a free joint's spin is in body axes
    world.step(2.0)
    moved = world.object_position("whisk") - start
    assert float(np.linalg.norm(moved[:2])) < 0.05, moved
    assert abs(float(moved[2])) < 0.005  # still on the counter


def test_only_round_objects_on_their_side_get_rolling_friction(kitchen) -> None:  # type: ignore[no-untyped-def]
    world = kitchen.world
    m = world.model
    rolling = {name for name, info in world.objects.items() if info.geometry.rolls}
    assert rolling == {"whisk"}
    assert int(m.geom("whisk_geom").condim[0]) == 6
    assert int(m.geom("green_cup_geom").condim[0]) == 4  # a standing cup does not roll


def test_the_chair_is_movable_and_the_fridge_door_hinged(kitchen) -> None:  # type: ignore[no-untyped-def]
    world = kitchen.world
    m = world.model
    chair = world.body_id("chair")
    assert m.jnt_type[m.body_jntadr[chair]] == mujoco.mjtJoint.mjJNT_FREE
    door = world.door_info("fridge_door")
    assert m.jnt_type[door.joint_id] == mujoco.mjtJoint.mjJNT_HINGE
    assert world.door_angle("fridge_door") == pytest.approx(0.0, abs=1e-3)


def test_a_variant_is_a_few_lines_of_yaml() -> None:
    scenario = load_scenario_text(
        """
scenario: variant
extends: dinner
remove:
  objects: [green_cup]
world:
  objects:
    - {name: red_cup, on: counter, xy: [1.3, 2.0]}
    - {name: extra_cup, class: cup, on: dining_table, xy: [0.9, -1.2]}
"""
    )
    world = build_world(scenario.world)
    assert "green_cup" not in world.objects
    assert world.object_position("red_cup")[:2] == pytest.approx((1.3, 2.0), abs=0.01)
    assert world.object_position("extra_cup")[2] == pytest.approx(0.75 + 0.05, abs=0.01)


def test_reset_returns_to_the_initial_state(tiny_world: KitchenWorld) -> None:
    start = tiny_world.data.qpos.copy()
    tiny_world.set_object_pose("cup", (0.3, 0.1, 0.8))
    tiny_world.step(0.5)
    assert not np.allclose(tiny_world.data.qpos, start)
    tiny_world.reset(3)
    assert np.array_equal(tiny_world.data.qpos, start)
    assert tiny_world.time == 0.0


def test_unknown_class_is_a_scene_error_naming_the_object() -> None:
    from dataclasses import replace

    from tests.sim.conftest import tiny_world_spec

    spec = tiny_world_spec()
    bad = replace(spec, objects=(replace(spec.objects[0], class_name="teapot_of_doom"),))
    with pytest.raises(SceneError, match=r"'cup'.*teapot_of_doom"):
        build_world(bad)


def test_particles_need_an_open_container() -> None:
    from dataclasses import replace

    from tests.sim.conftest import tiny_world_spec

    spec = tiny_world_spec()
    bad = replace(spec, objects=(replace(spec.objects[0], particles=5),))
    with pytest.raises(SceneError, match="open container"):
        build_world(bad)


def test_unknown_names_list_close_matches(tiny_world: KitchenWorld) -> None:
    with pytest.raises(UnknownSimEntity, match="did you mean 'cup'"):
        tiny_world.object_info("cupp")
    with pytest.raises(UnknownSimEntity, match="placement location"):
        tiny_world.region("shelf")


def test_mjcf_export_round_trips(tiny_world: KitchenWorld) -> None:
    xml = tiny_world.to_xml()
    model = mujoco.MjModel.from_xml_string(xml)
    assert model.nbody == tiny_world.model.nbody
    assert math.isclose(model.opt.timestep, tiny_world.model.opt.timestep)


def test_the_robots_contents_models_match_the_simulated_containers() -> None:
    """What the robot believes a can and its grains weigh is what the simulator built: a
    weight then counts grains exactly."""
    models = ObjectModelLibrary.load()
    world = build_world(load_scenario("dinner").world)  # the simulator's own geometry
    for info in world.objects.values():
        if not info.particle_body_ids:
            continue
        contents = models.get(info.class_name).contents
        assert contents is not None, info.class_name
        assert world.model.body_subtreemass[info.body_id] == pytest.approx(contents.empty_mass, abs=0.002)
        grain = float(world.model.body_mass[info.particle_body_ids[0]])
        assert grain == pytest.approx(contents.portion_mass, rel=0.02)


def test_grains_take_the_colour_the_scenario_gives_their_object(kitchen) -> None:  # type: ignore[no-untyped-def]
    """The dinner's corn says its grains are yellow; the oil says nothing and gets the
    simulator's grain colour: no object's name decides a colour."""
    from sim.scene import GRAIN_RGBA

    world = kitchen.world
    m = world.model
    given = next(o.particle_rgba for o in load_scenario("dinner").world.objects if o.name == "corn")
    assert given is not None
    for name, rgba in (("corn", given), ("oil", GRAIN_RGBA)):
        for bid in world.objects[name].particle_body_ids:
            geom = int(m.body_geomadr[bid])
            assert np.allclose(m.geom_rgba[geom], rgba, atol=1e-6), name
