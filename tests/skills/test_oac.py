"""The OAC executor: binding arguments, morphing into the operator's chart, learning from the run."""

from __future__ import annotations

import pytest

from knowledge.longterm import OperatorSpec, load_operator_text
from knowledge.memory import RobotMemory
from skills.errors import OperatorArgumentError, OperatorChartError, UnknownOperator
from skills.library import execute_operator, executor_chart, run_chart, skill_extensions
from skills.literal_observers import atoms_of, ground
from skills.oac import (
    bind_arguments,
    check_operator_chart,
    operator_spec,
    skill_inputs_for,
)
from tests.skills.recording_robot import RecordingRobot

#: an operator of a user's own, defined only in a data file: its mapping uses other
#: parameter names than the kitchen's grasp, onto an existing chart
FETCH = """\
version: 1
operators:
  - name: fetch
    statechart: GraspObject
    inputs: {"?thing": object, "?with": hand, "?from": location}
    parameters: "?r - robot ?with - hand ?thing - graspable ?from - location"
    precondition: "(and (handEmpty ?with) (objectAt ?thing ?from))"
    effects:
      - {literal: "(inHand ?thing ?with)"}
      - {literal: "(not (objectAt ?thing ?from))"}
"""


def _fetch(**inputs: str) -> OperatorSpec:
    text = FETCH
    if inputs:
        flow = ", ".join(f'"{k}": {v}' for k, v in inputs.items())
        text = FETCH.replace('{"?thing": object, "?with": hand, "?from": location}', "{" + flow + "}")
    (spec,) = load_operator_text(text, "fetch.yaml")
    return spec


def test_ground_and_atoms_skip_unbound_variables() -> None:
    text = ground(
        "(and (robotAt ?r ?l) (forall (?d - door) (imply (behind ?l ?d) (open ?d))))",
        {"?r": "robot", "?l": "sideboard"},
    )
    assert atoms_of(text) == [("robotAt", ("robot", "sideboard"))]


def test_arguments_are_checked_against_the_operator(fresh_memory: RobotMemory) -> None:
    robot = RecordingRobot(fresh_memory)
    spec = operator_spec(robot, "grasp")
    binding = bind_arguments(spec, ["robot", "left_hand", "green_cup", "sideboard"])
    assert skill_inputs_for(spec, binding) == {
        "hand": "left_hand",
        "object": "green_cup",
        "location": "sideboard",
    }
    with pytest.raises(OperatorArgumentError, match="takes 4 arguments"):
        bind_arguments(spec, ["robot", "green_cup"])
    with pytest.raises(UnknownOperator, match="grasp"):
        operator_spec(robot, "grab")


def test_executor_becomes_the_operators_chart_and_records_trial_and_experiment(
    fresh_memory: RobotMemory,
) -> None:
    robot = RecordingRobot(fresh_memory, visible=("green_cup",))
    before = fresh_memory.longterm.operator("grasp")
    res = execute_operator(robot, "grasp", ["robot", "left_hand", "green_cup", "sideboard"])
    assert res.outcome == "Success"
    assert "OACExecutor/Action/Servo" in res.states  # the dynamic state became GraspObject
    after = fresh_memory.longterm.operator("grasp")
    assert (after.trials, after.successes) == (before.trials + 1, before.successes + 1)
    [exp] = fresh_memory.longterm.experiments("grasp")
    assert exp.outcome == "success" and exp.arguments == ("robot", "left_hand", "green_cup", "sideboard")
    assert "(objectAt green_cup sideboard)" in exp.state_before
    assert "(inHand green_cup left_hand)" in exp.predicted
    assert "(inHand green_cup left_hand)" in exp.perceived


def test_a_failed_run_counts_a_trial_without_success(fresh_memory: RobotMemory) -> None:
    robot = RecordingRobot(fresh_memory, visible=())
    res = execute_operator(robot, "grasp", ["robot", "left_hand", "green_cup", "sideboard"])
    assert res.outcome == "ObjectNotFound"
    spec = fresh_memory.longterm.operator("grasp")
    assert spec.trials == 1 and spec.successes == 0
    assert fresh_memory.longterm.experiments("grasp")[0].outcome == "object_not_found"


def test_unobservable_effects_are_written_into_memory_after_success(fresh_memory: RobotMemory) -> None:
    robot = RecordingRobot(fresh_memory, base=(2.0, 1.25, 1.5708))
    robot.hold("right_hand")
    res = execute_operator(robot, "wipe", ["robot", "right_hand", "sponge", "counter"])
    assert res.outcome == "Success", res.states
    assert fresh_memory.working.holds("cleaned", ("counter",)) is True


