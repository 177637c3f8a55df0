"""``taskexec plan --goal EXPR|--goal-file F [--planner NAME] [--json]``: plan, don't execute.

Prints the plan (one step a line), the status, the reason when the goal cannot be reached,
and the timings; ``--json`` prints the same as one JSON object. Exit status 0 when a plan
was found, 1 when the goal is unsolvable or the planner timed out, 2 for a malformed goal.
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from executive.cli_common import add_common_arguments, open_memory
from executive.errors import UsageError

__all__ = ["add_goal_arguments", "goal_from_args", "register"]


def add_goal_arguments(parser: argparse.ArgumentParser) -> None:
    """``--goal EXPR`` or ``--goal-file FILE`` (exactly one)."""
    group = parser.add_mutually_exclusive_group(required=True)
    group.add_argument(
        "--goal", metavar="EXPR", help='a goal expression, e.g. "(objectAt green_cup dining_table)"'
    )
    group.add_argument("--goal-file", metavar="FILE", help="a .pddl or .yaml goal file (see docs/goals.md)")


def goal_from_args(args: argparse.Namespace) -> Any:
    """The parsed goal (a ``GoalSpec``) named by ``--goal`` / ``--goal-file``."""
    from pathlib import Path

    from domains.goal import load_goal_file, parse_goal_text

    if args.goal_file:
        return load_goal_file(Path(args.goal_file))
    if args.goal is None or not args.goal.strip():
        raise UsageError("--goal needs a goal expression")
    return parse_goal_text(args.goal, "--goal")


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the ``plan`` verb."""
    from domains.planners import DEFAULT_PLANNER, default_planners

    parser = subparsers.add_parser("plan", help="plan for a goal on the current memory (nothing is executed)")
    add_common_arguments(parser)
    add_goal_arguments(parser)
    parser.add_argument(
        "--planner",
        choices=default_planners().names(),
        default=DEFAULT_PLANNER,
        help=f"planner engine (default: {DEFAULT_PLANNER}, a race of pyperplan and Fast Downward)",
    )
    parser.add_argument("--timeout", type=float, default=30.0, help="planning time limit [s] (default: 30)")
    parser.add_argument(
        "--no-prune", action="store_true", help="plan on the whole memory (no relevance pruning)"
    )
    parser.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    parser.set_defaults(handler=_plan)


def _plan(args: argparse.Namespace) -> int:
    from domains.planning import plan_goal

    spec = goal_from_args(args)
    if args.timeout <= 0:
        raise UsageError(f"--timeout must be positive, got {args.timeout:g}")
    memory = open_memory(args)
    try:
        result = plan_goal(
            memory, spec.goal, planner=args.planner, timeout=args.timeout, prune=not args.no_prune
        )
    finally:
        memory.close()
    if args.json:
        body = result.to_json()
        body["goal"] = spec.text.strip()
        print(json.dumps(body, indent=2))
    else:
        out = sys.stdout
        print(f"status: {result.status}", file=out)
        if result.solved:
            for k, step in enumerate(result.steps, start=1):
                print(f"{k:3d}. {step}", file=out)
        if result.reason:
            print(f"reason: {result.reason}", file=out)
        timings = ", ".join(f"{k} {v:.3f} s" for k, v in result.timings.items())
        print(f"planner: {result.planner or '-'}; {timings}", file=out)
    return 0 if result.solved else 1
