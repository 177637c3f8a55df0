"""The recovery ladder: each failure of the same step varies something, and every rung counts."""

from __future__ import annotations

import pytest

from domains.planning import PlanStep
from executive.monitor import Execution, MonitorConfig, ReplanReason, StepOutcome, TaskMonitor
from executive.monitor.errors import InvalidMonitorConfig
from executive.monitor.recovery import LADDERS, Reconciled, RecoveryActions, Rung, register_ladder, step_key
from tests.executive.monitor.fakes import (
    BfsPlanner,
    FakeState,
    FakeWorld,
    RecoveringExecutor,
    ScriptedReplacer,
    kitchen_actions,
)

GOAL = "(objectAt cup c)"


def two_hands(script=None, **kw):
    world = FakeWorld(
        {"(robotAt robot a)", "(objectAt cup b)", "(handEmpty left)", "(handEmpty right)"},
        kitchen_actions(hands=("left", "right")),
        hands=("left", "right"),
    )
    world.entities |= {"left", "right"}
    executor = RecoveringExecutor(world, script, **kw)
    planner = BfsPlanner(world)
    monitor = TaskMonitor(planner=planner, executor=executor, state=FakeState(world))
    return monitor, world, executor, planner


def test_the_fake_has_the_recovery_actions():
    _, _, executor, _ = two_hands()
    assert isinstance(executor, RecoveryActions)


def test_a_failed_grasp_is_retried_after_looking_again():
    fail = Execution(StepOutcome.FAILURE, 1.0, "fingers closed on nothing")
    monitor, _, executor, planner = two_hands({"(grasp robot left cup b)": [fail]})
    result = monitor.run(GOAL)
    assert result.success
    assert "look (grasp robot left cup b)" in executor.calls
    assert executor.executed.count("(grasp robot left cup b)") == 2  # the same step, after looking
    assert [r.rung for r in result.replans] == ["reperceive"] and result.replans[0].repaired
    assert len(planner.goals) == 1


def test_the_ladder_varies_something_on_every_failure_and_counts_each_rung():
    stuck = Execution(StepOutcome.FAILURE, 1.0, "elbow does not move")
    script = {"(grasp robot left cup b)": [stuck] * 10, "(grasp robot right cup b)": [stuck] * 10}
    monitor, _, executor, planner = two_hands(script)
    result = monitor.run(GOAL)
    assert not result.success
    assert [r.rung for r in result.replans] == ["reperceive", "other_hand", "reapproach", "replan", "replan"]
    assert len(result.replans) == 5  # the bound holds over all rungs
    assert "(grasp robot right cup b)" in executor.executed  # the other hand was tried
    assert any(c.startswith("approach (grasp robot") for c in executor.calls)
    assert len(planner.goals) == 3  # the first plan and two planner rungs
    assert executor.calls.count("settle") == 3  # onto a landmark before the first plan and each replanning
    assert "gave up after 5 replans" in result.failure_reason
    assert "Not reached: (objectAt cup c)" in result.failure_reason


def test_failures_of_the_same_step_with_either_hand_share_one_ladder():
    assert (
        step_key(PlanStep("grasp", ("robot", "left", "cup", "b")), ("left", "right")) == "(grasp robot cup b)"
    )
    assert (
        step_key(PlanStep("grasp", ("robot", "right", "cup", "b")), ("left", "right"))
        == "(grasp robot cup b)"
    )
    assert step_key(None, ("left",)) == "(end of plan)"


def test_a_missing_effect_is_verified_again_after_looking_without_running_the_skill_twice():
    def perception_catches_up():
        world.facts -= {"(objectAt cup b)", "(handEmpty left)"}
        world.facts.add("(inHand cup left)")

    monitor, world, executor, planner = two_hands(
        {"(grasp robot left cup b)": ["no_effect"]}, on_look=perception_catches_up
    )
    result = monitor.run(GOAL)
    assert result.success
    assert executor.executed.count("(grasp robot left cup b)") == 1
    assert [(r.reason, r.rung) for r in result.replans] == [(ReplanReason.EFFECT_MISSING, "reperceive")]
    outcomes = [s.outcome for s in result.steps if s.action == "(grasp robot left cup b)"]
    assert outcomes == [StepOutcome.EFFECT_MISSING, StepOutcome.SUCCESS]
    assert len(planner.goals) == 1


def test_a_missing_effect_that_looking_does_not_show_goes_to_the_planner():
    monitor, _, _, planner = two_hands({"(grasp robot left cup b)": ["no_effect"]})
    result = monitor.run(GOAL)
    assert result.success
    assert [r.rung for r in result.replans] == ["reperceive", "replan"]
    assert len(planner.goals) == 2


