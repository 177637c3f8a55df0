"""The replanning fault suite: every simulator fault injected into the demo's sub-tasks.

Each :class:`FaultCase` names a sub-task of the dinner demo, what goes wrong (a simulator
fault by name and time/trigger, or a scenario variant where the robot's or the person's
beliefs are wrong), and whether recovery is possible in that world. A recoverable case
passes when the simulator's ground truth shows the goal reached; an unrecoverable one
when the run stops within the replan bound with a correct reason: the request's
structured cause (``report["failure_cause"]``, :class:`executive.monitor.FailureCause`)
is of an expected kind and names the object or location that is missing — never a
keyword found in the words. A case whose task fails without any fault (the chair: no
skill moves furniture) is no fault run: it is counted in its own category,
``impossible``, beside the recoverable and unrecoverable runs. After every run the
robot's memory must agree with what it last saw.

Shared by ``tests/scenarios/test_faults.py`` (a reduced set in CI) and
``bench/executive_bench.py`` (all cases, three seeds).
"""

from __future__ import annotations

import math
import shutil
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from executive.commands.demo import DINNER_TASKS

__all__ = [
    "CASES",
    "CATEGORIES",
    "CI_CASES",
    "KNOWN_FAILURES",
    "VARIANTS",
    "CaseOutcome",
    "FaultCase",
    "cause_matches",
    "memory_consistency",
    "run_case",
]

#: Scenario variants (YAML text extending the dinner scenario) for belief faults.
VARIANTS: dict[str, str] = {
    # the robot believes the salad bowl stands on the sideboard; it is on the counter
    "belief_wrong": """
scenario: dinner_bowl_misplaced
extends: dinner
beliefs:
  objects:
    - {name: salad_bowl, on: sideboard, xy: [0.55, 2.1]}
""",
    # the fridge door stands open, but the robot believes it is closed
    "door_belief_wrong": """
scenario: dinner_door_open_unknown
extends: dinner
world:
  doors:
    - {name: fridge_door, open: true}
beliefs:
  doors: {fridge_door: false}
""",
    # the person believes the oil is on the counter (wrong)
    "human_wrong": """
scenario: dinner_human_wrong
extends: dinner
world:
  agents:
    - {name: robot, kind: robot, at: sideboard, hands: [left_hand, right_hand]}
    - name: human
      kind: human
      pose: [0.5, -1.85, 1.5708]
      at: dining_table
      hands: [human_hand]
      knows: {oil: counter}
""",
}


#: How a case is counted: the goal can be reached despite the fault; the fault makes it
#: unreachable; the task cannot be done even without a fault (no fault run at all).
CATEGORIES = ("recoverable", "unrecoverable", "impossible")

#: Cause kinds (``CauseKind`` values) of a run that stops because an object is gone.
GONE = ("not_found", "no_plan", "gave_up")


@dataclass(frozen=True)
class FaultCase:
    """One fault run.

    Attributes:
        name: the case id.
        kind: the fault kind (a simulator fault name, or a variant name).
        task: index into ``DINNER_TASKS``.
        inject: fault texts for ``--inject`` (``@TIME`` from the request's start).
        variant: key into :data:`VARIANTS`, or None for the dinner scenario.
        recoverable: whether the world allows reaching the goal.
        impossible: the task fails even without the fault (then ``recoverable`` is False
            and the run is counted apart from the fault runs).
        causes: for a run that must stop, the cause kinds that are correct.
        names: for a run that must stop, entities one of which the cause must name
            (its objects or locations).
    """

    name: str
    kind: str
    task: int
    inject: tuple[str, ...] = ()
    variant: str | None = None
    recoverable: bool = True
    impossible: bool = False
    causes: tuple[str, ...] = field(default=())
    names: tuple[str, ...] = field(default=())

    def __post_init__(self) -> None:
        if self.impossible and self.recoverable:
            raise ValueError(f"case {self.name!r}: an impossible task is not recoverable")
        if not self.recoverable and not (self.causes and self.names):
            raise ValueError(f"case {self.name!r}: a run that must stop needs causes and names")

    @property
    def goal(self) -> str:
        return DINNER_TASKS[self.task].goal

    @property
    def category(self) -> str:
        """One of :data:`CATEGORIES`."""
        if self.impossible:
            return "impossible"
        return "recoverable" if self.recoverable else "unrecoverable"


