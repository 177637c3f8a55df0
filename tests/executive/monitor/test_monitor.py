"""The monitor's decisions on a set-of-facts world: when it replans, repairs, replaces, gives up, stops."""

from __future__ import annotations

import pytest

from executive.monitor import (
    CauseKind,
    Execution,
    InvalidMonitorConfig,
    MonitorConfig,
    PlanMade,
    ReplanReason,
    RequestFinished,
    StepFinished,
    StepOutcome,
    TaskMonitor,
)
from tests.executive.monitor.fakes import (
    BfsPlanner,
    FakeState,
    FakeWorld,
    ScriptedExecutor,
    ScriptedReplacer,
    kitchen_actions,
)

START = {"(robotAt robot a)", "(objectAt cup b)", "(handEmpty hand)"}
GOAL = "(objectAt cup c)"


def make(script=None, *, facts=None, replacer=None, config=None, objects=("cup",)):
    world = FakeWorld(set(facts or START), kitchen_actions(objects=objects))
    world.entities |= set(objects)
    executor = ScriptedExecutor(world, script)
    planner = BfsPlanner(world)
    monitor = TaskMonitor(
        planner=planner, executor=executor, state=FakeState(world), replacer=replacer, config=config
    )
    return monitor, world, executor, planner


def outcomes(result):
    return [(s.action, s.outcome) for s in result.steps]


def test_plan_runs_to_the_goal_without_replans():
    monitor, world, executor, _ = make()
    result = monitor.run(GOAL)
    assert result.success and result.failure_reason is None and result.cause is None
    assert executor.executed == [
        "(move robot a b)",
        "(grasp robot hand cup b)",
        "(move robot b c)",
        "(place robot hand cup c)",
    ]
    assert all(s.outcome is StepOutcome.SUCCESS for s in result.steps)
    assert len(result.plans) == 1 and result.replans == ()
    assert "(objectAt cup c)" in world.facts
    assert result.timings["execution"] == pytest.approx(8.0)


def test_goal_that_already_holds_needs_no_step():
    monitor, _, executor, _ = make(facts={"(robotAt robot a)", "(objectAt cup c)", "(handEmpty hand)"})
    result = monitor.run(GOAL)
    assert result.success and result.steps == () and executor.executed == []


def test_skill_failure_keeps_the_rest_of_the_plan_when_it_still_works():
    fail = Execution(StepOutcome.FAILURE, 1.0, "the fingers slipped")
    monitor, _, executor, planner = make({"(grasp robot hand cup b)": [fail]})
    result = monitor.run(GOAL)
    assert result.success
    assert executor.executed.count("(grasp robot hand cup b)") == 2
    assert len(result.replans) == 1
    replan = result.replans[0]
    assert replan.reason is ReplanReason.SKILL_FAILED and replan.repaired
    assert "the fingers slipped" in replan.detail
    assert len(planner.goals) == 1  # repaired: no planner call
    assert result.steps[1].outcome is StepOutcome.FAILURE


def test_without_repair_a_failure_calls_the_planner_again_on_the_current_state():
    fail = Execution(StepOutcome.FAILURE, 1.0, "slipped")
    monitor, _, _, planner = make({"(grasp robot hand cup b)": [fail]}, config=MonitorConfig(repair=False))
    result = monitor.run(GOAL)
    assert result.success and len(planner.goals) == 2 and len(result.plans) == 2
    assert result.plans[1].why == "skill_failed"
    assert result.plans[1].steps[0] == "(grasp robot hand cup b)"  # planned from where the robot is


def test_missing_observable_effect_triggers_a_replan():
    monitor, _, _, _ = make({"(grasp robot hand cup b)": ["no_effect"]})
    result = monitor.run(GOAL)
    assert result.success
    missing = [s for s in result.steps if s.outcome is StepOutcome.EFFECT_MISSING]
    assert len(missing) == 1 and "(inHand cup hand)" in missing[0].missing
    assert result.replans[0].reason is ReplanReason.EFFECT_MISSING