def test_time_spent_looking_is_robot_time_not_time_to_the_next_plan():
    fail = Execution(StepOutcome.FAILURE, 1.0, "slipped")
    monitor, _, _, _ = two_hands({"(grasp robot left cup b)": [fail]}, look_wall=0.2)
    result = monitor.run(GOAL)
    replan = result.replans[0]
    assert replan.recovery_seconds >= 0.2
    assert replan.seconds_to_plan < 0.1
    assert result.timings["execution"] >= 1.0  # the look's robot time is booked as execution


def test_memory_corrections_from_the_grippers_are_reported_with_the_replan():
    dropped = (Reconciled("left", "cup", "released"),)
    fail = Execution(StepOutcome.FAILURE, 1.0, "slipped")

    def drop():  # the cup falls back to b: the world (and perception) say so
        world.facts -= {"(inHand cup left)"}
        world.facts |= {"(objectAt cup b)", "(handEmpty left)"}
        return fail

    monitor, world, executor, _ = two_hands({"(move robot b c)": [drop]})
    executor.corrections = [(), (), (), dropped]  # reconciled before each check; the 4th is in recovery
    result = monitor.run(GOAL)
    assert result.success
    assert executor.calls.count("reconcile") >= 4
    corrected = [c for r in result.replans for c in r.corrections]
    assert corrected == ["cup is no longer in left (the gripper holds nothing)"]


def test_without_repair_every_failure_goes_to_the_planner():
    fail = Execution(StepOutcome.FAILURE, 1.0, "slipped")
    world = FakeWorld({"(robotAt robot a)", "(objectAt cup b)", "(handEmpty hand)"}, kitchen_actions())
    executor = RecoveringExecutor(world, {"(grasp robot hand cup b)": [fail]})
    planner = BfsPlanner(world)
    monitor = TaskMonitor(
        planner=planner, executor=executor, state=FakeState(world), config=MonitorConfig(repair=False)
    )
    result = monitor.run(GOAL)
    assert result.success and [r.rung for r in result.replans] == ["replan"]
    assert not any(c.startswith("look") for c in executor.calls)


def test_the_replace_rung_asks_for_the_next_hypothesis_of_a_guessed_object():
    fail = Execution(StepOutcome.FAILURE, 1.0, "nothing to grasp")
    world = FakeWorld({"(robotAt robot a)", "(objectAt cup b)", "(handEmpty hand)"}, kitchen_actions())
    world.guesses.add("cup")
    executor = RecoveringExecutor(world, {"(grasp robot hand cup b)": [fail] * 10})
    replacer = ScriptedReplacer(not_found=[None])
    config = MonitorConfig(ladders={ReplanReason.SKILL_FAILED: (Rung.REPLACE,)})
    monitor = TaskMonitor(
        planner=BfsPlanner(world), executor=executor, state=FakeState(world), replacer=replacer, config=config
    )
    result = monitor.run(GOAL)
    assert ("not_found", "cup") in replacer.calls
    assert not result.success and "could not find cup" in result.failure_reason


def test_ladders_are_registered_per_failure_kind():
    before = LADDERS[ReplanReason.GOAL_NOT_REACHED]
    try:
        register_ladder(ReplanReason.GOAL_NOT_REACHED, [Rung.REPLAN])
        assert LADDERS[ReplanReason.GOAL_NOT_REACHED] == (Rung.REPLAN,)
    finally:
        LADDERS[ReplanReason.GOAL_NOT_REACHED] = before
    with pytest.raises(InvalidMonitorConfig, match="ladder"):
        register_ladder(ReplanReason.GOAL_NOT_REACHED, [])
    with pytest.raises(InvalidMonitorConfig, match="ladder"):
        register_ladder(ReplanReason.GOAL_NOT_REACHED, ["replan"])  # type: ignore[list-item]


def test_not_found_for_an_object_memory_still_holds_tries_the_cheap_rungs_before_the_manager():
    nf = Execution(StepOutcome.OBJECT_NOT_FOUND, 3.0, "cup not seen", missing_object="cup")
    world = FakeWorld({"(robotAt robot a)", "(objectAt cup b)", "(handEmpty hand)"}, kitchen_actions())
    executor = RecoveringExecutor(world, {"(grasp robot hand cup b)": [nf, nf]})
    replacer = ScriptedReplacer()
    monitor = TaskMonitor(
        planner=BfsPlanner(world), executor=executor, state=FakeState(world), replacer=replacer
    )
    result = monitor.run(GOAL)
    assert result.success
    assert [r.rung for r in result.replans] == ["reapproach", "reperceive"]
    assert ("not_found", "cup") not in replacer.calls
    assert "approach (grasp robot hand cup b)" in executor.calls


