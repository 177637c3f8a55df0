"""Execution experiments: stored with their states and outcome, checked, persistent."""

from __future__ import annotations

import math
from collections.abc import Iterator
from pathlib import Path

import pytest

from knowledge.errors import UnknownEntity
from knowledge.longterm import Experiment, ExperimentError, LongTermMemory, load_operator_file

KITCHEN = Path(__file__).parents[3] / "knowledge" / "data" / "kitchen_operators.yaml"


def _grasp(
    outcome: str = "success", time: float = 10.0, perceived: tuple[str, ...] | None = None
) -> Experiment:
    predicted = ("(inHand red_cup left_hand)", "(not (handEmpty left_hand))")
    return Experiment(
        operator="grasp",
        arguments=("robot", "left_hand", "red_cup", "sideboard"),
        state_before=("(robotAt robot sideboard)", "(objectAt red_cup sideboard)", "(handEmpty left_hand)"),
        predicted=predicted,
        perceived=predicted if perceived is None else perceived,
        outcome=outcome,
        time=time,
    )


@pytest.fixture
def path(tmp_path: Path) -> Path:
    return tmp_path / "longterm.sqlite3"


@pytest.fixture
def memory(path: Path) -> Iterator[LongTermMemory]:
    with LongTermMemory(path) as m:
        m.put_operators(load_operator_file(KITCHEN))
        yield m


def test_experiments_are_kept_in_order_and_filtered_by_operator(memory: LongTermMemory) -> None:
    move = Experiment(
        "move",
        ("robot", "sideboard", "counter"),
        ("(robotAt robot sideboard)",),
        ("(robotAt robot counter)",),
        ("(robotAt robot counter)",),
        "success",
        5.0,
    )
    failed = _grasp("object_not_found", 12.0, perceived=())
    memory.record_experiment(move)
    memory.record_experiment(_grasp())
    memory.record_experiment(failed)
    assert memory.experiments() == [move, _grasp(), failed]
    assert memory.experiments("grasp") == [_grasp(), failed]
    assert memory.experiments("wipe") == []
    assert failed.missing == failed.predicted
    assert _grasp().missing == ()


def test_experiments_persist(path: Path, memory: LongTermMemory) -> None:
    memory.record_experiment(_grasp())
    memory.close()
    with LongTermMemory(path) as again:
        assert again.experiments() == [_grasp()]


def test_experiment_of_unknown_operator_is_rejected(memory: LongTermMemory) -> None:
    bad = Experiment("grap", (), (), (), (), "success", 1.0)
    with pytest.raises(UnknownEntity, match="did you mean 'grasp'"):
        memory.record_experiment(bad)
    with pytest.raises(UnknownEntity):
        memory.record_experiments([_grasp(), bad])  # the batch is all or nothing
    assert memory.experiments() == []


def test_record_experiment_needs_an_experiment(memory: LongTermMemory) -> None:
    with pytest.raises(ExperimentError, match="Experiment record"):
        memory.record_experiment({"operator": "grasp"})  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"operator": "grasp it"}, "operator name"),
        ({"arguments": "robot"}, "list of names"),
        ({"arguments": ("robot", "?h")}, "constant name"),
        ({"state_before": "(robotAt robot sideboard)"}, "single string"),
        ({"predicted": ("(inHand ?o left_hand)",)}, "not a ground literal"),
        ({"perceived": ("(inHand red_cup",)}, "not a ground literal"),
        ({"perceived": ("(and (a) (b))",)}, "not a ground literal"),
        ({"outcome": ""}, "outcome"),
        ({"time": math.inf}, "finite"),
        ({"time": "later"}, "not a number"),
    ],
)
def test_invalid_experiments_are_rejected(changes: dict[str, object], message: str) -> None:
    fields: dict[str, object] = {
        "operator": "grasp",
        "arguments": ("robot",),
        "state_before": (),
        "predicted": (),
        "perceived": (),
        "outcome": "success",
        "time": 1.0,
    }
    fields.update(changes)
    with pytest.raises(ExperimentError, match=message):
        Experiment(**fields)  # type: ignore[arg-type]


def test_lists_are_frozen_into_tuples() -> None:
    e = Experiment("grasp", ["robot"], ["(a b)"], [], [], "success", 1)  # type: ignore[arg-type]
    assert (e.arguments, e.state_before, e.time) == (("robot",), ("(a b)",), 1.0)


def test_an_execution_counts_its_trial_and_keeps_its_experiment_together(memory: LongTermMemory) -> None:
    memory.record_execution(_grasp("success"))
    memory.record_execution(_grasp("failure", time=11.0))
    grasp = memory.operator("grasp")
    assert (grasp.trials, grasp.successes) == (2, 1)
    assert [e.outcome for e in memory.experiments("grasp")] == ["success", "failure"]
    assert memory.recorded["executions"] == 2
    assert memory.recorded_summary() == "long-term memory kept what ended before: 2 executions"
    unknown = Experiment(**{**_grasp().__dict__, "operator": "juggle"})
    with pytest.raises(UnknownEntity):
        memory.record_execution(unknown)
    assert memory.operator("grasp").trials == 2 and len(memory.experiments()) == 2  # nothing half-written
    assert memory.recorded["executions"] == 2


def test_a_fresh_store_has_recorded_nothing(memory: LongTermMemory) -> None:
    assert memory.recorded_summary() == "nothing was written to long-term memory"
    memory.record_observation("cup", "red_cup", (0.1, 2.0, 0.95), 1.0)
    assert memory.recorded_summary() == "long-term memory kept what ended before: 1 observation"
