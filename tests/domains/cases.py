"""Catalogue of kitchen planning cases on the dinner scenario, with known valid and invalid plans.

Each case names a goal, how the memory is prepared, whether a plan exists, and plans (in
memory names) that are known to be valid or invalid for it. The planner, relevance and
dump tests all run over this catalogue.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from knowledge.geometry import Pose
from knowledge.prior import DEFAULT_OBJECT_MODELS, GraspDefinition, ObjectModelLibrary, load_object_models

Plan = list[tuple[str, tuple[str, ...]]]


def add_hypotheses(memory: Any, existence: float = 0.4) -> None:
    """Insert corn and oil as location hypotheses on the fridge shelf, as the replacement manager does."""
    w = memory.working
    for name, cls, x in (("corn", "can_of_corn", -1.93), ("oil", "cooking_oil_bottle", -1.8)):
        w.add_object(
            name,
            cls,
            Pose.make((x, 2.05, 1.0), (1.0, 0.0, 0.0, 0.0)),
            np.eye(3) * 0.05,
            existence=existence,
            hypothesis_source="common_places",
            time=w.time,
        )


#: a rim pinch from above per hand, for a hand that could grasp a plate; the shipped robot's
#: cannot (knowledge/data/object_models.yaml lists no grasp for plates)
PLATE_GRASPS = (
    GraspDefinition("right", (0.0, 0.0, -1.0), 0.08, 0.04, (0.0, -0.12, 0.006)),
    GraspDefinition("left", (0.0, 0.0, -1.0), 0.08, 0.04, (0.0, 0.12, 0.006)),
)


def grasp_plates(memory: Any) -> None:
    """Give the memory's object models a grasp for plates (test-local knowledge), so that the
    domain declares ``(graspable plate_1 left_hand)`` and planning with plates can be tested."""
    prior = memory.prior
    models = load_object_models(DEFAULT_OBJECT_MODELS, prior.ontology.check_class)
    models["plate"] = replace(models["plate"], grasps=PLATE_GRASPS)
    prior.object_models = ObjectModelLibrary(models, prior.ontology.ancestors)


def _nothing(memory: Any) -> None:
    return None


def _fridge_open(memory: Any) -> None:
    memory.working.tell("open", ("fridge_door",), True, source="test", time=memory.working.time)


@dataclass(frozen=True)
class KitchenCase:
    """A goal on the dinner memory with what is known about its plans."""

    name: str
    goal: str
    solvable: bool
    setup: Callable[[Any], None] = _nothing
    valid_plans: list[Plan] = field(default_factory=list)
    invalid_plans: list[Plan] = field(default_factory=list)
    reason_mentions: tuple[str, ...] = ()


BOWL_TO_SIDEBOARD: Plan = [
    ("move", ("robot", "sideboard", "counter")),
    ("grasp", ("robot", "left_hand", "salad_bowl", "counter")),
    ("move", ("robot", "counter", "sideboard")),
    ("place", ("robot", "left_hand", "salad_bowl", "sideboard")),
]

SET_TABLE = (
    "(forall (?s - placesetting) (exists (?c - cup ?p - plate) (and (objectAt ?c ?s) (objectAt ?p ?s))))"
)

CASES: list[KitchenCase] = [
    KitchenCase(
        "bowl_on_sideboard",
        "(objectAt salad_bowl sideboard)",
        True,
        valid_plans=[BOWL_TO_SIDEBOARD],
        invalid_plans=[BOWL_TO_SIDEBOARD[1:], [BOWL_TO_SIDEBOARD[0], BOWL_TO_SIDEBOARD[1]]],
    ),
    KitchenCase(
        "corn_and_oil_in_bowl",
        "(and (contains salad_bowl corn) (contains salad_bowl oil))",
        True,
        setup=add_hypotheses,
        valid_plans=[
            [
                ("move", ("robot", "sideboard", "fridge")),
                ("open", ("robot", "left_hand", "fridge_door", "fridge_shelf")),
                ("grasp", ("robot", "left_hand", "corn", "fridge_shelf")),
                ("move", ("robot", "fridge", "counter")),
                ("pour", ("robot", "left_hand", "corn", "salad_bowl", "corn", "counter")),
                ("place", ("robot", "left_hand", "corn", "counter")),
                ("move", ("robot", "counter", "fridge")),
                ("grasp", ("robot", "left_hand", "oil", "fridge_shelf")),
                ("move", ("robot", "fridge", "counter")),
                ("pour", ("robot", "left_hand", "oil", "salad_bowl", "oil", "counter")),
            ]
        ],
        invalid_plans=[
            [  # behind the left-hinged door only the left hand reaches in
                ("move", ("robot", "sideboard", "fridge")),
                ("open", ("robot", "left_hand", "fridge_door", "fridge_shelf")),
                ("grasp", ("robot", "right_hand", "oil", "fridge_shelf")),
            ],
            [  # the fridge door is closed
                ("move", ("robot", "sideboard", "fridge")),
                ("grasp", ("robot", "left_hand", "corn", "fridge_shelf")),
            ],
        ],
    ),
    KitchenCase("bowl_on_table", "(objectAt salad_bowl dining_table)", True),
    KitchenCase("drink_to_human", "(exists (?d - beverage) (inHand ?d human_hand))", True),
    # plates need the test-local grasp: the shipped robot has none (see the next case)
    KitchenCase("set_table_for_two", SET_TABLE, True, setup=grasp_plates),
    KitchenCase(
        "set_table_without_a_plate_grasp",
        SET_TABLE,
        False,
        reason_mentions=("(graspable plate_1 left_hand)", "(graspable plate_2 right_hand)"),
    ),
    KitchenCase(
        "doors_closed",
        "(forall (?d - door) (not (open ?d)))",
        True,
        setup=_fridge_open,
        valid_plans=[
            [
                ("move", ("robot", "sideboard", "fridge")),
                ("close", ("robot", "left_hand", "fridge_door", "fridge_shelf")),
            ]
        ],
        invalid_plans=[
            [("close", ("robot", "left_hand", "fridge_door", "fridge_shelf"))],
            [  # the robot stands at landmarks: the shelf is reached from the fridge
                ("move", ("robot", "sideboard", "fridge_shelf")),
                ("close", ("robot", "left_hand", "fridge_door", "fridge_shelf")),
            ],
        ],
    ),
    KitchenCase(
        "three_plates",
        "(at-least 3 (?p - plate) (objectAt ?p dining_table))",
        False,
        reason_mentions=("three", "plate_1", "plate_2"),
    ),
    KitchenCase(
        "two_plates", "(at-least 2 (?p - plate) (objectAt ?p dining_table))", True, setup=grasp_plates
    ),
    KitchenCase(
        "corn_unseen",
        "(and (contains salad_bowl corn) (contains salad_bowl oil))",
        False,
        reason_mentions=("no instance of corn", "no instance of oil"),
    ),
    KitchenCase(
        "human_hand_not_graspable",
        "(graspable salad_bowl human_hand)",
        False,
        reason_mentions=("graspable salad_bowl human_hand",),
    ),
]

#: the six goals of the issue's benchmark (setting the table with the test-local plate grasp)
SIX_GOALS = [
    "bowl_on_sideboard",
    "corn_and_oil_in_bowl",
    "bowl_on_table",
    "drink_to_human",
    "set_table_for_two",
    "doors_closed",
]


def case(name: str) -> KitchenCase:
    return next(c for c in CASES if c.name == name)
