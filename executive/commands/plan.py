"""``taskexec plan "SENTENCE" | --goal EXPR | --goal-file F [--planner NAME] [--json]``: plan, don't execute.

The request is understood and its symbols are resolved by the replacement manager first,
exactly as ``taskexec run`` does before it plans (``--no-replace`` skips that and plans the
goal as written), so the plan shown is the plan the executive would start with. Prints
the replacements and hypotheses made, the plan (one step a line), the status, the reason
when the goal cannot be reached, and the timings; ``--json`` prints the same as one JSON
object. Exit status 0 when a plan was found, 1 when the goal is unsolvable, no
replacement was found or the planner timed out, 2 for a malformed goal.
"""

from __future__ import annotations

import argparse
import json
import logging
import sys
from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from executive.cli_common import add_answer_arguments, add_common_arguments, open_memory, positive_seconds
from executive.errors import UsageError

if TYPE_CHECKING:
    from domains.goal.ast import Formula
    from knowledge.memory import RobotMemory

__all__ = [
    "ResolvedGoal",
    "add_goal_arguments",
    "goal_from_args",
    "print_resolution",
    "register",
    "resolve_goal",
]

logger = logging.getLogger(__name__)


@dataclass(frozen=True)
class ResolvedGoal:
    """The goal to plan for and how the replacement manager came to it.

    Attributes:
        request: the goal as the person gave it (goal-language text).
        goal: the goal the planner gets (rewritten unless ``--no-replace``).
        replacements, hypotheses, questions: the manager's record (JSON-ready dicts).
        failure: why no replacement was found for a symbol (then ``goal`` is the request).
    """

    request: str
    goal: Formula
    replacements: tuple[Mapping[str, Any], ...] = ()
    hypotheses: tuple[Mapping[str, Any], ...] = ()
    questions: tuple[Mapping[str, Any], ...] = ()
    failure: str | None = None

    def as_dict(self) -> dict[str, Any]:
        return {
            "request": self.request,
            "replacements": [dict(r) for r in self.replacements],
            "hypotheses": [dict(h) for h in self.hypotheses],
            "questions": [dict(q) for q in self.questions],
            "replacement_failure": self.failure,
        }


def add_goal_arguments(parser: argparse.ArgumentParser) -> None:
    """A sentence, ``--goal EXPR`` or ``--goal-file FILE`` (exactly one), and the replacement flags."""
    parser.add_argument(
        "sentence", nargs="*", help='the request in English, e.g. "put the salad bowl on the sideboard"'
    )
    parser.add_argument(
        "--goal", metavar="EXPR", help='a goal expression, e.g. "(objectAt green_cup dining_table)"'
    )
    parser.add_argument("--goal-file", metavar="FILE", help="a .pddl or .yaml goal file (see docs/goals.md)")
    parser.add_argument(
        "--afford",
        action="append",
        default=[],
        metavar="WORD=VERB",
        help="an affordance hint for a goal word, as a sentence gives it (e.g. beverage=drink; repeatable)",
    )
    parser.add_argument(
        "--no-replace",
        action="store_true",
        help="use the goal as written (no symbol replacement, no hypotheses)",
    )
    add_answer_arguments(
        parser,
        yes_help="accept every proposed object replacement (default: the simulated person answers)",
        no_help="decline every object replacement",
    )


def goal_from_args(args: argparse.Namespace, memory: RobotMemory) -> tuple[str, dict[str, list[str]]]:
    """The goal text and affordance hints named by the sentence, ``--goal`` or ``--goal-file``.

    Raises:
        UsageError: not exactly one of them, or a malformed ``--afford``.
        GoalSyntaxError, NotUnderstood: the goal or sentence does not parse.
    """
    from executive.commands.run import request_from_args

    request = request_from_args(args, memory)
    affordances: dict[str, list[str]] = {k: list(v) for k, v in request.affordances.items()}
    if args.goal_file is not None:  # a YAML goal file's own hints
        from pathlib import Path

        from domains.goal import load_goal_file

        for word, verbs in load_goal_file(Path(args.goal_file)).affordances.items():
            affordances.setdefault(word, []).extend(verbs)
    for hint in args.afford:
        word, sep, verb = hint.partition("=")
        if not sep or not word.strip() or not verb.strip():
            raise UsageError(f"--afford needs WORD=VERB (e.g. beverage=drink), got {hint!r}")
        affordances.setdefault(word.strip(), []).append(verb.strip())
    return request.goal, affordances


