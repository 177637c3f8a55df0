"""``taskexec run "SENTENCE" | --goal-file F | --goal EXPR``: one request, executed and monitored.

The request is understood (a sentence through ``executive.language``, or a goal given
directly), its symbols are resolved by the replacement manager, and the monitor plans and
executes it on the simulated robot, replanning within ``--max-replans``. ``--json`` prints
the report of docs/architecture.md (its ``world`` is the simulator's ground truth); ``--out DIR``
writes scene pictures before and after, the timeline plot and ``report.json``.
``--inject FAULT[@WHEN]`` schedules a simulator fault (``@TIME``: seconds after the start;
``@trigger=arg``: when the trigger fires). ``--responder NAME`` picks who answers the
questions put to the simulated person (``knows``: the scenario's beliefs, the default;
``prompt``: the person at the terminal, questions on stderr and answers read from stdin).
Exit status 0 when the goal was reached according to the simulator, 1 when not (the
report says why), 2 for bad input.
"""

from __future__ import annotations

import argparse
import json
import logging
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

from executive.cli_common import (
    add_answer_arguments,
    add_common_arguments,
    check_output_dir,
    open_memory,
    saying_what_memory_kept,
    seed,
)
from executive.commands.requests import Request, understand
from executive.commands.terminal import TerminalAnswers
from executive.errors import UsageError

if TYPE_CHECKING:
    from knowledge.memory import RobotMemory

__all__ = [
    "DEFAULT_RESPONDER",
    "add_responder_argument",
    "add_run_arguments",
    "print_progress",
    "register",
    "request_from_args",
    "use_responder",
]

logger = logging.getLogger(__name__)

#: The simulated person's responder when ``--responder`` is not given: the scenario's beliefs.
DEFAULT_RESPONDER = "knows"


def add_run_arguments(parser: argparse.ArgumentParser) -> None:
    """The flags ``run`` and ``demo`` share: seed, faults, answers, outputs, replan bound."""
    parser.add_argument(
        "--json", action="store_true", help="print the run report as one JSON object on stdout"
    )
    parser.add_argument(
        "--seed", type=seed, default=0, help="seed of the simulation's randomness (default 0)"
    )
    parser.add_argument(
        "--inject",
        action="append",
        default=[],
        metavar="FAULT[@WHEN]",
        help="schedule a simulator fault, e.g. drop_held@12 (12 s after the start) or "
        "human_closes_door@robot_near=fridge (repeatable)",
    )
    add_answer_arguments(
        parser, yes_help="accept every proposed object replacement", no_help="decline every replacement"
    )
    add_responder_argument(parser)
    parser.add_argument(
        "--out",
        type=Path,
        default=None,
        metavar="DIR",
        help="write scene pictures before/after, timeline.png and report.json here",
    )
    parser.add_argument(
        "--max-replans", type=int, default=5, metavar="N", help="replans allowed per request (default 5)"
    )


def _responder_name(text: str) -> str:
    """``--responder``'s value, checked against :data:`sim.human.RESPONDERS` (imported only here)."""
    from sim.human import RESPONDERS

    if text not in RESPONDERS:
        raise argparse.ArgumentTypeError(
            f"unknown responder {text!r} (choose from {', '.join(sorted(RESPONDERS))})"
        )
    return text


def add_responder_argument(parser: argparse.ArgumentParser) -> None:
    """``--responder NAME``: who answers the questions put to the simulated person (``args.responder``)."""
    parser.add_argument(
        "--responder",
        type=_responder_name,
        default=DEFAULT_RESPONDER,
        metavar="NAME",
        help="who answers the simulated person's questions, a name from sim.human.RESPONDERS: "
        "knows (default: what the scenario says the person believes), prompt (you: each question "
        "on stderr, your answer read from stdin), scripted (no script given: 'I don't know' to all)",
    )