CASES: tuple[FaultCase, ...] = (
    # 1. salad bowl to the sideboard
    FaultCase("bowl_dropped", "drop_held", 0, ("drop_held@grasped=salad_bowl",)),
    FaultCase("bowl_missed_once", "perception_miss", 0, ("perception_miss:object=salad_bowl@0",)),
    FaultCase("bowl_camera_blind", "camera_blind", 0, ("camera_blind:seconds=8@0",)),
    FaultCase(
        "bowl_moved_by_human",
        "human_moves_object",
        0,
        ("human_moves_object:object=salad_bowl,to=dining_table@0",),
    ),
    FaultCase(
        "bowl_removed",
        "remove_object",
        0,
        ("remove_object:object=salad_bowl@0",),
        recoverable=False,
        causes=GONE,
        names=("salad_bowl",),
    ),
    # 2. the salad with corn and oil
    FaultCase(
        "fridge_closed_by_human", "human_closes_door", 1, ("human_closes_door:door=fridge_door@grasped=corn",)
    ),
    FaultCase(
        "oil_removed",
        "remove_object",
        1,
        ("remove_object:object=oil@0",),
        recoverable=False,
        causes=GONE,
        names=("oil", "cooking_oil_bottle"),  # the instance, or the hypothesis of its class
    ),
    FaultCase("human_wrong_about_oil", "human_wrong", 1, variant="human_wrong"),
    FaultCase("corn_missed_once", "perception_miss", 1, ("perception_miss:object=corn@0",)),
    # 3. salad bowl to the dining table
    FaultCase("bowl_believed_elsewhere", "belief_wrong", 2, variant="belief_wrong"),
    FaultCase(
        "bowl_dropped_on_the_way",
        "drop_held",
        2,
        ("drop_held@robot_near=dining_table",),
        recoverable=False,
        causes=GONE,
        names=("salad_bowl",),
    ),
    FaultCase("left_elbow_stuck", "joint_stuck", 2, ("joint_stuck:joint=left_elbow@0",)),
    FaultCase("blind_at_the_table", "camera_blind", 2, ("camera_blind:seconds=5@robot_near=dining_table",)),
    # 4. the chair (the robot has no skill that moves furniture: impossible without a fault,
    # so these runs test only that the robot says why, not what a fault does)
    FaultCase(
        "chair_camera_blind",
        "camera_blind",
        3,
        ("camera_blind:seconds=5@0",),
        recoverable=False,
        impossible=True,
        causes=("unresolvable", "no_plan"),
        names=("chair",),
    ),
    FaultCase(
        "chair_joint_stuck",
        "joint_stuck",
        3,
        ("joint_stuck:joint=right_elbow@0",),
        recoverable=False,
        impossible=True,
        causes=("unresolvable", "no_plan"),
        names=("chair",),
    ),
    # 5. a beverage for the human
    FaultCase("juice_removed", "remove_object", 4, ("remove_object:object=juice@0",)),
    FaultCase(
        "juice_moved_by_human", "human_moves_object", 4, ("human_moves_object:object=juice,to=counter@0",)
    ),
    FaultCase("juice_dropped", "drop_held", 4, ("drop_held@grasped=juice",)),
    FaultCase(
        "fridge_closed_before",
        "human_closes_door",
        4,
        ("human_closes_door:door=fridge_door@robot_near=fridge",),
    ),
    FaultCase("right_elbow_stuck", "joint_stuck", 4, ("joint_stuck:joint=right_elbow@0",)),
    FaultCase("fridge_open_unknown", "door_belief_wrong", 4, variant="door_belief_wrong"),
)

#: The reduced set CI runs with seed 0 (recoverable and unrecoverable, five fault kinds;
#: juice_dropped needs the grasp of a lying carton, fridge_closed_by_human the oil bottle
#: knocked off the counter after its oil is in the bowl).
CI_CASES: tuple[str, ...] = (
    "fridge_closed_before",
    "right_elbow_stuck",
    "bowl_removed",
    "chair_camera_blind",
    "bowl_dropped",
    "juice_dropped",
    "fridge_closed_by_human",
)

#: CI cases that fail today for a reason outside the executive (checked strictly: once the
#: cause is fixed the test fails until the entry is removed).
KNOWN_FAILURES: dict[str, str] = {}


@dataclass(frozen=True)
class CaseOutcome:
    """What a fault run did, judged."""

    case: FaultCase
    seed: int
    reached: bool
    failure_reason: str | None
    cause: dict[str, Any] | None
    replans: int
    bound: int
    wall_seconds: float
    seconds_to_plan: tuple[float, ...]
    planning_seconds: tuple[float, ...]
    action_seconds: tuple[float, ...]
    inconsistencies: tuple[str, ...]
    report: dict[str, Any]

    @property
    def correct(self) -> bool:
        """Recoverable: goal reached. Otherwise: stopped within the bound with a cause of an
        expected kind that names one of the expected objects or locations."""
        if self.replans > self.bound:
            return False
        if self.case.recoverable:
            return self.reached
        return not self.reached and cause_matches(self.cause, self.case)


