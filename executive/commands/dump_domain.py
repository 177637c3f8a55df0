"""``taskexec dump-domain "SENTENCE" | --goal EXPR | --goal-file F --out DIR``: write the PDDL files.

The replacement manager runs first (unless ``--no-replace``), as before ``taskexec run``
plans, so the files hold the hypotheses and the rewritten goal the executive would act
on; the replacements and hypotheses made are printed after the two paths. The files
describe the whole memory of the scenario (no relevance pruning unless ``--prune``), so a
person can run any PDDL planner on them or read what the robot knows.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from executive.cli_common import add_common_arguments, check_output_dir, open_memory
from executive.commands.plan import add_goal_arguments, print_resolution, resolve_goal

__all__ = ["register"]


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the ``dump-domain`` verb."""
    parser = subparsers.add_parser("dump-domain", help="write the generated PDDL domain and problem")
    add_common_arguments(parser)
    add_goal_arguments(parser)
    parser.add_argument("--out", type=Path, required=True, metavar="DIR", help="directory for the two files")
    parser.add_argument("--prune", action="store_true", help="keep only the constants the goal can need")
    parser.set_defaults(handler=_dump)


def _dump(args: argparse.Namespace) -> int:
    from domains.generate import build_model, inputs_from_memory, to_up
    from domains.pddl import dump
    from domains.relevance import relevant_constants

    check_output_dir(args.out)
    memory = open_memory(args)
    try:
        resolved = resolve_goal(args, memory)
        model = build_model(inputs_from_memory(memory), resolved.goal)
    finally:
        memory.close()
    if args.prune:
        model = model.restrict(relevant_constants(model))
    domain_path, problem_path = dump(to_up(model), args.out)
    print(domain_path)
    print(problem_path)
    print_resolution(resolved)
    if resolved.failure is not None:
        print(f"no replacement: {resolved.failure}")
    return 0
