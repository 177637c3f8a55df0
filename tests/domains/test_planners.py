"""Planning the kitchen cases with every engine; every plan is checked by UP's plan validator."""

from __future__ import annotations

import os
import time
from pathlib import Path
from typing import Any

import pytest
from unified_planning.engines import ValidationResultStatus

from domains.errors import UnknownPlanner, UnknownPlannerOption
from domains.generate import build_model, inputs_from_memory, to_up
from domains.planners import (
    FallbackPlanner,
    FastDownwardPlanner,
    PlanStatus,
    PyperplanPlanner,
    default_planners,
)
from domains.planners.strips_search import search_plan
from domains.planning import plan_goal
from tests.domains.cases import CASES, SIX_GOALS, case, grasp_plates


def validate(memory: Any, goal: str, result: Any) -> Any:
    """UP's sequential plan validator on the full problem with the goal as given."""
    full = to_up(build_model(inputs_from_memory(memory), goal))
    with full.problem.environment.factory.PlanValidator(name="sequential_plan_validator") as validator:
        return validator.validate(full.problem, result.up_plan(full))


def validate_steps(memory: Any, goal: str, steps: list[tuple[str, tuple[str, ...]]]) -> Any:
    from unified_planning.plans import ActionInstance, SequentialPlan

    full = to_up(build_model(inputs_from_memory(memory), goal))
    names = {op: name for name, op in full.actions.items()}
    plan = SequentialPlan(
        [
            ActionInstance(full.problem.action(names[op]), tuple(full.problem.object(a) for a in args))
            for op, args in steps
        ]
    )
    with full.problem.environment.factory.PlanValidator(name="sequential_plan_validator") as validator:
        return validator.validate(full.problem, plan).status


@pytest.mark.parametrize("planner", ["auto", "fast-downward", "pyperplan"])
@pytest.mark.parametrize("name", SIX_GOALS)
def test_six_goals_plan_and_every_plan_validates(dinner_memory: Any, planner: str, name: str) -> None:
    c = case(name)
    c.setup(dinner_memory)
    result = plan_goal(dinner_memory, c.goal, planner=planner, timeout=60)
    assert result.status == "solved", result.reason
    assert validate(dinner_memory, c.goal, result).status == ValidationResultStatus.VALID


@pytest.mark.parametrize("c", [c for c in CASES if c.valid_plans or c.invalid_plans], ids=lambda c: c.name)
def test_catalogue_plans_validate_as_known(dinner_memory: Any, c: Any) -> None:
    c.setup(dinner_memory)
    for plan in c.valid_plans:
        assert validate_steps(dinner_memory, c.goal, plan) == ValidationResultStatus.VALID
    for plan in c.invalid_plans:
        assert validate_steps(dinner_memory, c.goal, plan) == ValidationResultStatus.INVALID


def test_unsolvable_is_a_status_not_an_exception(dinner_memory: Any) -> None:
    generated = to_up(build_model(inputs_from_memory(dinner_memory), "(graspable salad_bowl human_hand)"))
    for planner in (FastDownwardPlanner(), PyperplanPlanner()):
        result = planner.solve(generated, 30)
        assert result.status == PlanStatus.UNSOLVABLE and result.steps is None and result.time > 0


HARD_GOAL = (
    "(and (objectAt red_cup counter) (objectAt green_cup counter) (objectAt blue_cup sideboard)"
    " (objectAt plate_1 counter) (objectAt plate_2 dining_table) (objectAt salad_bowl sideboard)"
    " (objectAt sponge sideboard) (objectAt whisk dining_table) (inHand juice human_hand))"
)


def _hard_problem(memory: Any) -> Any:
    """Solvable, but too large for a blind search: the plates need the test-local grasp."""
    grasp_plates(memory)
    memory.working.tell("open", ("fridge_door",), True, source="test", time=memory.working.time)
    return to_up(build_model(inputs_from_memory(memory), HARD_GOAL))


def test_pyperplan_is_stopped_at_its_timeout(dinner_memory: Any) -> None:
    """pyperplan has no timeout of its own; the search checks the deadline as it works."""
    generated = _hard_problem(dinner_memory)
    result = PyperplanPlanner(search="bfs", heuristic="blind").solve(generated, 0.3)
    assert result.status == PlanStatus.TIMEOUT and "deadline" in result.message


def test_a_deadline_already_past_stops_the_search_at_its_first_expansion(dinner_memory: Any) -> None:
    """The clock is read on the first expansion, so no work goes on past a spent deadline.

    Counted in work units rather than seconds, so a loaded machine cannot fail it.
    """
    planner = PyperplanPlanner(search="bfs", heuristic="blind")
    prepared = planner.prepare(_hard_problem(dinner_memory))
    assert prepared is not None
    task, _ = prepared
    # The budget is a backstop: without the clock check the search ends on it, not forever.
    outcome = search_plan(task, "bfs", "blind", budget=100_000, deadline=time.perf_counter() - 1.0)
    assert outcome.stopped == "deadline" and outcome.plan is None
    assert outcome.work == len(task.operators)


def test_an_unknown_pyperplan_search_or_heuristic_is_named_with_the_known_ones(dinner_memory: Any) -> None:
    prepared = PyperplanPlanner().prepare(_hard_problem(dinner_memory))
    assert prepared is not None
    task, _ = prepared
    with pytest.raises(UnknownPlannerOption, match=r"search 'gfb'; did you mean 'gbf'\?.*known: .*astar"):
        search_plan(task, "gfb", "hff")
    with pytest.raises(UnknownPlannerOption, match=r"pyperplan heuristic 'h_ff'.*known: .*hff"):
        search_plan(task, "gbf", "h_ff")


