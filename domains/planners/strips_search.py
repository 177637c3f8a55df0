"""pyperplan's searches on our STRIPS compilation, in process, within a counted work budget.

Why not UP's pyperplan engine: it writes the task out as PDDL objects and grounds it again
(we have already grounded and pruned it, :func:`domains.ground.compile_strips`), and it has
no way to stop a search, so it had to run in a forked process stopped by a wall-clock
deadline. A wall-clock deadline makes the planner's answer depend on the machine's load:
with Fast Downward joining after a head start, which engine answered first (and so which
plan the robot executed) changed from run to run on the same seed.

Here the search is bounded by *work*, counted deterministically: every expansion costs the
number of operators it tests for applicability and every heuristic evaluation the number
of relaxed operators it walks. The same problem therefore always ends the same way, with
the same plan or the same "budget spent", on any machine. A wall-clock deadline is still
checked (on the same counter) as a safety net for a caller's timeout.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from pyperplan.heuristics.blind import BlindHeuristic
from pyperplan.heuristics.relaxation import hAddHeuristic, hFFHeuristic, hMaxHeuristic
from pyperplan.search import (
    astar_search,
    breadth_first_search,
    greedy_best_first_search,
    weighted_astar_search,
)
from pyperplan.task import Operator, Task

from domains.errors import UnknownPlannerOption
from domains.ground import Fact, StripsTask

__all__ = ["HEURISTICS", "SEARCHES", "BudgetSpent", "SearchOutcome", "pyperplan_task", "search_plan"]

#: heuristic name -> pyperplan class (each is built from the task once per search)
HEURISTICS: dict[str, Callable[[Task], Any]] = {
    "hff": hFFHeuristic,
    "hadd": hAddHeuristic,
    "hmax": hMaxHeuristic,
    "blind": BlindHeuristic,
}

#: search name -> (function, whether it takes a heuristic)
SEARCHES: dict[str, tuple[Callable[..., Any], bool]] = {
    "gbf": (greedy_best_first_search, True),
    "wastar": (weighted_astar_search, True),
    "astar": (astar_search, True),
    "bfs": (breadth_first_search, False),
}

_GOAL_REACHED = "goal_reached"


class BudgetSpent(Exception):
    """Raised inside the search when its work budget or its deadline is used up."""

    def __init__(self, reason: str) -> None:
        super().__init__(reason)
        self.reason = reason


def _atom(fact: Fact, positive: bool = True) -> str:
    name = " ".join(fact)
    return name if positive else "not_" + name


def pyperplan_task(task: StripsTask) -> tuple[Task, dict[str, tuple[str, tuple[str, ...]] | None]]:
    """A pyperplan :class:`Task` of ``task`` and the map from operator names to ground actions.

    Complement atoms ``not_p`` are maintained for the facts in ``task.negated`` (set where
    the fact is false initially, swapped by every effect on the fact). A goal in several
    disjuncts gets one ``reach_goal_k`` operator per disjunct adding ``goal_reached``; those
    map to ``None``. Operators and facts keep the compilation's canonical order, since
    pyperplan breaks ties by the order it is given.
    """
    negated = task.negated
    operators: list[Operator] = []
    back: dict[str, tuple[str, tuple[str, ...]] | None] = {}
    facts: set[str] = set()
    for k, (ga, clause) in enumerate(task.actions):
        name = f"a{k}_{ga.operator}"
        pre = [_atom(f, sign) for f, sign in clause]
        add_facts = sorted(set(ga.add))
        del_facts = sorted(set(ga.delete) - set(add_facts))
        add = [_atom(f) for f in add_facts] + [_atom(f, False) for f in del_facts if f in negated]
        delete = [_atom(f) for f in del_facts] + [_atom(f, False) for f in add_facts if f in negated]
        operators.append(Operator(name, pre, add, delete))
        facts.update(pre, add, delete)
        back[name] = (ga.operator, ga.args)
    init = {_atom(f) for f in task.init}
    init.update(_atom(f, False) for f in negated if f not in task.init)
    if len(task.goal_clauses) == 1:
        goals = {_atom(f, sign) for f, sign in task.goal_clauses[0]}
    else:
        # no clause (goal false in every state): no reach_goal operator, the search fails
        goals = {_GOAL_REACHED}
        for k, clause in enumerate(task.goal_clauses):
            name = f"reach_goal_{k}"
            pre = [_atom(f, sign) for f, sign in clause]
            operators.append(Operator(name, pre, [_GOAL_REACHED], []))
            facts.update(pre)
            back[name] = None
    facts.update(init, goals)
    return Task("taskexec_strips", frozenset(facts), frozenset(init), frozenset(goals), operators), back


@dataclass(frozen=True)
class SearchOutcome:
    """How a bounded search ended.

    Attributes:
        plan: operator names in order; ``None`` when none was found.
        exhausted: the whole reachable space was searched without a plan (proven unsolvable).
        stopped: why the search stopped early (``"budget"`` or ``"deadline"``), else ``None``.
        work: the work units spent.
    """

    plan: tuple[str, ...] | None
    exhausted: bool
    stopped: str | None
    work: int


class _Counter:
    """The work meter shared by the task's successor generator and the heuristic."""

    def __init__(self, budget: int | None, deadline: float | None) -> None:
        self.budget = budget
        self.deadline = deadline
        self.work = 0
        self._next_clock = 0

    def spend(self, units: int) -> None:
        self.work += units
        if self.budget is not None and self.work > self.budget:
            raise BudgetSpent("budget")
        if self.deadline is not None and self.work >= self._next_clock:
            self._next_clock = self.work + 20_000
            if time.perf_counter() > self.deadline:
                raise BudgetSpent("deadline")


class _MeteredTask(Task):
    def __init__(self, task: Task, counter: _Counter) -> None:
        super().__init__(task.name, task.facts, task.initial_state, task.goals, task.operators)
        self._counter = counter
        self._cost = max(1, len(task.operators))

    def get_successor_states(self, state: Any) -> list[Any]:
        self._counter.spend(self._cost)
        return super().get_successor_states(state)


def search_plan(
    task: Task,
    search: str = "gbf",
    heuristic: str = "hff",
    *,
    budget: int | None = None,
    deadline: float | None = None,
) -> SearchOutcome:
    """Run pyperplan's ``search`` with ``heuristic`` on ``task`` within ``budget`` work units.

    ``deadline`` is a :func:`time.perf_counter` instant; reaching it stops the search like
    the budget does, but unlike the budget it depends on the machine, so callers that need
    the same answer every time should size the budget to end first.

    Raises:
        UnknownPlannerOption: an unknown search or heuristic name (the message lists the known ones).
    """
    if search not in SEARCHES:
        raise UnknownPlannerOption("pyperplan search", search, SEARCHES)
    if heuristic not in HEURISTICS:
        raise UnknownPlannerOption("pyperplan heuristic", heuristic, HEURISTICS)
    counter = _Counter(budget, deadline)
    metered = _MeteredTask(task, counter)
    fn, informed = SEARCHES[search]
    try:
        if informed:
            h = HEURISTICS[heuristic](metered)
            cost = max(1, len(task.operators))

            def metered_h(node: Any) -> Any:
                counter.spend(cost)
                return h(node)

            solution = fn(metered, metered_h)
        else:
            solution = fn(metered)
    except BudgetSpent as stop:
        return SearchOutcome(None, False, stop.reason, counter.work)
    if solution is None:
        return SearchOutcome(None, True, None, counter.work)
    return SearchOutcome(tuple(op.name for op in solution), False, None, counter.work)