def test_precondition_broken_by_someone_else_makes_a_new_plan():
    def human_moves_cup():
        world.facts.discard("(objectAt cup b)")
        world.facts.add("(objectAt cup a)")

    monitor, world, executor, planner = make()
    executor.script = {"(move robot a b)": [human_moves_cup]}
    result = monitor.run(GOAL)
    assert result.success
    refused = [s for s in result.steps if s.outcome is StepOutcome.PRECONDITION_FAILED]
    assert refused and refused[0].action == "(grasp robot hand cup b)"
    assert "(objectAt cup b)" in refused[0].missing
    assert result.replans[0].reason is ReplanReason.PRECONDITION_FAILED and not result.replans[0].repaired
    assert len(planner.goals) == 2
    assert result.plans[1].steps[:2] == ("(move robot b a)", "(grasp robot hand cup a)")


def test_changes_that_do_not_touch_the_plan_are_tolerated():
    def unrelated_change():
        world.facts.add("(objectAt saucer a)")

    monitor, world, executor, planner = make()
    executor.script = {"(move robot a b)": [unrelated_change]}
    result = monitor.run(GOAL)
    assert result.success and result.replans == () and len(planner.goals) == 1


def test_replans_are_bounded_and_the_reason_says_what_was_tried():
    fail = Execution(StepOutcome.FAILURE, 1.0, "gripper blocked")
    monitor, _, executor, _ = make(
        {"(grasp robot hand cup b)": [fail] * 10}, config=MonitorConfig(max_replans=2)
    )
    result = monitor.run(GOAL)
    assert not result.success and len(result.replans) == 2
    assert executor.executed.count("(grasp robot hand cup b)") == 3
    assert "gave up after 2 replans" in result.failure_reason
    assert "gripper blocked" in result.failure_reason
    cause = result.cause
    assert cause is not None and cause.kind is CauseKind.GAVE_UP
    assert cause.trigger is ReplanReason.SKILL_FAILED and cause.step == "(grasp robot hand cup b)"
    assert "cup" in cause.objects


def test_zero_replans_gives_up_at_the_first_failure():
    fail = Execution(StepOutcome.FAILURE, 1.0, "blocked")
    monitor, _, executor, _ = make({"(move robot a b)": [fail]}, config=MonitorConfig(max_replans=0))
    result = monitor.run(GOAL)
    assert not result.success and result.replans == () and executor.executed == ["(move robot a b)"]


def test_object_not_found_asks_the_replacement_manager_before_planning():
    def not_there():  # perception looked and did not see it: memory drops the cup
        world.entities.discard("cup")
        world.facts.discard("(objectAt cup b)")
        return Execution(StepOutcome.OBJECT_NOT_FOUND, 3.0, "no cup at b", missing_object="cup")

    replacer = ScriptedReplacer(not_found=["(objectAt mug c)"])
    facts = START | {"(objectAt mug a)"}
    monitor, world, _, planner = make(
        {"(grasp robot hand cup b)": [not_there]}, facts=facts, replacer=replacer, objects=("cup", "mug")
    )
    result = monitor.run(GOAL)
    assert result.success
    assert replacer.calls == [("rewrite", GOAL), ("not_found", "cup")]
    assert planner.goals[-1] == "(objectAt mug c)" and result.goal == "(objectAt mug c)"
    assert result.replans[0].reason is ReplanReason.OBJECT_NOT_FOUND and result.replans[0].replaced
    assert "(objectAt mug c)" in world.facts
    assert replacer.concluded == [True]


def test_object_not_found_without_a_replacement_stops_with_a_reason():
    def not_there():
        world.entities.discard("cup")
        return Execution(StepOutcome.OBJECT_NOT_FOUND, 3.0, "no cup at b", missing_object="cup")

    replacer = ScriptedReplacer(not_found=[None])
    monitor, world, _, _ = make({"(grasp robot hand cup b)": [not_there]}, replacer=replacer)
    result = monitor.run(GOAL)
    assert not result.success
    assert "could not find cup" in result.failure_reason and "no cluster left" in result.failure_reason
    assert result.cause is not None and result.cause.kind is CauseKind.NOT_FOUND
    assert result.cause.objects[0] == "cup"
    assert replacer.concluded == [False]