def use_responder(session: Any, name: str) -> TerminalAnswers | None:
    """Give the simulated person of ``session`` (a ``RobotSession``) the responder ``name``.

    ``knows`` leaves the scenario's beliefs in place; ``prompt`` asks the terminal and
    returns the :class:`TerminalAnswers` to close at the end; any other registered name is
    built by its factory without arguments.
    """
    from sim.human import RESPONDERS, PromptResponder

    if name == DEFAULT_RESPONDER:
        return None
    human = session.robot.human
    if name == "prompt":
        answers = TerminalAnswers()
        human.responder = PromptResponder(ask=answers)
        return answers
    human.responder = RESPONDERS[name]()
    return None


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the ``run`` verb."""
    parser = subparsers.add_parser("run", help="execute one request on the simulated robot, monitored")
    add_common_arguments(parser)
    parser.add_argument(
        "sentence", nargs="*", help='the request in English, e.g. "put the salad bowl on the table"'
    )
    parser.add_argument(
        "--goal", metavar="EXPR", help='a goal expression, e.g. "(objectAt salad_bowl sideboard)"'
    )
    parser.add_argument("--goal-file", metavar="FILE", help="a .pddl or .yaml goal file")
    add_run_arguments(parser)
    parser.set_defaults(handler=_run)


def request_from_args(args: argparse.Namespace, memory: RobotMemory) -> Request:
    """The request named by the sentence, ``--goal`` or ``--goal-file`` (exactly one)."""
    given = [bool(args.sentence), args.goal is not None, args.goal_file is not None]
    if sum(given) != 1:
        raise UsageError("give exactly one of a sentence, --goal EXPR or --goal-file FILE")
    if args.goal_file is not None:
        from domains.goal import load_goal_file

        spec = load_goal_file(Path(args.goal_file))
        return Request(spec.text.strip(), {}, str(args.goal_file))
    if args.goal is not None:
        from domains.goal import parse_goal_text

        if not args.goal.strip():
            raise UsageError("--goal needs a goal expression")
        spec = parse_goal_text(args.goal, "--goal")
        return Request(spec.text.strip(), {}, "--goal")
    return understand(" ".join(args.sentence), memory)


def print_progress(event: Any) -> None:
    """A monitor listener printing one line per event to stderr."""
    from executive.monitor import describe

    line = describe(event)
    if line:
        print(line, file=sys.stderr, flush=True)


def _run(args: argparse.Namespace) -> int:
    from executive.monitor import MonitorConfig
    from executive.monitor.robot_session import RobotSession
    from executive.timeline import plot_timeline

    if args.max_replans < 0:
        raise UsageError(f"--max-replans must be >= 0, got {args.max_replans}")
    if args.out is not None:
        check_output_dir(args.out)
    memory = open_memory(args)
    try:
        with saying_what_memory_kept(memory):
            request = request_from_args(args, memory)
            session = RobotSession(
                memory, seed=args.seed, yes=args.yes, config=MonitorConfig(max_replans=args.max_replans)
            )
            answers = None
            try:
                answers = use_responder(session, args.responder)
                for fault in args.inject:
                    session.inject(fault)
                if args.out is not None:
                    session.render(args.out, "before")
                if not args.json:
                    session.monitor.subscribe(print_progress)
                result = session.request(request.goal, request.affordances)
                report = session.report(result)
                if args.out is not None:
                    session.render(args.out, "after")
                    plot_timeline([result], args.out / "timeline.png", title=request.goal)
                    (args.out / "report.json").write_text(json.dumps(report, indent=2), encoding="utf-8")
            finally:
                if answers is not None:
                    answers.close()
                session.close()
    finally:
        memory.close()
    if args.json:
        print(json.dumps(report))
    else:
        verdict = "goal reached" if report["success"] else f"not reached: {report['failure_reason']}"
        print(f"{request.goal}: {verdict}")
    cause = report.get("failure_cause") or {}
    if cause.get("kind") == "stopped":  # Ctrl-C or a stop request: what memory kept of the run
        print(f"taskexec run: stopped; {memory.longterm.recorded_summary()}", file=sys.stderr)
    return 0 if report["success"] else 1
