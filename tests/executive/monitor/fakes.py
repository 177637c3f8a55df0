"""Small fakes of the monitor's seams: a set-of-facts world, a breadth-first planner over it,
a scripted executor and a scripted replacer. They let the monitor's decisions be tested
exactly (which replan, when, why) in milliseconds; the real parts are tested in
tests/executive/test_run.py and tests/scenarios/."""

from __future__ import annotations

import itertools
import time
from collections import deque
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

from domains.goal.ast import And, Formula, Not, to_text
from domains.goal.parser import parse_formula
from domains.planning import PlanStep
from executive.monitor import Execution, PlanAnswer, Resolution, StepOutcome
from executive.monitor.recovery import Reconciled
from executive.replacement.errors import ReplacementFailed, StrategyOutcome


@dataclass(frozen=True)
class Action:
    pre: frozenset[str]
    add: frozenset[str]
    delete: frozenset[str]
    hidden: frozenset[str] = frozenset()  # unobservable effects (written by the monitor)


def step_of(text: str) -> PlanStep:
    parts = text.strip("()").split()
    return PlanStep(parts[0], tuple(parts[1:]))


def kitchen_actions(
    places: Sequence[str] = ("a", "b", "c"),
    objects: Sequence[str] = ("cup",),
    hands: Sequence[str] = ("hand",),
) -> dict[str, Action]:
    """move / grasp / place / stir over a few places, objects and hands."""
    acts: dict[str, Action] = {}
    for x, y in itertools.permutations(places, 2):
        acts[f"(move robot {x} {y})"] = Action(
            frozenset({f"(robotAt robot {x})"}),
            frozenset({f"(robotAt robot {y})"}),
            frozenset({f"(robotAt robot {x})"}),
        )
    for h in hands:
        for o in objects:
            for x in places:
                acts[f"(grasp robot {h} {o} {x})"] = Action(
                    frozenset({f"(robotAt robot {x})", f"(objectAt {o} {x})", f"(handEmpty {h})"}),
                    frozenset({f"(inHand {o} {h})"}),
                    frozenset({f"(objectAt {o} {x})", f"(handEmpty {h})"}),
                )
                acts[f"(place robot {h} {o} {x})"] = Action(
                    frozenset({f"(robotAt robot {x})", f"(inHand {o} {h})"}),
                    frozenset({f"(objectAt {o} {x})", f"(handEmpty {h})"}),
                    frozenset({f"(inHand {o} {h})"}),
                )
            acts[f"(stir robot {h} {o})"] = Action(
                frozenset({f"(inHand {o} {h})"}), frozenset(), frozenset(), hidden=frozenset({f"(mixed {o})"})
            )
    return acts


def literals(goal: Formula) -> list[tuple[str, bool]]:
    parts = goal.args if isinstance(goal, And) else (goal,)
    out = []
    for p in parts:
        if isinstance(p, Not):
            out.append((to_text(p.arg), False))
        else:
            out.append((to_text(p), True))
    return out


@dataclass
class FakeWorld:
    facts: set[str]
    actions: dict[str, Action]
    entities: set[str] = field(default_factory=lambda: {"robot", "hand", "a", "b", "c", "cup"})
    guesses: set[str] = field(default_factory=set)
    told: set[str] = field(default_factory=set)  # facts memory holds as told relations
    hands: tuple[str, ...] = ("hand",)

    def holds(self, goal: Formula) -> bool:
        return all((lit in self.facts) == pos for lit, pos in literals(goal))

    def apply(self, action: str, *, observable: bool = True) -> None:
        act = self.actions[action]
        if observable:
            self.facts -= act.delete
            self.facts |= act.add


class FakeState:
    def __init__(self, world: FakeWorld) -> None:
        self.world = world
        self.refreshes = 0

    def refresh(self) -> None:
        self.refreshes += 1

    def unmet_preconditions(self, step: PlanStep) -> tuple[str, ...]:
        return tuple(sorted(self.world.actions[str(step)].pre - self.world.facts))

    def missing_effects(self, step: PlanStep) -> tuple[str, ...]:
        act = self.world.actions[str(step)]
        return tuple(sorted(act.add - self.world.facts)) + tuple(
            f"(not {d})" for d in sorted(act.delete & self.world.facts)
        )

    def write_unobservable(self, step: PlanStep) -> tuple[str, ...]:
        hidden = self.world.actions[str(step)].hidden
        self.world.facts |= hidden
        return tuple(sorted(hidden))

    def unmet_goal(self, goal: Formula) -> tuple[str, ...]:
        return tuple(
            lit if pos else f"(not {lit})" for lit, pos in literals(goal) if (lit in self.world.facts) != pos
        )

    def told(self, literal: Formula) -> bool:
        return to_text(literal) in self.world.told and self.world.holds(literal)

    def plan_reaches(self, steps: Sequence[PlanStep], goal: Formula) -> bool:
        facts = set(self.world.facts)
        for s in steps:
            act = self.world.actions[str(s)]
            if not act.pre <= facts:
                return False
            facts = (facts - act.delete) | act.add | act.hidden
        return all((lit in facts) == pos for lit, pos in literals(goal))

    def literal_holds(self, literal: Formula) -> bool:
        return self.world.holds(literal)

    def robot_hands(self) -> tuple[str, ...]:
        return tuple(self.world.hands)

    def guesses(self) -> frozenset[str]:
        return frozenset(self.world.guesses)

    def knows(self, name: str) -> bool:
        return name in self.world.entities

    def stranded(self, names: Sequence[str]) -> tuple[str, ...]:
        """Graspable objects memory knows that are at no place and in no hand."""
        objects = {a.strip("()").split()[3] for a in self.world.actions if a.startswith("(grasp")}
        placed = {
            f.strip("()").split()[1] for f in self.world.facts if f.startswith(("(objectAt", "(inHand"))
        }
        known = self.world.entities & objects
        return tuple(n for n in dict.fromkeys(names) if n in known and n not in placed)


