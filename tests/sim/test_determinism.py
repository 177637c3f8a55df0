"""Same seed, same run: ground truth and perception repeat exactly; another seed changes the noise."""

from __future__ import annotations

from typing import Any

from knowledge.working import WorkingMemory
from sim.session import Simulation


def _run(sim: Simulation, seed: int) -> tuple[dict[str, Any], list[tuple[str, tuple[float, ...]]]]:
    sim.reset(seed)
    remove = sim.perception.attach(WorkingMemory(lambda c: c))
    sim.manipulation.pick("left_hand", sim.world.object_position("green_cup"))
    sim.control.move_base(0.3, 0.8, 0.0)
    remove()
    seen = [(str(d.truth_name), tuple(d.pose.position.tolist())) for d in sim.perception.history]
    return sim.truth().to_dict(), seen


def test_same_seed_gives_the_same_ground_truth(kitchen_world: Simulation) -> None:
    truth_a, seen_a = _run(kitchen_world, 7)
    truth_b, seen_b = _run(kitchen_world, 7)
    assert truth_a == truth_b
    assert seen_a == seen_b and seen_a
    assert truth_a["objects"]["green_cup"]["held_by"] == "left_hand"
    _, seen_c = _run(kitchen_world, 8)
    assert seen_c != seen_a


def test_two_separately_built_worlds_agree() -> None:
    a = Simulation.from_scenario("dinner", seed=3)
    b = Simulation.from_scenario("dinner", seed=3)
    for sim in (a, b):
        sim.control.move_base(0.4, 1.0, 1.0)
        sim.world.step(1.0)
    assert a.truth().to_dict() == b.truth().to_dict()
