"""The monitor's replacement adapter on the real manager and memory: "object not found" handling."""

from __future__ import annotations

import numpy as np
import pytest

from domains.goal import parse_formula, to_text
from executive.monitor.adapters import DomainsPlanner, HumanResponder, ReplacementAdapter
from executive.replacement import FixedResponder, Question, SymbolReplacementManager
from knowledge.geometry import Pose
from sim.ground_truth import ground_truth

GOAL = parse_formula("(contains salad_bowl can_of_corn)")


def adapter(memory):
    return ReplacementAdapter(SymbolReplacementManager(), memory, FixedResponder(True))


def test_a_seen_instance_supersedes_the_hypothesis(dinner_memory):
    a = adapter(dinner_memory)
    first = a.rewrite(GOAL, {"can_of_corn": ["pour"]})
    hyp = first.hypotheses[0]
    assert hyp["name"] == "can_of_corn" and dinner_memory.working.has_object("can_of_corn")
    node = dinner_memory.prior.navigation.node(hyp["location"])
    cx, cy, cz = node.region.center
    dinner_memory.working.add_object(
        "corn",
        "can_of_corn",
        Pose.make((cx, cy, cz + 0.05), (1.0, 0.0, 0.0, 0.0)),
        np.eye(3) * 1e-4,
        time=dinner_memory.working.time,
    )
    again = a.object_not_found("can_of_corn", GOAL, {"can_of_corn": ["pour"]})
    assert to_text(again.goal) == "(contains salad_bowl corn)"
    assert not dinner_memory.working.has_object("can_of_corn")
    assert a.manager.trust(dinner_memory).strategy(hyp["source"]).successes == 1


def test_a_seen_instance_of_another_colour_does_not_supersede_the_guess(dinner_memory):
    """The green cup went missing and was guessed elsewhere; the blue cup seen meanwhile is
    no sighting of it (the person asked for the green one), so the guess is refuted and the
    next place guessed, and the goal keeps naming the green cup."""
    goal = parse_formula("(objectAt green_cup dining_table)")
    working = dinner_memory.working
    assert working.object("blue_cup").colour == "blue" and working.object("blue_cup").plannable
    working.lose("green_cup", working.time)  # a deliberate look found another object on its spot
    a = adapter(dinner_memory)
    first = a.object_not_found("green_cup", goal, {"green_cup": []})
    guess = a.manager.hypotheses.get("green_cup")  # guessed elsewhere, under its own name
    assert guess.status == "open" and working.object("green_cup").colour == "green"
    again = a.object_not_found("green_cup", goal, {"green_cup": []})
    assert to_text(again.goal) == "(objectAt green_cup dining_table)"
    assert guess.location in a.manager.hypotheses.refuted_places("green_cup")
    assert all(r["symbol"] != "blue_cup" for r in [*first.replacements, *again.replacements])


def test_one_look_settles_every_guess_it_answers(dinner_memory):
    """Looking into the fridge for the corn also shows the oil: both guesses give way at once."""
    both = parse_formula("(and (contains salad_bowl can_of_corn) (contains salad_bowl cooking_oil_bottle))")
    affordances = {"can_of_corn": ["pour"], "cooking_oil_bottle": ["pour"]}
    a = adapter(dinner_memory)
    first = a.rewrite(both, affordances)
    assert {h["name"] for h in first.hypotheses} == {"can_of_corn", "cooking_oil_bottle"}
    shelf = dinner_memory.prior.navigation.node("fridge_shelf").region.center
    for name, cls, dx in (("corn", "can_of_corn", -0.07), ("oil", "cooking_oil_bottle", 0.07)):
        dinner_memory.working.add_object(
            name,
            cls,
            Pose.make((shelf[0] + dx, shelf[1], shelf[2]), (1.0, 0.0, 0.0, 0.0)),
            np.eye(3) * 1e-4,
            time=dinner_memory.working.time,
        )
    again = a.object_not_found("can_of_corn", both, affordances)
    assert to_text(again.goal) == "(and (contains salad_bowl corn) (contains salad_bowl oil))"
    assert not dinner_memory.working.has_object("cooking_oil_bottle")


def test_an_unseen_hypothesis_is_refuted_and_the_next_place_tried(dinner_memory):
    a = adapter(dinner_memory)
    first = a.rewrite(GOAL, {"can_of_corn": ["pour"]}).hypotheses[0]
    again = a.object_not_found("can_of_corn", GOAL, {"can_of_corn": ["pour"]})
    assert to_text(again.goal) == "(contains salad_bowl can_of_corn)"
    second = a.manager.hypotheses.get("can_of_corn")
    assert second.status == "open" and second.location != first["location"]
    assert first["location"] in a.manager.hypotheses.refuted_places("can_of_corn")


def test_planner_adapter_plans_on_the_current_memory(dinner_memory):
    answer = DomainsPlanner(dinner_memory, planner="pyperplan").plan(
        parse_formula("(objectAt salad_bowl sideboard)")
    )
    assert answer.solved and [s.operator for s in answer.steps] == ["move", "grasp", "move", "place"]
    assert answer.planning_seconds > 0


def test_human_responder_uses_fixed_answers_and_the_persons_words():
    asked: list[str] = []

    def person(text: str) -> str:
        asked.append(text)
        return "I don't know" if "corn" in text else "yes, on the counter"

    confirm = Question("confirm", "May I use the juice?", "soda", "juice")
    assert HumanResponder(person, yes=False).confirm(confirm) is False and asked == []
    assert HumanResponder(person).confirm(confirm) is True
    assert HumanResponder(person).where(Question("where", "Where is the corn?", "corn")) is None
    assert (
        HumanResponder(person).where(Question("where", "Where is the oil?", "oil")) == "yes, on the counter"
    )


