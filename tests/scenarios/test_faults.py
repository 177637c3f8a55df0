"""The replanning fault suite, reduced for CI (the benchmark runs every case with three seeds).

Real parts only: the dinner memory, the Fast Downward / pyperplan planners, the OAC skills
on the MuJoCo robot; the verdict is the simulator's ground truth.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from tests.scenarios.fault_suite import CASES, CI_CASES, KNOWN_FAILURES, fresh_home, run_case, select

pytestmark = [pytest.mark.slow, pytest.mark.scenario]


def test_the_suite_covers_every_task_and_enough_fault_kinds() -> None:
    from sim.faults import FAULTS

    kinds = {c.kind for c in CASES}
    assert len(kinds) >= 10
    assert set(FAULTS) <= kinds, f"faults not in the suite: {sorted(set(FAULTS) - kinds)}"
    assert {c.task for c in CASES} == {0, 1, 2, 3, 4}
    assert all(c.causes and c.names for c in CASES if not c.recoverable)
    # a task that fails with no fault is no fault run: counted apart, never as unrecoverable
    assert {c.category for c in CASES if c.task == 3} == {"impossible"}
    assert any(c.category == "unrecoverable" for c in CASES)


def test_a_correct_reason_is_its_kind_and_the_entity_it_names_not_a_word() -> None:
    """The check reads the structured cause: a reason that only mentions the bowl in its
    words, a cause of another kind, or one naming another object is not correct."""
    from tests.scenarios.fault_suite import cause_matches

    case = select(["bowl_removed"])[0]
    right = {"kind": "not_found", "objects": ["salad_bowl"], "locations": ["dining_table"]}
    assert cause_matches(right, case)
    assert not cause_matches({**right, "kind": "stopped"}, case)
    assert not cause_matches({**right, "objects": ["green_cup"]}, case)
    assert not cause_matches(None, case)


def _param(case):  # type: ignore[no-untyped-def]
    marks = (
        [pytest.mark.xfail(strict=True, reason=KNOWN_FAILURES[case.name])]
        if case.name in KNOWN_FAILURES
        else []
    )
    return pytest.param(case, id=case.name, marks=marks)


@pytest.mark.parametrize("case", [_param(c) for c in select(CI_CASES)])
def test_fault_is_recovered_or_reported(case, prior_store: Path, tmp_path: Path) -> None:
    outcome = run_case(case, seed=0, home=fresh_home(prior_store, tmp_path / "memory"), max_replans=5)
    assert outcome.replans <= 5
    if case.recoverable:
        assert outcome.reached, f"{case.name}: {outcome.failure_reason}"
    else:
        assert not outcome.reached
        assert outcome.correct, (
            f"{case.name}: cause {outcome.cause} is not one of {case.causes} naming one of {case.names}: "
            f"{outcome.failure_reason}"
        )
    assert outcome.inconsistencies == (), outcome.inconsistencies