def test_giving_up_on_a_guessed_object_says_where_the_robot_already_looked():
    from domains.goal import parse_formula
    from executive.monitor import Resolution

    class Guessing:
        def __init__(self):
            self.places = ["b", "a"]  # a, then b again
            self.now = "b"

        def rewrite(self, goal, affordances):
            return Resolution(
                parse_formula(GOAL), hypotheses=({"name": "cup", "location": "b", "status": "open"},)
            )

        def object_not_found(self, name, goal, affordances):
            old = self.now
            self.now = self.places.pop()
            world.facts.add(f"(objectAt cup {self.now})")
            records = ({"name": "cup", "location": old, "status": "refuted"},)
            return Resolution(
                parse_formula(GOAL), hypotheses=(*records, {"name": "cup", "location": self.now})
            )

        def conclude(self, success):
            pass

    def not_there():
        world.facts -= {"(objectAt cup b)", "(objectAt cup a)"}
        return Execution(StepOutcome.OBJECT_NOT_FOUND, 1.0, "no cup", missing_object="cup")

    world = FakeWorld({"(robotAt robot a)", "(objectAt cup b)", "(handEmpty hand)"}, kitchen_actions())
    world.guesses.add("cup")
    script = {"(grasp robot hand cup b)": [not_there] * 3, "(grasp robot hand cup a)": [not_there] * 3}
    executor = RecoveringExecutor(world, script)
    monitor = TaskMonitor(
        planner=BfsPlanner(world),
        executor=executor,
        state=FakeState(world),
        replacer=Guessing(),
        config=MonitorConfig(max_replans=2),
    )
    result = monitor.run(GOAL)
    assert not result.success
    assert [r.rung for r in result.replans] == ["replace", "replace"]
    assert "I have never seen the cup: it was not at a; my last guess is b" in result.failure_reason


def test_a_hypothesis_superseded_where_it_was_guessed_keeps_the_plan_with_the_new_name():
    def seen_as_mug():  # looking for the guessed cup, the robot sees a mug there instead
        world.entities.discard("cup")
        world.facts.discard("(objectAt cup b)")
        world.facts.add("(objectAt mug b)")
        return Execution(StepOutcome.OBJECT_NOT_FOUND, 1.0, "no cup", missing_object="cup")

    world = FakeWorld(
        {"(robotAt robot a)", "(objectAt cup b)", "(handEmpty hand)"}, kitchen_actions(objects=("cup", "mug"))
    )
    world.entities |= {"mug"}
    world.guesses.add("cup")
    executor = RecoveringExecutor(world, {"(grasp robot hand cup b)": [seen_as_mug]})
    replacer = ScriptedReplacer(not_found=["(objectAt mug c)"])
    planner = BfsPlanner(world)
    monitor = TaskMonitor(planner=planner, executor=executor, state=FakeState(world), replacer=replacer)
    result = monitor.run(GOAL)
    assert result.success and result.goal == "(objectAt mug c)"
    assert len(planner.goals) == 1  # no second planner call
    assert result.plans[1].planner == "repair" and result.plans[1].steps[0] == "(grasp robot hand mug b)"
    assert result.replans[0].replaced and result.replans[0].repaired


def test_renaming_is_found_only_between_goals_of_the_same_shape():
    from domains.goal import parse_formula
    from executive.monitor.monitor import _renaming

    old = parse_formula("(and (contains bowl can_of_corn) (contains bowl oil_bottle) (mixed bowl))")
    new = parse_formula("(and (contains bowl corn) (contains bowl oil) (mixed bowl))")
    assert _renaming(old, new) == {"can_of_corn": "corn", "oil_bottle": "oil"}
    assert _renaming(old, old) == {}
    assert _renaming(old, parse_formula("(contains bowl corn)")) is None
    assert (
        _renaming(parse_formula("(and (on a b) (on a c))"), parse_formula("(and (on x b) (on y c))")) is None
    )