def test_reconcile_releases_what_memory_holds_but_the_gripper_does_not(dinner_memory):
    """The monitor's correction after a drop: memory follows the gripper sensor, not the plan."""
    from executive.monitor.adapters import OACStepExecutor
    from executive.monitor.recovery import Reconciled
    from sim.robot_interface import open_sim_robot

    robot = open_sim_robot(dinner_memory, seed=0)
    try:
        executor = OACStepExecutor(robot)
        working = dinner_memory.working
        assert executor.reconcile() == ()  # memory and grippers agree at the start
        working.attach("salad_bowl", "left_hand", robot.memory_time())
        assert not robot.gripper("left_hand").holding
        fixed = executor.reconcile()
        assert fixed == (Reconciled("left_hand", "salad_bowl", "released"),)
        assert working.attached_to("left_hand") == ()
        # the robot looked below the hand: the bowl (on the counter, out of view) was not
        # there, so memory no longer claims to know where it is: lost, kept for a search,
        # out of plans
        from knowledge.working.instances import Track

        bowl = working.object("salad_bowl")
        assert bowl.track is Track.LOST and not bowl.plannable
        assert executor.reconcile() == ()
    finally:
        robot.close()


def test_reconcile_keeps_what_a_hand_neither_holds_nor_senses_empty(dinner_memory, monkeypatch):
    """One pad pressed at a gap (a rim-held bowl pushed onto a table): no correction either way."""
    from executive.monitor.adapters import OACStepExecutor
    from sim.robot_interface import open_sim_robot
    from skills.interface import GripperReading

    robot = open_sim_robot(dinner_memory, seed=0)
    try:
        executor = OACStepExecutor(robot)
        working = dinner_memory.working
        working.attach("salad_bowl", "left_hand", robot.memory_time())
        real = robot.gripper

        def reading(hand: str) -> GripperReading:
            if hand != "left_hand":
                return real(hand)
            return GripperReading(hand, 0.116, 30.0, False, (21.7, 0.1), empty=False)

        monkeypatch.setattr(robot, "gripper", reading)
        assert executor.reconcile() == ()
        assert working.attached_to("left_hand") == ("salad_bowl",)
    finally:
        robot.close()


def test_reconcile_relocalizes_a_lost_object_the_robot_sees_below_its_hand(dinner_memory):
    from executive.monitor.adapters import OACStepExecutor
    from sim.robot_interface import open_sim_robot

    robot = open_sim_robot(dinner_memory, seed=0)
    try:
        executor = OACStepExecutor(robot)
        working = dinner_memory.working
        (hx, hy, _), _ = robot.hand_pose("right_hand")
        robot.world.set_object_pose("salad_bowl", (hx, hy, 0.05))  # it fell to the floor below the hand
        robot.wait(0.5)
        working.attach("salad_bowl", "right_hand", robot.memory_time())
        executor.reconcile()
        bowl = working.object("salad_bowl")
        where = ground_truth(robot.world).to_dict()["objects"]["salad_bowl"]["position"]
        assert bowl.attached_to is None and bowl.last_seen is not None
        assert np.linalg.norm(np.subtract(bowl.pose.position, where)) < 0.12
    finally:
        robot.close()


def test_planner_adapter_answers_unsolvable_when_memory_lost_a_goal_object(dinner_memory):
    """The bowl fell out of sight and was forgotten: the replan says so instead of raising."""
    dinner_memory.working.remove_object("salad_bowl")
    answer = DomainsPlanner(dinner_memory, planner="pyperplan").plan(
        parse_formula("(objectAt salad_bowl dining_table)")
    )
    assert answer.status == "unsolvable" and answer.missing == ("salad_bowl",)
    assert "salad bowl" in (answer.reason or "")


def test_a_bug_in_a_skill_state_is_raised_not_handed_to_the_recovery_ladder(dinner_memory, monkeypatch):
    """An AttributeError in a state is no failed step to retry: the executor halts the robot
    and raises SkillCrashed, naming the step, the state and the exception (its cause)."""
    from domains.planning import PlanStep
    from executive.monitor.adapters import OACStepExecutor
    from skills import move_platform
    from skills.errors import SkillCrashed
    from tests.skills.recording_robot import RecordingRobot

    def buggy(self, ctx, robot):
        return ctx.no_such_attribute

    monkeypatch.setattr(move_platform.FollowPath, "act", buggy)
    robot = RecordingRobot(dinner_memory)
    with pytest.raises(
        SkillCrashed, match=r"\(move robot .*\): run of OACExecutor/.* raised AttributeError"
    ) as caught:
        OACStepExecutor(robot).execute(PlanStep("move", ("robot", "sideboard", "counter")))
    assert isinstance(caught.value.__cause__, AttributeError)
    assert robot.names()[-1] == "stop"


def test_an_expected_error_in_a_skill_state_is_a_failed_step_with_its_reason(dinner_memory, monkeypatch):
    from domains.planning import PlanStep
    from executive.monitor.adapters import OACStepExecutor
    from executive.monitor.outcomes import StepOutcome
    from knowledge.errors import UnknownEntity
    from skills import move_platform
    from tests.skills.recording_robot import RecordingRobot

    def lost(self, ctx, robot):
        raise UnknownEntity("nowhere", "location", ("counter",))

    monkeypatch.setattr(move_platform.FollowPath, "act", lost)
    ex = OACStepExecutor(RecordingRobot(dinner_memory)).execute(
        PlanStep("move", ("robot", "sideboard", "counter"))
    )
    assert ex.outcome is StepOutcome.FAILURE
    assert "UnknownEntity: no location named 'nowhere'" in ex.reason