def test_stop_during_a_step_ends_the_request_stopped():
    monitor, _, executor, _ = make()

    def person_says_stop():
        monitor.stop()
        return Execution(StepOutcome.STOPPED, 0.5, "stopped")

    executor.script = {"(grasp robot hand cup b)": [person_says_stop]}
    result = monitor.run(GOAL)
    assert result.stopped and not result.success
    assert result.steps[-1].outcome is StepOutcome.STOPPED
    assert "stopped by the person" in result.failure_reason
    assert result.cause is not None and result.cause.kind is CauseKind.STOPPED
    assert executor.stops >= 1
    assert executor.executed[-1] == "(grasp robot hand cup b)" and len(executor.executed) == 2


def test_ctrl_c_stops_the_robot_and_reports_it():
    monitor, _, executor, _ = make()

    def ctrl_c():
        raise KeyboardInterrupt

    executor.script = {"(move robot b c)": [ctrl_c]}
    result = monitor.run(GOAL)
    assert result.stopped and executor.stops == 1
    assert "stopped by the person" in result.failure_reason
    assert result.steps[-1].action == "(move robot b c)" and result.steps[-1].outcome is StepOutcome.STOPPED
    # the monitor is usable again afterwards
    executor.script = {}
    assert monitor.run(GOAL).success


def test_unobservable_effects_are_written_to_memory():
    monitor, world, _, _ = make(facts={"(robotAt robot a)", "(inHand cup hand)"})
    result = monitor.run("(mixed cup)")
    assert result.success and "(mixed cup)" in world.facts
    assert result.steps[0].written == ("(mixed cup)",)


def test_earlier_goals_are_protected_and_undone_only_when_contradicted():
    facts = START | {"(objectAt mug a)"}
    monitor, world, _, planner = make(facts=facts, objects=("cup", "mug"))
    assert monitor.run(GOAL).success
    second = monitor.run("(objectAt mug b)")
    assert second.success
    assert "(objectAt cup c)" in planner.goals[-1]  # kept as part of the goal
    assert second.plans[0].protected == ("(objectAt cup c)",)
    assert "(objectAt cup c)" in world.facts
    third = monitor.run("(objectAt cup a)")
    assert third.success
    assert [u.literal for u in third.undone] == ["(objectAt cup c)"]
    assert "the new request wants cup at a" in third.undone[0].reason
    assert third.plans[0].undone and "undoing the earlier goal (objectAt cup c)" in third.plans[0].undone[0]
    assert "(objectAt mug b)" in third.plans[0].protected


def test_listeners_see_plans_steps_and_the_end():
    monitor, _, _, _ = make()
    events = []
    unsubscribe = monitor.subscribe(events.append)
    monitor.run(GOAL)
    kinds = [type(e).__name__ for e in events]
    assert kinds[0] == "RequestStarted" and kinds[-1] == "RequestFinished"
    assert sum(isinstance(e, StepFinished) for e in events) == 4
    assert kinds.index("PlanMade") < kinds.index("StepStarted")
    unsubscribe()
    monitor.run(GOAL)
    assert sum(isinstance(e, RequestFinished) for e in events) == 1
    assert isinstance(next(e for e in events if isinstance(e, PlanMade)), PlanMade)


def test_unsolvable_goal_fails_with_the_planner_reason():
    monitor, _, executor, _ = make()
    result = monitor.run("(objectAt cup nowhere)")
    assert not result.success and executor.executed == []
    assert "no plan for (objectAt cup nowhere)" in result.failure_reason
    assert result.cause is not None and result.cause.kind is CauseKind.NO_PLAN
    assert result.cause.names() >= {"cup", "nowhere"}