def test_bad_arguments_raise_before_anything_moves(fresh_memory: RobotMemory) -> None:
    robot = RecordingRobot(fresh_memory)
    with pytest.raises(OperatorArgumentError):
        execute_operator(robot, "move", ["robot", "sideboard"])
    assert robot.calls == []


def test_a_failure_says_which_state_failed_and_why(fresh_memory: RobotMemory) -> None:
    robot = RecordingRobot(fresh_memory, visible=("green_cup",), grip_holds=False)
    res = execute_operator(robot, "grasp", ["robot", "left_hand", "green_cup", "sideboard"])
    assert res.outcome == "Failure"
    # what the monitor reads: the executor chart's output ``reason``
    assert res.reason.startswith("GraspObject: Close: left_hand closed on nothing"), res.reason
    assert "OACExecutor/Action/Withdraw" in res.states


def test_object_not_found_says_where_it_was_looked_for(fresh_memory: RobotMemory) -> None:
    robot = RecordingRobot(fresh_memory, visible=())
    res = execute_operator(robot, "grasp", ["robot", "left_hand", "green_cup", "sideboard"])
    assert res.outcome == "ObjectNotFound"
    assert res.reason == "GraspObject: Localize: green_cup not seen where memory believes it is"


def test_an_operator_from_a_data_file_alone_runs_through_the_executor(fresh_memory: RobotMemory) -> None:
    fresh_memory.longterm.put_operator(_fetch())
    robot = RecordingRobot(fresh_memory, visible=("green_cup",))
    res = execute_operator(robot, "fetch", ["robot", "left_hand", "green_cup", "sideboard"])
    assert res.outcome == "Success", (res.states, res.reason)
    assert "OACExecutor/Action/Servo" in res.states  # it became GraspObject with the mapped inputs
    assert res.statechart == "GraspObject"
    assert "(inHand green_cup left_hand)" in res.perceived
    assert fresh_memory.longterm.operator("fetch").trials == 1


def test_every_kitchen_operator_fits_the_chart_that_executes_it(fresh_memory: RobotMemory) -> None:
    chart = executor_chart()
    for spec in fresh_memory.longterm.operators():
        check_operator_chart(spec, chart)


@pytest.mark.parametrize(
    ("inputs", "fragments"),
    [
        # an input GraspObject does not declare
        ({"?thing": "thing", "?with": "hand"}, ("'fetch'", "'thing'", "does not declare", "object, hand")),
        # the input GraspObject requires is not mapped
        ({"?with": "hand", "?from": "location"}, ("'fetch'", "'object'", "required by GraspObject")),
    ],
)
def test_a_mapping_that_does_not_fit_the_chart_is_refused_before_anything_moves(
    fresh_memory: RobotMemory, inputs: dict[str, str], fragments: tuple[str, ...]
) -> None:
    fresh_memory.longterm.put_operator(_fetch(**inputs))
    robot = RecordingRobot(fresh_memory, visible=("green_cup",))
    with pytest.raises(OperatorChartError) as info:
        execute_operator(robot, "fetch", ["robot", "left_hand", "green_cup", "sideboard"])
    for fragment in fragments:
        assert fragment in str(info.value)
    assert robot.calls == []


def test_an_unknown_statechart_is_refused_naming_the_include(fresh_memory: RobotMemory) -> None:
    spec = _fetch()
    bad = OperatorSpec(
        spec.name, spec.parameters, spec.precondition, spec.effects, "FetchThing", inputs=spec.inputs
    )
    with pytest.raises(
        OperatorChartError, match=r"'FetchThing' is not a state of chart 'OACExecutor'.*include"
    ):
        check_operator_chart(bad, executor_chart())


def test_the_executor_chart_reports_why_a_chart_could_not_take_its_inputs(fresh_memory: RobotMemory) -> None:
    """Run by the executive (no check beforehand), a bad mapping fails with the engine's reason."""
    fresh_memory.longterm.put_operator(_fetch(**{"?thing": "thing", "?with": "hand"}))
    robot = RecordingRobot(fresh_memory, visible=("green_cup",))
    ext = skill_extensions()
    res = run_chart(
        robot,
        executor_chart(ext),
        {"operator": "fetch", "arguments": ["robot", "left_hand", "green_cup", "sideboard"]},
        extensions=ext,
    )
    assert res.outcome == "Failure"
    assert "no such input" in res.outputs["reason"] and "'thing'" in res.outputs["reason"]
    assert fresh_memory.longterm.operator("fetch").trials == 1