def test_pyperplan_budget_stops_the_search_at_the_same_work_every_time(dinner_memory: Any) -> None:
    """The budget counts work, not time: the same problem stops at the same point, twice."""
    generated = _hard_problem(dinner_memory)
    planner = PyperplanPlanner(search="bfs", heuristic="blind", budget=50_000)
    first, second = planner.solve(generated, 30), planner.solve(generated, 30)
    assert first.status == second.status == PlanStatus.TIMEOUT
    assert "budget" in first.message
    assert first.details["work"] == second.details["work"] > 50_000


def test_auto_hands_over_to_fast_downward_when_the_budget_is_spent(dinner_memory: Any) -> None:
    goal = "(objectAt salad_bowl sideboard)"
    assert plan_goal(dinner_memory, goal, planner="auto").planner == "pyperplan"
    registry = default_planners()
    registry.register("starved", lambda: FallbackPlanner(fast=PyperplanPlanner(budget=10)))
    result = plan_goal(dinner_memory, goal, planner="starved", planners=registry)
    assert result.solved and result.planner == "fast-downward"


def test_auto_gives_the_same_plan_each_time(dinner_memory: Any) -> None:
    c = case("set_table_for_two")
    c.setup(dinner_memory)
    plans = {plan_goal(dinner_memory, c.goal, planner="auto", timeout=60).steps for _ in range(3)}
    assert len(plans) == 1


def test_fast_downward_runs_in_its_own_directory(
    dinner_memory: Any, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    work = tmp_path / "cwd"
    work.mkdir()
    monkeypatch.chdir(work)
    generated = to_up(build_model(inputs_from_memory(dinner_memory), "(objectAt salad_bowl sideboard)"))
    result = FastDownwardPlanner().solve(generated, 30)
    assert result.status == PlanStatus.SOLVED
    assert os.listdir(work) == []  # no output.sas, no plan file left behind


def test_planner_registry_names_and_unknown_planner() -> None:
    registry = default_planners()
    assert set(registry.names()) == {"auto", "fast-downward", "pyperplan"}
    with pytest.raises(UnknownPlanner) as info:
        registry.create("fast_downward")
    assert "did you mean 'fast-downward'" in str(info.value)


def test_result_reports_planner_and_timings(dinner_memory: Any) -> None:
    result = plan_goal(dinner_memory, "(objectAt salad_bowl sideboard)")
    assert result.planner in ("pyperplan", "fast-downward")
    assert {"generate", "planning", "total"} <= set(result.timings)
    assert result.timings["total"] >= result.timings["planning"] > 0
    body = result.to_json()
    assert body["status"] == "solved" and body["plan"][0].startswith("(move robot sideboard counter)")


def test_plans_prefer_seen_objects_over_hypotheses(dinner_memory: Any) -> None:
    """With the quantifier left to the planner, hypothesis-aware costs pick the seen cup."""
    import numpy as np

    from knowledge.geometry import Pose

    w = dinner_memory.working
    w.add_object(
        "guessed_cup",
        "cup",
        Pose.make((-0.4, 2.05, 0.95), (1.0, 0.0, 0.0, 0.0)),
        np.eye(3) * 0.05,
        existence=0.2,
        hypothesis_source="common_places",
        time=w.time,
    )
    goal = "(exists (?c - cup) (objectAt ?c dining_table))"
    for bind in (True, False):
        result = plan_goal(dinner_memory, goal, bind=bind, planner="fast-downward" if not bind else "auto")
        assert result.solved
        moved = {s.args[2] for s in result.steps if s.operator == "grasp"}
        assert "guessed_cup" not in moved and moved & {"red_cup", "green_cup", "blue_cup"}


def test_killing_a_fast_downward_worker_kills_its_whole_tree(dinner_memory: Any) -> None:
    """UP starts Fast Downward in its own session; one stopped at its deadline must not leave it running."""
    from domains.planners.worker import _descendants

    generated = to_up(build_model(inputs_from_memory(dinner_memory), "(objectAt salad_bowl sideboard)"))
    worker = FastDownwardPlanner().start(generated, 30)
    deadline = time.perf_counter() + 10
    tree: list[int] = []
    while time.perf_counter() < deadline and not tree:
        tree = _descendants(worker.process.pid)
        time.sleep(0.005)
    worker.kill()
    time.sleep(0.2)
    alive = [pid for pid in tree if Path(f"/proc/{pid}").exists() and "Z" not in _state(pid)]
    assert alive == []


def _state(pid: int) -> str:
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[-1].split()[0]
    except OSError:
        return "Z"


@pytest.mark.parametrize("planner", ["pyperplan", "fast-downward"])
def test_plan_does_not_depend_on_the_hash_seed(memory_home: Path, planner: str) -> None:
    """Set order changes with PYTHONHASHSEED; a plan must not (the same request, the same robot)."""
    import subprocess
    import sys

    plans = []
    for seed in ("0", "1", "2"):
        env = dict(os.environ, PYTHONHASHSEED=seed)
        proc = subprocess.run(
            [
                *(sys.executable, "-m", "executive.cli", "plan", "--goal", "(inHand juice human_hand)"),
                *("--planner", planner, "--no-replace", "--memory", str(memory_home)),
            ],
            capture_output=True,
            text=True,
            timeout=120,
            env=env,
        )
        assert proc.returncode == 0, proc.stderr
        steps = [line.strip() for line in proc.stdout.splitlines() if line.strip()[:1].isdigit()]
        assert steps, proc.stdout
        plans.append(steps)
    assert plans[0] == plans[1] == plans[2]