def test_a_robot_stuck_between_places_says_so_when_there_is_no_plan():
    world = FakeWorld({"(objectAt cup b)", "(handEmpty hand)"}, kitchen_actions())  # robotAt nowhere
    executor = RecoveringExecutor(world)
    executor.settle_result = Execution(StepOutcome.FAILURE, 2.0, "the base is blocked by the fridge door")
    monitor = TaskMonitor(planner=BfsPlanner(world), executor=executor, state=FakeState(world))
    result = monitor.run(GOAL)
    assert not result.success and executor.calls[0] == "settle"
    assert "could not drive onto one (the base is blocked by the fridge door)" in result.failure_reason


def test_a_reason_for_no_plan_tells_what_memory_corrected_on_the_way():
    def falls_to_the_floor():  # out of reach of every operator
        world.facts -= {"(inHand cup left)"}
        world.facts.add("(handEmpty left)")
        return Execution(StepOutcome.FAILURE, 1.0, "slipped")

    monitor, world, executor, _ = two_hands({"(move robot b c)": [falls_to_the_floor]})
    executor.corrections = [(), (), (), (Reconciled("left", "cup", "released"),)]
    result = monitor.run(GOAL)
    assert not result.success
    assert "there is no plan" in result.failure_reason
    assert "On the way: cup is no longer in left (the gripper holds nothing)." in result.failure_reason
    assert "The cup lies where I cannot reach" in result.failure_reason


def test_no_plan_because_a_goal_object_left_memory_asks_the_replacement_manager():
    world = FakeWorld({"(robotAt robot a)", "(objectAt cup b)", "(handEmpty hand)"}, kitchen_actions())
    replacer = ScriptedReplacer(rewrites={GOAL: "(objectAt mug c)"}, not_found=[GOAL])  # mug: never in memory
    planner = BfsPlanner(world)
    monitor = TaskMonitor(
        planner=planner, executor=RecoveringExecutor(world), state=FakeState(world), replacer=replacer
    )
    result = monitor.run(GOAL)
    assert result.success and result.goal == GOAL
    assert ("not_found", "mug") in replacer.calls
    assert result.replans[0].reason is ReplanReason.OBJECT_NOT_FOUND and result.replans[0].rung == "replace"


def test_the_other_hand_exchanges_the_hands_in_the_rest_of_the_plan():
    """A rest that uses both hands stays valid: what the left did later, the right does now."""
    from executive.monitor import PlanAnswer
    from tests.executive.monitor.fakes import step_of

    world = FakeWorld(
        {
            "(robotAt robot b)",
            "(objectAt cup b)",
            "(objectAt mug b)",
            "(handEmpty left)",
            "(handEmpty right)",
        },
        kitchen_actions(objects=("cup", "mug"), hands=("left", "right")),
        hands=("left", "right"),
    )
    world.entities |= {"left", "right", "mug"}
    plan = [
        "(grasp robot right cup b)",
        "(grasp robot left mug b)",
        "(move robot b c)",
        "(place robot right cup c)",
        "(place robot left mug c)",
    ]

    class FixedPlanner:
        def plan(self, goal):
            return PlanAnswer("solved", tuple(step_of(t) for t in plan), planner="fixed")

    stuck = Execution(StepOutcome.FAILURE, 1.0, "right elbow does not move")
    executor = RecoveringExecutor(world, {"(grasp robot right cup b)": [stuck] * 10})
    monitor = TaskMonitor(planner=FixedPlanner(), executor=executor, state=FakeState(world))
    result = monitor.run("(and (objectAt cup c) (objectAt mug c))")
    assert result.success, result.failure_reason
    assert [r.rung for r in result.replans] == ["reperceive", "other_hand"]
    assert executor.executed[-5:] == [
        "(grasp robot left cup b)",
        "(grasp robot right mug b)",
        "(move robot b c)",
        "(place robot left cup c)",
        "(place robot right mug c)",
    ]


def test_a_reason_names_the_object_a_stand_in_replaced():
    """The person asked for the green cup; a reason that names only the blue cup taken in its
    place does not say what became of their request."""
    from types import SimpleNamespace

    from executive.monitor.reasons import stood_in_text as _stood_in

    run = SimpleNamespace(
        replacements=[
            {"word": "green_cup", "symbol": "blue_cup", "kind": "object"},
            {"word": "green_cup", "symbol": "blue_cup", "kind": "object"},  # told twice: said once
            {"word": "cup", "symbol": "red_cup", "kind": "instance"},  # a class word filled in
            {"word": "bowl", "symbol": "bowl", "kind": "hypothesis"},  # a guess under its own name
        ]
    )
    assert _stood_in(run) == " The blue cup stood in for the green cup."  # type: ignore[arg-type]
    assert _stood_in(SimpleNamespace(replacements=[])) == ""  # type: ignore[arg-type]
