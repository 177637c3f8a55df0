"""The world's measures of itself: dirt wiped off a surface, grains stirred in a bowl."""

from __future__ import annotations

import math

import numpy as np
import pytest

from executive.report import judge_goal
from knowledge.scenario.loader import load_scenario_text
from sim.dirt import spread_dirt
from sim.errors import SceneError
from sim.ground_truth import ground_truth
from sim.scene import build_world, load_world
from sim.stirring import STIR_MOVED, track_stirring
from sim.world import KitchenWorld

GRAINS_IN_BOWL = """
scenario: dinner_grains_in_bowl
extends: dinner
world:
  objects:
    - {name: salad_bowl, particles: 12}
"""


@pytest.fixture(scope="module")
def dinner() -> KitchenWorld:
    return load_world("dinner")


def _slide(world: KitchenWorld, name: str, speed: float, seconds: float) -> None:
    """Set-up: push an object along -x over the surface (its x velocity held at ``speed``,
    pressed down lightly; contacts and friction are physics'), then let go."""
    info = world.objects[name]

    def push(w: KitchenWorld) -> None:
        w.data.qvel[info.dof_adr] = -speed
        w.data.qvel[info.dof_adr + 1] = 0.0

    stop = world.add_ticker(push, 0.004, "push")
    world.data.xfrc_applied[info.body_id] = [0.0, 0.0, -0.3, 0.0, 0.0, 0.0]
    world.step(seconds)
    stop()
    world.data.xfrc_applied[info.body_id] = 0.0
    world.step(0.2)


def test_a_sponge_sliding_over_the_counter_wipes_its_path(dinner: KitchenWorld) -> None:
    world = dinner
    world.reset(0)
    z = world.object_position("sponge")[2]
    world.set_object_pose("sponge", (2.4, 1.88, z + 0.002))  # a clear strip along the front edge
    world.step(0.5)
    dirt = spread_dirt(world, "counter")
    world.step(0.5)
    assert dirt.removed == 0  # resting on the dirt takes none off
    start = world.object_position("sponge").copy()
    _slide(world, "sponge", 0.1, 2.0)
    moved = float(start[0] - world.object_position("sponge")[0])
    assert moved > 0.08
    # the swept strip: (slide + the sponge's 10 cm) x its 7 cm
    swept = (moved + 0.10) * 0.07
    assert dirt.area_removed == pytest.approx(swept, rel=0.15)
    gone = dirt.spots[~dirt.present]
    assert float(gone[:, 0].max()) < start[0] + 0.06 and float(gone[:, 0].min()) > start[0] - moved - 0.06
    assert float(np.abs(gone[:, 1] - start[1]).max()) < 0.04
    truth = ground_truth(world).to_dict()["dirt"]["counter"]
    assert truth["removed"] == dirt.removed and 0 < truth["share_removed"] < 0.1
    assert not judge_goal("(cleaned counter)", ground_truth(world).to_dict()).holds


def test_a_sponge_carried_over_the_dirt_in_the_air_wipes_nothing(dinner: KitchenWorld) -> None:
    world = dinner
    world.reset(0)
    dirt = spread_dirt(world, "counter")
    x, y, z = world.object_position("sponge")
    for k in range(20):  # 3 cm over the counter, 1 cm further each tick
        world.set_object_pose("sponge", (x + 0.01 * k, y, z + 0.03))
        world.step(0.02)
    assert dirt.removed == 0


def test_dirt_needs_a_surface_and_a_positive_spacing(dinner: KitchenWorld) -> None:
    with pytest.raises(SceneError, match="spacing"):
        spread_dirt(dinner, "counter", spacing=0.0)
    with pytest.raises(SceneError, match="no room"):
        spread_dirt(dinner, "counter", margin=1.0)


def test_cleaned_is_judged_from_the_share_wiped_off() -> None:
    world = {"objects": {}, "dirt": {"counter": {"spots": 100, "removed": 95, "share_removed": 0.95}}}
    assert judge_goal("(cleaned counter)", world).holds
    world["dirt"]["counter"]["share_removed"] = 0.3
    assert judge_goal("(cleaned counter)", world).failed == ("(cleaned counter)",)
    assert judge_goal("(cleaned sideboard)", world).unjudged == ("(cleaned sideboard)",)


def test_stirring_counts_grains_moved_relative_to_the_bowl() -> None:
    world = build_world(load_scenario_text(GRAINS_IN_BOWL, "grains").world)
    world.reset(0)
    tracker = track_stirring(world, "salad_bowl")
    world.step(0.5)
    assert tracker.grains == 12 and tracker.moved_share == 0.0
    # carrying the bowl carries the grains: no grain moves relative to it
    x, y, z = world.object_position("salad_bowl")
    world.set_object_pose("salad_bowl", (x - 0.2, y, z + 0.002))
    world.step(0.5)
    assert tracker.moved_share == 0.0 and tracker.mean_path < STIR_MOVED
    assert judge_goal("(mixed salad_bowl)", ground_truth(world).to_dict()).failed == ("(mixed salad_bowl)",)
    # a swirl around the bowl's axis (as a whisk would push them) moves them in it
    for k, bid in enumerate(world.objects["salad_bowl"].particle_body_ids):
        a = 2 * math.pi * k / 12 + math.pi / 2
        world.data.xfrc_applied[bid] = [0.05 * math.cos(a), 0.05 * math.sin(a), 0.0, 0.0, 0.0, 0.0]
    world.step(0.3)
    world.data.xfrc_applied[:] = 0.0
    world.step(0.3)
    truth = ground_truth(world).to_dict()["stirring"]["salad_bowl"]
    assert truth["grains"] == 12 and truth["moved_share"] > 0.5 and truth["mean_path"] > STIR_MOVED
    assert judge_goal("(mixed salad_bowl)", ground_truth(world).to_dict()).holds


def test_only_an_open_container_is_stirred(dinner: KitchenWorld) -> None:
    with pytest.raises(SceneError, match="not an open container"):
        track_stirring(dinner, "sponge")


def test_reset_clears_the_measures(dinner: KitchenWorld) -> None:
    spread_dirt(dinner, "counter")
    dinner.reset(0)
    assert ground_truth(dinner).to_dict()["dirt"] == {}
