"""Relevance pruning: small problems, and sound (the full problem is tried when pruned is unsolvable)."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from domains.generate import build_model, inputs_from_memory
from domains.planning import plan_goal
from domains.relevance import relevant_constants
from knowledge.geometry import Pose
from tests.domains.cases import CASES


def add_clutter(memory: Any, n: int = 60) -> None:
    """``n`` extra cups and plates on the sideboard and counter that no goal mentions."""
    rng = np.random.default_rng(7)
    w = memory.working
    for k in range(n):
        x, y = (rng.uniform(-0.6, 0.6), 2.1) if k % 2 else (rng.uniform(1.3, 2.7), 2.1)
        w.add_object(
            f"extra_{k}",
            "cup" if k % 3 else "plate",
            Pose.make((x, y, 0.95), (1.0, 0.0, 0.0, 0.0)),
            np.eye(3) * 0.01,
            time=w.time,
        )


def test_pruning_keeps_what_the_goal_needs_and_little_else(dinner_memory: Any) -> None:
    add_clutter(dinner_memory)
    model = build_model(inputs_from_memory(dinner_memory), "(objectAt salad_bowl sideboard)")
    kept = relevant_constants(model)
    assert {"salad_bowl", "sideboard", "counter", "robot", "left_hand", "right_hand"} <= kept
    assert not any(k.startswith("extra_") for k in kept)
    assert len(kept) < len(model.entities) / 4


def test_static_facts_bind_where_to_stand_and_rule_out_impossible_achievers(dinner_memory: Any) -> None:
    """The counter's landmark, not every landmark; no handover into a robot hand, no far places."""
    model = build_model(inputs_from_memory(dinner_memory), "(objectAt salad_bowl sideboard)")
    kept = relevant_constants(model)
    assert {"salad_bowl", "sideboard", "counter", "robot", "left_hand", "right_hand"} <= kept
    assert not kept & {"dining_table", "placesetting_1", "placesetting_2", "fridge", "fridge_shelf"}
    held = build_model(inputs_from_memory(dinner_memory), "(inHand red_cup human_hand)")
    assert {"red_cup", "sideboard", "dining_table", "human"} <= relevant_constants(held)


def test_pruning_keeps_the_source_an_operator_needs(hypothesis_memory: Any) -> None:
    """Pouring corn needs the can that holds corn and the door it lies behind, unnamed in the goal."""
    model = build_model(inputs_from_memory(hypothesis_memory), "(contains salad_bowl corn)")
    kept = relevant_constants(model)
    assert {"corn", "fridge_shelf", "fridge_door", "counter"} <= kept
    assert "red_cup" not in kept and "plate_1" not in kept


@pytest.mark.parametrize("c", [c for c in CASES if c.solvable], ids=lambda c: c.name)
def test_pruned_problem_solvable_when_full_one_is(dinner_memory: Any, c: Any) -> None:
    c.setup(dinner_memory)
    add_clutter(dinner_memory, 20)
    result = plan_goal(dinner_memory, c.goal)
    assert result.solved
    assert result.attempts[0].pruned and result.attempts[0].status == "solved"


def test_a_universal_goal_keeps_every_constant_it_ranges_over(dinner_memory: Any) -> None:
    """Pruning the place settings away would make the ``forall`` hold at once: an empty plan
    that sets no table (it did, for a table nothing could be carried to)."""
    goal = "(forall (?s - placesetting) (exists (?c - cup) (objectAt ?c ?s)))"
    model = build_model(inputs_from_memory(dinner_memory), goal)
    assert {"placesetting_1", "placesetting_2"} <= relevant_constants(model)
    result = plan_goal(dinner_memory, goal, bind=False)
    assert result.solved
    placed = {s.args[3] for s in result.steps if s.operator == "place"}
    assert placed == {"placesetting_1", "placesetting_2"}


def test_full_problem_is_tried_when_pruned_one_is_unsolvable(dinner_memory: Any) -> None:
    """A relevance analysis that forgets where the bowl is: the pruned problem fails, the full one plans."""

    def forgetful(model: Any) -> set[str]:
        return relevant_constants(model) - {"counter"}

    result = plan_goal(dinner_memory, "(objectAt salad_bowl sideboard)", relevance=forgetful)
    assert result.solved
    assert [(a.pruned, a.status) for a in result.attempts] == [(True, "unsolvable"), (False, "solved")]


def test_unpruned_and_pruned_find_plans_of_equal_length(dinner_memory: Any) -> None:
    goal = "(objectAt salad_bowl dining_table)"
    pruned = plan_goal(dinner_memory, goal, planner="pyperplan")
    full = plan_goal(dinner_memory, goal, planner="pyperplan", prune=False)
    assert pruned.solved and full.solved
    assert len(pruned.steps) == len(full.steps) == 4
    assert pruned.attempts[0].constants < full.attempts[0].constants