def test_errors_in_a_part_surface_from_run():
    monitor, _, _, planner = make()

    def broken(goal):
        raise RuntimeError("planner crashed")

    planner.plan = broken
    with pytest.raises(RuntimeError, match="planner crashed"):
        monitor.run(GOAL)


def test_a_skill_s_bug_ends_the_request_without_climbing_the_recovery_ladder():
    """The executor raises SkillCrashed for a bug in a skill state: no rung retries it."""
    from skills.errors import SkillCrashed

    def crash():
        raise SkillCrashed("OACExecutor", "run of OACExecutor/Action/Drive raised AttributeError: x")

    monitor, _, executor, _ = make({"(grasp robot hand cup b)": [crash]})
    with pytest.raises(SkillCrashed, match="AttributeError"):
        monitor.run(GOAL)
    assert executor.executed == ["(move robot a b)", "(grasp robot hand cup b)"]


@pytest.mark.parametrize("bad", [-1, 1.5, True])
def test_invalid_replan_bound_is_rejected(bad):
    with pytest.raises(InvalidMonitorConfig, match="max_replans"):
        MonitorConfig(max_replans=bad)


def test_executor_may_not_report_monitor_verdicts():
    with pytest.raises(ValueError, match="executor reports one of"):
        Execution(StepOutcome.EFFECT_MISSING)
    with pytest.raises(ValueError, match="sim_seconds"):
        Execution(StepOutcome.SUCCESS, -1.0)


def test_a_goal_that_holds_only_for_a_guess_is_not_reported_reached():
    monitor, world, _, _ = make(facts={"(robotAt robot a)", "(objectAt chair c)", "(handEmpty hand)"})
    world.guesses.add("chair")
    result = monitor.run("(objectAt chair c)")
    assert not result.success
    assert "never seen chair" in result.failure_reason
    assert result.cause is not None and result.cause.kind is CauseKind.ONLY_GUESSED
    assert result.cause.objects == ("chair",)


def test_a_step_failing_twice_is_tried_with_the_other_hand():
    world = FakeWorld(
        {"(robotAt robot a)", "(objectAt cup b)", "(handEmpty left)", "(handEmpty right)"},
        kitchen_actions(hands=("left", "right")),
        hands=("left", "right"),
    )
    world.entities |= {"left", "right"}
    stuck = Execution(StepOutcome.FAILURE, 1.0, "left elbow does not move")
    executor = ScriptedExecutor(world, {"(grasp robot left cup b)": [stuck] * 10})
    planner = BfsPlanner(world)
    monitor = TaskMonitor(planner=planner, executor=executor, state=FakeState(world))
    result = monitor.run(GOAL)
    assert result.success
    assert executor.executed.count("(grasp robot left cup b)") == 2
    assert (
        "(grasp robot right cup b)" in executor.executed and "(place robot right cup c)" in executor.executed
    )
    assert [r.repaired for r in result.replans] == [True, True]


def test_a_told_goal_literal_stays_achieved_when_its_object_is_lost():
    """The oil poured into the bowl stays there when the bottle is knocked away and lost:
    the replan after a later failure does not go looking for another bottle."""
    goal = "(and (contains bowl oil) (objectAt cup c))"

    def bottle_lost():
        world.entities.discard("oil")  # perception dropped it; the told relation remains
        return Execution(StepOutcome.FAILURE, 1.0, "the base was blocked")

    replacer = ScriptedReplacer(not_found=[None])
    monitor, world, _, _ = make(
        {"(move robot b c)": [bottle_lost]},
        facts=START | {"(contains bowl oil)"},
        replacer=replacer,
        objects=("cup", "oil", "bowl"),
    )
    world.told.add("(contains bowl oil)")
    result = monitor.run(goal)
    assert result.success, result.failure_reason
    assert ("not_found", "oil") not in replacer.calls
    assert len(result.replans) == 1 and not result.replans[0].replaced
    assert "(objectAt cup c)" in world.facts
