"""The ``run --json`` report (ARCHITECTURE.md) and the simulator's verdict on a goal.

The report has exactly the fields the architecture names: ``success``, ``goal`` (as
planned, after replacement), ``replacements``, ``questions``, ``plans``, ``steps`` (action,
outcome, sim seconds, ...), ``replans``, ``failure_reason``, ``timings`` and ``world``. The
``world`` is the simulator's ground truth at the end, never the robot's memory, and
``success`` is the monitor's success *confirmed by that ground truth*: a run whose robot
believes it is done while the simulator shows otherwise is reported as failed, with the
literal that does not hold.
"""

from __future__ import annotations

import logging
from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from domains.goal.ast import And, Atom, Const, Formula, Not, to_text
from domains.goal.parser import parse_formula

if TYPE_CHECKING:
    from executive.monitor.monitor import RequestResult

__all__ = ["REPORT_FIELDS", "Verdict", "build_report", "judge_goal"]

logger = logging.getLogger(__name__)

#: The top-level fields of ``run --json``, in order.
REPORT_FIELDS = (
    "success",
    "goal",
    "replacements",
    "questions",
    "plans",
    "steps",
    "replans",
    "failure_reason",
    "timings",
    "world",
)

#: Predicates the simulator cannot judge (no sensor and no ground-truth field).
UNJUDGED = frozenset({"mixed", "cleaned", "robotAt", "graspable", "hasHand", "behind", "handEmpty"})


@dataclass(frozen=True)
class Verdict:
    """The simulator's verdict on a goal.

    Attributes:
        holds: every judged literal holds (True when nothing could be judged).
        failed: literals the ground truth contradicts.
        unjudged: literals the ground truth cannot decide (``mixed``, quantified parts).
    """

    holds: bool
    failed: tuple[str, ...]
    unjudged: tuple[str, ...]


def _literal(f: Formula, world: Mapping[str, Any], aliases: Mapping[str, str]) -> bool | None:
    positive = True
    if isinstance(f, Not):
        positive, f = False, f.arg
    if not isinstance(f, Atom) or not all(isinstance(t, Const) for t in f.args):
        return None
    args = [aliases.get(t.name, t.name) for t in f.args if isinstance(t, Const)]
    objects: Mapping[str, Any] = world.get("objects", {})
    doors: Mapping[str, Any] = world.get("doors", {})
    value: bool | None
    if f.predicate in UNJUDGED:
        return None
    if f.predicate == "objectAt" and args[0] in objects:
        o = objects[args[0]]
        value = args[1] in (o.get("on"), o.get("region")) and o.get("held_by") is None
    elif f.predicate == "inHand" and args[0] in objects:
        value = objects[args[0]].get("held_by") == args[1]
    elif f.predicate == "open" and args[0] in doors:
        value = bool(doors[args[0]].get("open"))
    elif f.predicate == "contains" and args[0] in objects:
        value = args[1] in objects[args[0]].get("contains", ())
    else:
        return None
    return value if positive else not value


def judge_goal(
    goal: Formula | str, world: Mapping[str, Any], aliases: Mapping[str, str] | None = None
) -> Verdict:
    """Check ``goal``'s ground literals against the simulator's ground truth ``world``.

    Args:
        goal: the goal as planned (memory names).
        world: ``GroundTruth.to_dict()``.
        aliases: memory name -> simulator name, where they differ; default: the world's
            ``aliases`` entry (what :func:`build_report` records there).
    """
    if aliases is None:
        aliases = world.get("aliases") or {}
    formula = parse_formula(goal) if isinstance(goal, str) else goal
    parts = list(formula.args) if isinstance(formula, And) else [formula]
    failed: list[str] = []
    unjudged: list[str] = []
    for part in parts:
        value = _literal(part, world, aliases or {})
        if value is None:
            unjudged.append(to_text(part))
        elif not value:
            failed.append(to_text(part))
    return Verdict(not failed, tuple(failed), tuple(unjudged))


def build_report(
    result: RequestResult,
    world: Mapping[str, Any] | None,
    *,
    aliases: Mapping[str, str] | None = None,
) -> dict[str, Any]:
    """The ``run --json`` object for one request.

    Args:
        result: what the monitor did.
        world: the simulator's ground truth at the end (``GroundTruth.to_dict()``); None
            when there is no simulator (then ``success`` is the monitor's alone).
        aliases: memory name -> simulator name for the verdict.
    """
    success = result.success
    failure_reason = result.failure_reason
    if world is not None and aliases:
        # memory names its instances itself: the judge's map of them onto the world's
        # objects travels with the world, so the report can be judged again
        world = {**world, "aliases": dict(aliases)}
    if world is not None and success:
        verdict = judge_goal(result.goal, world, aliases)
        if not verdict.holds:
            success = False
            failure_reason = (
                "the robot believed the goal was reached, but the simulator shows that "
                f"{', '.join(verdict.failed)} does not hold"
            )
    timings = {k: round(float(v), 4) for k, v in result.timings.items()}
    return {
        "success": success,
        "goal": result.goal,
        "replacements": [dict(r) for r in result.replacements],
        "questions": [dict(q) for q in result.questions],
        "plans": [p.to_dict() for p in result.plans],
        "steps": [s.to_dict() for s in result.steps],
        "replans": [r.to_dict() for r in result.replans],
        "failure_reason": failure_reason,
        "timings": timings,
        "world": dict(world) if world is not None else None,
    }
