"""Why a request ended, in words a person can act on, and what the words are about.

Each function reads a run's record (and, where it can, the symbolic state of memory) and
returns a sentence or the names a cause is about; none of them changes anything. A
reason must be written even when memory cannot be read at that moment, so the parts
that read it log the failure and leave their sentence out.
"""

from __future__ import annotations

import logging

from domains.goal.ast import constants, to_text
from executive.monitor.outcomes import (
    ReplanReason,
)
from executive.monitor.protocols import PlanAnswer, SymbolicState
from executive.monitor.run_record import Failure, RunRecord
from knowledge.prior.naming import spoken

__all__ = [
    "corrections_text",
    "failure_names",
    "give_up_reason",
    "no_plan_names",
    "no_plan_reason",
    "stood_in_text",
    "stopped_reason",
    "stranded_text",
    "unseen_text",
]

logger = logging.getLogger(__name__)


def failure_names(failure: Failure) -> list[str]:
    """What a failure is about: the object that was missing, then the failed step's arguments."""
    names = [failure.missing_object] if failure.missing_object else []
    if failure.step is not None:
        names.extend(str(a) for a in failure.step.args)
    return names


def no_plan_names(run: RunRecord, answer: PlanAnswer, state: SymbolicState | None) -> list[str]:
    """What a missing plan is about: the goal's classes without an instance, the objects the
    plans used that now lie out of reach, then the goal's entities."""
    stranded: tuple[str, ...] = ()
    if state is not None:
        used = [a for plan in run.plans for text in plan.steps for a in text.strip("()").split()[1:]]
        try:
            stranded = state.stranded(used)
        except Exception:  # the cause must be written even if memory cannot be read now
            logger.exception("could not check for stranded objects")
    return [*answer.missing, *stranded, *sorted(constants(run.goal))]


def stopped_reason(run: RunRecord) -> str:
    where = f" during {run.results[-1].action}" if run.results else ""
    return f"stopped by the person{where}; the robot stopped its motions and waits for the next request"


def no_plan_reason(run: RunRecord, answer: PlanAnswer, state: SymbolicState | None = None) -> str:
    what = answer.reason or answer.status
    if answer.status == "timeout":
        return f"I found no plan for {to_text(run.goal)} in time ({what}); try a simpler request"
    tried = f" after {len(run.replans)} replans" if run.replans else ""
    stuck = (
        f" I stand between places and could not drive onto one ({run.stuck}); please help me move."
        if run.stuck
        else ""
    )
    what = what.rstrip(". ") + "."
    extra = "".join(
        (stood_in_text(run), unseen_text(run, state), corrections_text(run), stranded_text(run, state), stuck)
    )
    return f"there is no plan for {to_text(run.goal)}{tried}: {what}{extra}"


def stood_in_text(run: RunRecord) -> str:
    """Which objects of the request stood in for others (the person asked for the others: a
    reason that names only the stand-in does not say what became of their request)."""
    pairs = list(
        dict.fromkeys(
            (str(r.get("symbol")), str(r.get("word")))
            for r in run.replacements
            if r.get("kind") in ("object", "hypothesis") and r.get("word") != r.get("symbol")
        )
    )
    parts = [f"the {spoken(new)} stood in for the {spoken(old)}" for new, old in pairs]
    return f" {'; '.join(parts)[0].upper()}{'; '.join(parts)[1:]}." if parts else ""


def stranded_text(run: RunRecord, state: SymbolicState | None) -> str:
    """Objects the request's plans used that now lie where no operator reaches them (for reasons)."""
    if state is None:
        return ""
    used = [a for plan in run.plans for text in plan.steps for a in text.strip("()").split()[1:]]
    try:
        names = state.stranded(used)
    except Exception:  # the reason must be written even if memory cannot be read now
        logger.exception("could not check for stranded objects")
        return ""
    if not names:
        return ""
    what = ", ".join(f"the {spoken(n)}" for n in names)
    verb = "lies" if len(names) == 1 else "lie"
    return f" {what[0].upper()}{what[1:]} {verb} where I cannot reach (on no table or shelf; fallen?)."


def corrections_text(run: RunRecord) -> str:
    """What memory had to correct during the request (a dropped object explains many a missing plan)."""
    fixed = list(
        dict.fromkeys(
            [*(c for r in run.replans for c in r.corrections), *(c.text() for c in run.corrections)]
        )
    )
    return f" On the way: {'; '.join(fixed)}." if fixed else ""


def unseen_text(run: RunRecord, state: SymbolicState | None) -> str:
    """What of the goal the robot has only guessed so far, and where it already looked (for reasons)."""
    if state is None:
        return ""
    try:
        guessed = sorted(constants(run.goal) & state.guesses())
    except Exception:  # the reason must be written even if memory cannot be read now
        logger.exception("could not read the hypotheses for the reason")
        return ""
    parts = []
    for name in guessed:
        status: dict[str, str] = {}  # place -> its latest status (records are snapshots in time)
        for h in run.hypotheses:
            if h.get("name") == name:
                place = str(h.get("location"))
                status.pop(place, None)
                status[place] = str(h.get("status", "open"))
        before = [p for p, st in status.items() if st == "refuted"]
        open_now = [p for p, st in status.items() if st == "open"]
        last = open_now[-1] if open_now else None
        looked = f": it was not at {', '.join(before)}" if before else ""
        guess = f"; my last guess is {last}" if last else ""
        parts.append(f" I have never seen the {spoken(name)}{looked}{guess}.")
    return "".join(parts)


def give_up_reason(run: RunRecord, bound: int, state: SymbolicState | None = None) -> str:
    failure = run.failure
    assert failure is not None
    tried = "; ".join(f"{r.number}. {r.rung}: {r.detail}" for r in run.replans[-3:])
    need = ""
    if failure.reason is ReplanReason.SKILL_FAILED and failure.step is not None:
        need = f" Please check whether {failure.step} is possible, or help me with it."
    elif failure.reason is ReplanReason.EFFECT_MISSING:
        need = " Please check the scene; what I see does not match what I did."
    replans = "replan" if bound == 1 else "replans"
    unmet: tuple[str, ...] = ()
    if state is not None and run.planned is not None:
        try:
            unmet = state.unmet_goal(run.planned)
        except Exception:  # the reason must be written even if memory cannot be read now
            logger.exception("could not compute the unmet goal for the reason")
    left = f" Not reached: {', '.join(unmet)}." if unmet else ""
    return (
        f"I gave up after {bound} {replans}: {failure.detail}.{left}{stood_in_text(run)}"
        f"{unseen_text(run, state)}{corrections_text(run)}"
        f"{stranded_text(run, state)} "
        f"Last tries: {tried or 'none'}.{need}"
    )