def cause_matches(cause: dict[str, Any] | None, case: FaultCase) -> bool:
    """Whether a report's ``failure_cause`` is of one of ``case.causes`` and names one of ``case.names``."""
    if cause is None or cause.get("kind") not in case.causes:
        return False
    named = set(cause.get("objects", ())) | set(cause.get("locations", ()))
    return bool(named & set(case.names))


def memory_consistency(
    memory: Any, truth: dict[str, Any], now: float, *, recent: float = 1.0, tolerance: float = 0.12
) -> list[str]:
    """Disagreements between memory and the simulator for what the robot saw last.

    Objects seen within ``recent`` seconds must be within ``tolerance`` metres of where the
    simulator has them; objects memory holds in a robot hand must be held by that hand;
    no open location hypothesis may outlive the request.
    """
    problems: list[str] = []
    objects = truth["objects"]
    aliases = truth.get("aliases") or {}  # memory's own names -> the world's (the judge's map)
    for obj in memory.working.objects():
        if obj.hypothesis_source is not None:
            problems.append(f"{obj.name}: hypothesis from {obj.hypothesis_source} left in memory")
            continue
        gt = objects.get(aliases.get(obj.name, obj.name))
        if gt is None:
            continue
        if obj.attached_to in ("left_hand", "right_hand"):
            if gt["held_by"] != obj.attached_to:
                problems.append(
                    f"{obj.name}: memory has it in {obj.attached_to}, the simulator in {gt['held_by']}"
                )
            continue
        if obj.last_seen is not None and now - obj.last_seen <= recent:
            d = math.dist(obj.pose.position, gt["position"])
            if d > tolerance:
                problems.append(
                    f"{obj.name}: seen {now - obj.last_seen:.1f} s ago {d:.2f} m from where it is"
                )
    return problems


def fresh_home(prior_store: Path, target: Path) -> Path:
    """A memory directory with the built ontology and nothing else."""
    from knowledge.prior.paths import PRIOR_STORE_NAME

    target.mkdir(parents=True, exist_ok=True)
    shutil.copy2(prior_store / PRIOR_STORE_NAME, target / PRIOR_STORE_NAME)
    return target


def run_case(case: FaultCase, seed: int, home: Path, *, max_replans: int = 5) -> CaseOutcome:
    """Run ``case`` once in a fresh session on memory directory ``home``."""
    from executive.monitor import MonitorConfig
    from executive.monitor.robot_session import RobotSession
    from knowledge.memory import RobotMemory
    from knowledge.scenario import load_scenario
    from knowledge.scenario.loader import load_scenario_text

    scenario = (
        load_scenario_text(VARIANTS[case.variant], case.variant) if case.variant else load_scenario("dinner")
    )
    memory = RobotMemory.open(home, scenario)
    t0 = time.perf_counter()
    try:
        session = RobotSession(memory, seed=seed, yes=True, config=MonitorConfig(max_replans=max_replans))
        try:
            for fault in case.inject:
                session.inject(fault)
            task = DINNER_TASKS[case.task]
            affordances: dict[str, list[str]] = {}
            for word, verb in task.affordances:
                affordances.setdefault(word, []).append(verb)
            result = session.request(task.goal, affordances)
            report = session.report(result)
            truth = report["world"]
            problems = memory_consistency(memory, truth, session.robot.memory_time())
        finally:
            session.close()
    finally:
        memory.close()
    wall = time.perf_counter() - t0
    return CaseOutcome(
        case=case,
        seed=seed,
        reached=bool(report["success"]),
        failure_reason=report["failure_reason"],
        cause=report.get("failure_cause"),
        replans=len(report["replans"]),
        bound=max_replans,
        wall_seconds=wall,
        seconds_to_plan=tuple(r["seconds_to_plan"] for r in report["replans"]),
        planning_seconds=tuple(p["seconds"] for p in report["plans"]),
        action_seconds=tuple(s["sim_seconds"] for s in report["steps"] if s["sim_seconds"] > 0),
        inconsistencies=tuple(problems),
        report=report,
    )


def select(names: Sequence[str]) -> tuple[FaultCase, ...]:
    by_name = {c.name: c for c in CASES}
    return tuple(by_name[n] for n in names)
