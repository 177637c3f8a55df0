"""The skills bench sets its trials up as the robot's senses allow (perception names nothing)."""

from __future__ import annotations

import pytest


@pytest.mark.slow
def test_a_pour_trial_is_set_up_and_judged(capsys: pytest.CaptureFixture[str]) -> None:
    """One pour trial runs to the end: its set-up grasp finds the corn the set-up told memory
    about. When the set-up removed the belief instead, the look made a tentative instance of
    another name, every set-up grasp reported ObjectNotFound, and no pour ran at all."""
    from bench.skills_bench import main

    assert main(["--only", "pour", "--trials", "1"]) == 0
    out = capsys.readouterr().out
    rows = {line.split("|")[1].strip(): line for line in out.splitlines() if line.startswith("| ")}
    assert "pour" in rows, out
    grasp = [c.strip() for c in rows["grasp"].split("|")[1:-1]]
    assert grasp[1] == "1" and grasp[2] == "100%", rows["grasp"]  # the set-up grasp found the corn


@pytest.mark.slow
def test_the_fridge_trials_tell_memory_what_it_never_saw(capsys: pytest.CaptureFixture[str]) -> None:
    """The corn and the oil were never seen: a fridge trial that only looked made tentative
    instances of other names, and its grasp reported "memory knows no 'corn' to look for"."""
    from bench.skills_bench import main

    assert main(["--only", "fridge", "--trials", "1", "-v"]) == 0
    captured = capsys.readouterr()
    assert "memory knows no" not in captured.err, captured.err
    assert "corn (fridge shelf)" in captured.out and "oil (fridge shelf)" in captured.out
