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
    assert all(c.reason for c in CASES if not c.recoverable)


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
        assert outcome.correct, f"{case.name}: reason does not name {case.reason}: {outcome.failure_reason}"
    assert outcome.inconsistencies == (), outcome.inconsistencies
