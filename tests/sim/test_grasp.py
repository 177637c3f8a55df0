"""A physical grasp: pick green_cup from the sideboard, place it at placesetting_1, and it stays."""

from __future__ import annotations

import mujoco
import numpy as np

from sim.scripts import pick_and_place


def test_pick_and_place_green_cup_stays_a_minute(kitchen) -> None:  # type: ignore[no-untyped-def]
    sim = kitchen
    before = sim.truth().objects["green_cup"]
    assert before.on == "sideboard"
    results = pick_and_place(sim, "green_cup", "left_hand", "sideboard", "placesetting_1")
    assert all(r.success for r in results), [r.reason for r in results]
    placed = sim.truth().objects["green_cup"]
    assert placed.region == "placesetting_1"
    assert placed.held_by is None
    sim.world.step(60.0)
    later = sim.truth().objects["green_cup"]
    assert later.on == "dining_table"
    assert later.region == "placesetting_1"
    assert later.upright
    assert np.linalg.norm(np.subtract(later.position, placed.position)) < 0.01
    # the red cup next to it on the sideboard was not disturbed
    assert sim.truth().objects["red_cup"].on == "sideboard"


def test_the_grasp_is_held_by_friction_not_a_weld(kitchen, monkeypatch) -> None:  # type: ignore[no-untyped-def]
    sim = kitchen
    m = sim.world.model

    def no_teleport(*_args: object, **_kw: object) -> None:
        raise AssertionError("the robot moved an object kinematically")

    monkeypatch.setattr(sim.world, "set_object_pose", no_teleport)
    # the only equality constraints are the finger couplings and the person's grips (welds
    # from the person's hand, inactive until the person takes something): nothing can weld
    # an object to the robot
    person = m.body("human_hand").id
    for i in range(m.neq):
        if m.eq_type[i] != mujoco.mjtEq.mjEQ_JOINT:
            assert m.eq_type[i] == mujoco.mjtEq.mjEQ_WELD and m.eq_obj1id[i] == person, m.eq(i).name
            assert not sim.world.data.eq_active[i]
    position = sim.world.object_position("green_cup")
    assert sim.manipulation.pick("left_hand", position).success
    assert sim.truth().objects["green_cup"].held_by == "left_hand"
    # opening the hand lets the cup fall: only the fingers held it
    sim.control.open_gripper("left_hand")
    sim.world.step(1.5)
    truth = sim.truth().objects["green_cup"]
    assert truth.held_by is None
    assert truth.position[2] < position[2]


def test_closing_on_nothing_is_a_failed_pick(kitchen) -> None:  # type: ignore[no-untyped-def]
    sim = kitchen
    empty_spot = np.array([0.4, 2.0, 0.95])  # on the sideboard, between the plates and the edge
    result = sim.manipulation.pick("right_hand", empty_spot)
    assert not result.success
    assert "nothing" in result.reason or "failed" in result.reason


def test_reach_into_the_open_fridge_and_carry_the_juice_out() -> None:
    from sim.scripts import go_to
    from sim.session import Simulation

    sim = Simulation.from_scenario("dinner_fridge_open")
    assert go_to(sim, "fridge").success
    result = sim.manipulation.pick("left_hand", sim.world.object_position("juice"))
    assert result.success, result.reason
    x, _, yaw = sim.control.base_pose()
    assert sim.control.move_base(x, 0.8, yaw).success  # back out of the fridge, clear of the sideboard
    assert go_to(sim, "counter").success
    truth = sim.truth().objects["juice"]
    assert truth.held_by == "left_hand"
    assert truth.position[0] > 1.0  # it travelled with the robot, held by the fingers alone
