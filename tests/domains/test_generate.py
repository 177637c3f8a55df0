"""Domain and problem generation from the real dinner memory."""

from __future__ import annotations

from typing import Any

from domains.generate import build_model, inputs_from_memory, to_up
from domains.types import ROOT_TYPE
from tests.domains.cases import SET_TABLE, add_hypotheses


def test_constants_carry_their_class_and_every_ancestor(dinner_memory: Any) -> None:
    model = build_model(inputs_from_memory(dinner_memory), "(objectAt salad_bowl sideboard)")
    onto = dinner_memory.prior.ontology
    bowl = model.types.classes["salad_bowl"]
    assert {"bowl", *onto.ancestors("bowl")} <= bowl
    assert model.types.leaf["salad_bowl"] == "bowl"
    # a can of corn stands for its contents: it is an ingredient too
    add_hypotheses(dinner_memory)
    model = build_model(inputs_from_memory(dinner_memory), "(objectAt corn sideboard)")
    assert {"can_of_corn", "corn", "ingredient", "graspable"} <= model.types.classes["corn"]


def test_hypotheses_become_constants_marked_as_such(hypothesis_memory: Any) -> None:
    model = build_model(inputs_from_memory(hypothesis_memory), "(objectAt corn sideboard)")
    assert model.entities["corn"].hypothesis and model.entities["corn"].existence == 0.4
    assert not model.entities["juice"].hypothesis
    assert ("objectAt", "corn", "fridge_shelf") in model.init


def test_only_types_that_occur_are_declared(dinner_memory: Any) -> None:
    model = build_model(inputs_from_memory(dinner_memory), "(objectAt salad_bowl sideboard)")
    declared = set(model.types.parent)
    used_by_constants = {t for c in model.types.leaf.values() for t in model.types.chain(c)}
    onto_classes = len(dinner_memory.prior.ontology.class_names())
    assert used_by_constants <= declared
    assert len(declared) < 80 < onto_classes
    assert "bowl" in declared and "carrot" not in declared


def test_types_form_a_tree_and_multiple_parents_become_class_predicates(dinner_memory: Any) -> None:
    model = build_model(inputs_from_memory(dinner_memory), "(objectAt salad_bowl sideboard)")
    ts = model.types
    for t, parent in ts.parent.items():
        assert (parent is None) == (t == ROOT_TYPE)
    generated = to_up(model)
    fluents = {f.name for f in generated.problem.fluents}
    for cls in ts.guarded:
        assert f"is_{cls}" in fluents
        members = set(ts.members(cls))
        init_true = {
            str(f.arg(0))
            for f, v in generated.problem.explicit_initial_values.items()
            if f.fluent().name == f"is_{cls}" and v.bool_constant_value()
        }
        assert init_true == members


def test_actions_come_from_the_operator_library(dinner_memory: Any) -> None:
    inputs = inputs_from_memory(dinner_memory)
    generated = to_up(build_model(inputs, "(objectAt salad_bowl sideboard)"))
    operators = {op.name for op in inputs.operators}
    assert set(generated.actions.values()) == operators
    assert len(generated.problem.actions) == len(operators)
    # a UP action name can differ from its operator ("open" is also a predicate): the map says so
    assert generated.actions["open_op"] == "open"


def test_name_maps_go_both_ways(dinner_memory: Any) -> None:
    model = build_model(inputs_from_memory(dinner_memory), "(objectAt salad_bowl sideboard)")
    for entity, pddl in model.names.entity_to_pddl.items():
        assert model.names.entity(pddl) == entity
    generated = to_up(model)
    assert {o.name for o in generated.problem.all_objects} == set(model.names.pddl_to_entity)


def test_goal_and_initial_state_in_the_up_problem(dinner_memory: Any) -> None:
    generated = to_up(build_model(inputs_from_memory(dinner_memory), SET_TABLE))
    problem = generated.problem
    assert len(problem.goals) == 1 and problem.goals[0].is_forall()
    true = {str(f) for f, v in problem.explicit_initial_values.items() if v.bool_constant_value()}
    assert "robotAt(robot, sideboard)" in true and "objectAt(plate_1, sideboard)" in true


def test_hypothesis_aware_costs_grow_as_certainty_falls(hypothesis_memory: Any) -> None:
    from domains.costs import hypothesis_penalty

    assert hypothesis_penalty(1.0) == 0
    assert 0 < hypothesis_penalty(0.9) < hypothesis_penalty(0.5) < hypothesis_penalty(0.1)
    generated = to_up(
        build_model(inputs_from_memory(hypothesis_memory), "(objectAt corn sideboard)"), costs=True
    )
    problem = generated.problem
    grasp_cost = problem.fluent("cost_grasp")
    assert problem.initial_value(
        grasp_cost(problem.object("corn"))
    ).constant_value() == 10 + hypothesis_penalty(0.4)
    assert problem.initial_value(grasp_cost(problem.object("juice"))).constant_value() == 10
    assert problem.quality_metrics


def test_tentative_and_lost_instances_are_no_planning_constants(dinner_memory: Any) -> None:
    """A cup seen once (maybe a ghost) and a plate not found where believed stay out of plans;
    the lost plate stays in memory for a search."""
    import numpy as np

    from knowledge.geometry import Pose
    from knowledge.working.association import Sighting
    from knowledge.working.instances import Track

    working = dinner_memory.working
    t = working.time + 1.0
    (new,) = working.observe([Sighting("cup", Pose.make((0.5, -1.0, 0.8)), np.eye(3) * 1e-4, 0.9)], t)
    for k in range(12):
        working.not_seen("plate_2", t + 0.1 * (k + 1))
    assert working.object("plate_2").track is Track.LOST
    model = build_model(inputs_from_memory(dinner_memory), "(objectAt salad_bowl sideboard)")
    assert new not in model.entities and "plate_2" not in model.entities
    assert "plate_1" in model.entities and working.has_object("plate_2")
    working.observe([Sighting("cup", Pose.make((0.5, -1.0, 0.8)), np.eye(3) * 1e-4, 0.9)], t + 2.0)
    assert new in build_model(inputs_from_memory(dinner_memory), "(objectAt salad_bowl sideboard)").entities
