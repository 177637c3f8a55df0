"""The OAC executor: binding arguments, morphing into the operator's chart, learning from the run."""

from __future__ import annotations

import pytest

from knowledge.memory import RobotMemory
from skills.errors import OperatorArgumentError, UnknownOperator
from skills.literals import atoms_of, ground
from skills.oac import bind_arguments, execute_operator, operator_spec, skill_inputs_for
from tests.skills.recording_robot import RecordingRobot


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