def _scenario_responder(memory: RobotMemory, yes: bool | None) -> Any:
    """The responder ``run`` uses, without the simulator: yes/no from ``yes`` (None: the
    person answers), questions answered from what the scenario says the person knows."""
    from executive.monitor import HumanResponder
    from sim.human import KnowsResponder

    people = [a for a in memory.scenario.world.agents if a.kind == "human"]
    knows = dict(getattr(people[0], "knows", {}) or {}) if people else {}
    return HumanResponder(KnowsResponder(knows).answer if people else None, yes)


def resolve_goal(args: argparse.Namespace, memory: RobotMemory) -> ResolvedGoal:
    """Understand the request and, unless ``--no-replace``, run the replacement manager on it.

    The manager is driven through the monitor's own adapter (the call ``run`` makes before
    its first plan); hypotheses it makes go into ``memory``'s working memory, so the model
    built from ``memory`` afterwards holds them.

    Raises:
        UnknownSymbol: a goal word that is no entity, no class and has no affordance.
    """
    from domains.goal import parse_formula
    from executive.monitor.adapters import ReplacementAdapter
    from executive.replacement import ReplacementFailed, SymbolReplacementManager

    text, affordances = goal_from_args(args, memory)
    formula = parse_formula(text, source="--goal")
    if args.no_replace:
        return ResolvedGoal(text, formula)
    adapter = ReplacementAdapter(SymbolReplacementManager(), memory, _scenario_responder(memory, args.yes))
    try:
        resolution = adapter.rewrite(formula, affordances)
    except ReplacementFailed as exc:
        return ResolvedGoal(text, formula, failure=str(exc))
    return ResolvedGoal(
        text,
        resolution.goal,
        tuple(resolution.replacements),
        tuple(resolution.hypotheses),
        tuple(resolution.questions),
    )


def print_resolution(resolved: ResolvedGoal, out: Any = None) -> None:
    """The replacements, hypotheses and questions, one a line (nothing when there are none)."""
    from domains.goal.ast import to_text

    out = out or sys.stdout
    for r in resolved.replacements:
        print(
            f"replaced: {r['word']} -> {r['symbol']} ({r['kind']}, {r['source']}, "
            f"confidence {float(r['confidence']):.2f}): {r['explanation']}",
            file=out,
        )
    for h in resolved.hypotheses:
        print(f"hypothesis: {h['name']} ({h['class']}) at {h['location']} [{h['source']}]", file=out)
    for q in resolved.questions:
        print(f"asked: {q['question']} -> {q['answer']}", file=out)
    if resolved.replacements or resolved.hypotheses:
        print(f"goal: {to_text(resolved.goal)}", file=out)


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the ``plan`` verb.

    The planner's name is checked by the planner registry when the verb runs (UnknownPlanner
    lists the registered ones): listing them here imported unified-planning, 1.5 s of every
    ``taskexec --help``.
    """
    parser = subparsers.add_parser("plan", help="plan for a goal on the current memory (nothing is executed)")
    add_common_arguments(parser)
    add_goal_arguments(parser)
    parser.add_argument(
        "--planner",
        default="auto",  # domains.planners.DEFAULT_PLANNER
        metavar="NAME",
        help="planner engine: auto (pyperplan within a budget, then Fast Downward; the default), "
        "fast-downward, pyperplan, or another registered one",
    )
    parser.add_argument(
        "--timeout", type=positive_seconds, default=30.0, help="planning time limit [s] (default: 30)"
    )
    parser.add_argument(
        "--no-prune", action="store_true", help="plan on the whole memory (no relevance pruning)"
    )
    parser.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    parser.set_defaults(handler=_plan)


def _plan(args: argparse.Namespace) -> int:
    from domains.planning import PlanningResult, plan_goal

    memory = open_memory(args)
    try:
        resolved = resolve_goal(args, memory)
        if resolved.failure is not None:
            result = PlanningResult("unsolvable", reason=resolved.failure)
        else:
            result = plan_goal(
                memory, resolved.goal, planner=args.planner, timeout=args.timeout, prune=not args.no_prune
            )
    finally:
        memory.close()
    if args.json:
        from domains.goal.ast import to_text

        body = result.to_json()
        body["goal"] = to_text(resolved.goal)
        body.update(resolved.as_dict())
        print(json.dumps(body, indent=2))
    else:
        out = sys.stdout
        print_resolution(resolved, out)
        print(f"status: {result.status}", file=out)
        if result.solved:
            for k, step in enumerate(result.steps, start=1):
                print(f"{k:3d}. {step}", file=out)
        if result.reason:
            print(f"reason: {result.reason}", file=out)
        timings = ", ".join(f"{k} {v:.3f} s" for k, v in result.timings.items()) or "nothing planned"
        print(f"planner: {result.planner or '-'}; {timings}", file=out)
    return 0 if result.solved else 1