class BfsPlanner:
    """Breadth-first search over the fake actions from the world's current facts."""

    def __init__(self, world: FakeWorld) -> None:
        self.world = world
        self.goals: list[str] = []

    def plan(self, goal: Formula) -> PlanAnswer:
        self.goals.append(to_text(goal))
        lits = literals(goal)
        start = frozenset(self.world.facts)

        def done(f: frozenset[str]) -> bool:
            return all((lit in f) == pos for lit, pos in lits)

        queue: deque[tuple[frozenset[str], tuple[str, ...]]] = deque([(start, ())])
        seen = {start}
        while queue:
            facts, path = queue.popleft()
            if done(facts):
                return PlanAnswer("solved", tuple(step_of(p) for p in path), planner="bfs")
            if len(path) >= 8:
                continue
            for name, act in self.world.actions.items():
                if act.pre <= facts:
                    nxt = frozenset((facts - act.delete) | act.add | act.hidden)
                    if nxt not in seen:
                        seen.add(nxt)
                        queue.append((nxt, (*path, name)))
        return PlanAnswer("unsolvable", reason="no sequence of actions reaches it", planner="bfs")


Script = Callable[[str, "ScriptedExecutor"], Execution | None]


class ScriptedExecutor:
    """Applies the action's effects to the world unless a script says otherwise.

    ``script``: action text -> list of what happens on its 1st, 2nd, ... run: an
    Execution (returned as is, no effects), "no_effect" (success reported, effects not
    applied), or a callable run before the (successful) action.
    """

    def __init__(
        self, world: FakeWorld, script: Mapping[str, list[object]] | None = None, seconds: float = 2.0
    ) -> None:
        self.world = world
        self.script = {k: list(v) for k, v in (script or {}).items()}
        self.seconds = seconds
        self.clock = 0.0
        self.executed: list[str] = []
        self.stops = 0

    def now(self) -> float:
        return self.clock

    def stop(self) -> None:
        self.stops += 1

    def execute(self, step: PlanStep) -> Execution:
        text = str(step)
        self.executed.append(text)
        self.clock += self.seconds
        todo = self.script.get(text)
        what = todo.pop(0) if todo else None
        if isinstance(what, Execution):
            return what
        if callable(what):
            result = what()
            if isinstance(result, Execution):
                return result
        self.world.apply(text, observable=what != "no_effect")
        return Execution(StepOutcome.SUCCESS, self.seconds)


class ScriptedReplacer:
    def __init__(
        self, rewrites: Mapping[str, str] | None = None, not_found: list[str | None] | None = None
    ) -> None:
        self.rewrites = dict(rewrites or {})
        self.not_found_answers = list(not_found or [])
        self.calls: list[tuple[str, str]] = []
        self.concluded: list[bool] = []

    def rewrite(self, goal: Formula, affordances: Mapping[str, Sequence[str]]) -> Resolution:
        self.calls.append(("rewrite", to_text(goal)))
        text = self.rewrites.get(to_text(goal), to_text(goal))
        return Resolution(parse_formula(text), ({"word": "w", "symbol": "s", "kind": "instance"},))

    def object_not_found(
        self, name: str, goal: Formula, affordances: Mapping[str, Sequence[str]]
    ) -> Resolution:
        self.calls.append(("not_found", name))
        answer = self.not_found_answers.pop(0) if self.not_found_answers else None
        if answer is None:
            raise ReplacementFailed(name, [StrategyOutcome("common_places", name, "no cluster left")])
        return Resolution(parse_formula(answer))

    def conclude(self, success: bool) -> None:
        self.concluded.append(success)


class RecoveringExecutor(ScriptedExecutor):
    """A scripted executor that can also look again, re-approach and reconcile (RecoveryActions).

    ``on_look``: called by ``reperceive`` (what perception finds when it looks again);
    ``corrections``: what ``reconcile`` reports, one tuple per call (then nothing);
    ``look_wall``: wall-clock seconds a look takes.
    """

    def __init__(
        self,
        world: FakeWorld,
        script: Mapping[str, list[object]] | None = None,
        *,
        on_look: Callable[[], None] | None = None,
        corrections: Sequence[tuple[Reconciled, ...]] = (),
        look_wall: float = 0.0,
    ) -> None:
        super().__init__(world, script)
        self.on_look = on_look
        self.corrections = list(corrections)
        self.look_wall = look_wall
        self.calls: list[str] = []
        self.settle_result: Execution | None = None  # what driving onto a landmark returns

    def reconcile(self) -> tuple[Reconciled, ...]:
        self.calls.append("reconcile")
        return self.corrections.pop(0) if self.corrections else ()

    def reperceive(self, step: PlanStep) -> Execution:
        self.calls.append(f"look {step}")
        time.sleep(self.look_wall)
        self.clock += 1.0
        if self.on_look is not None:
            self.on_look()
        return Execution(StepOutcome.SUCCESS, 1.0)

    def reapproach(self, step: PlanStep) -> Execution | None:
        self.calls.append(f"approach {step}")
        self.clock += 3.0
        return Execution(StepOutcome.SUCCESS, 3.0)

    def settle(self) -> Execution | None:
        self.calls.append("settle")
        return self.settle_result
