"""``taskexec do OPERATOR ARG...``: run one fully parametrized operator, no planning (direct command mode).

The operator comes from the long-term memory's operator library; its statechart runs on
the simulated robot of the scenario through the OAC executor (which also updates the
operator's statistics and stores the experiment). ``--before "OPERATOR ARG..."`` runs
other operators first (for example a grasp before a place). Prints the outcome and the
simulator's ground truth; ``--json`` prints one JSON object instead. Exit status 0 when
the (last) operator succeeded, 1 when it did not, 2 for bad input.
"""

from __future__ import annotations

import argparse
import json
import logging
import sys
from typing import Any

from executive.cli_common import (
    add_common_arguments,
    open_memory,
    operator_call,
    saying_what_memory_kept,
    seed,
)
from executive.errors import UsageError
from knowledge.errors import UnknownEntity

__all__ = ["register"]

logger = logging.getLogger(__name__)


def register(subparsers: Any) -> None:
    """Add the ``do`` verb."""
    parser = subparsers.add_parser("do", help="run one operator with all its arguments, no planning")
    add_common_arguments(parser)
    parser.add_argument("operator", metavar="OPERATOR", help="operator name (move, grasp, place, open, ...)")
    parser.add_argument("arguments", nargs="*", metavar="ARG", help="the operator's arguments, in order")
    parser.add_argument(
        "--before",
        action="append",
        type=operator_call,
        default=[],
        metavar='"OPERATOR ARG..."',
        help="an operator to run first (repeatable, in order)",
    )
    parser.add_argument("--seed", type=seed, default=0, help="seed of the simulation's randomness")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.set_defaults(handler=_do)


def _do(args: argparse.Namespace) -> int:
    from domains.planning import PlanStep
    from executive.monitor.symbolic import MemoryState
    from executive.report import judged_world
    from sim.robot_interface import open_sim_robot
    from skills.library import OperatorResult, execute_operator
    from skills.oac import bind_arguments, find_operator

    steps = [*args.before, [args.operator, *args.arguments]]
    memory = open_memory(args)
    try:
        with saying_what_memory_kept(memory):
            library = memory.longterm.operators()
            for step in steps:  # check every step before anything is built or moves
                bind_arguments(find_operator(library, step[0]), step[1:])
            state = MemoryState(memory)

            def cannot_start(step: list[str]) -> str | None:
                """Why memory says ``step`` cannot start now, as the monitor checks a step (a
                grasp "from the counter" of a cup memory has on the sideboard cannot start)."""
                state.refresh()
                known = state.model.names.entity_to_pddl
                for name in step[1:]:
                    if name not in known:
                        raise UnknownEntity(name, "entity", known)
                unmet = state.unmet_preconditions(PlanStep(step[0], tuple(step[1:])))
                if not unmet:
                    return None
                return f"({' '.join(step)}) cannot start: memory says {'; '.join(unmet)} does not hold"

            why = cannot_start(steps[0])  # refused before the simulator is built
            if why is not None:
                raise UsageError(why + "; nothing was run or recorded")
            robot = open_sim_robot(memory, seed=args.seed)
            results: list[OperatorResult] = []
            for step in steps:
                why = cannot_start(step)
                if why is not None:
                    print(f"taskexec do: {why}", file=sys.stderr)
                    break  # the steps that ran are reported; the call fails (status 1)
                res = execute_operator(robot, step[0], step[1:])
                results.append(res)
                if not res.success:
                    break
            truth = judged_world(robot)
            if args.json:
                print(
                    json.dumps(
                        {
                            "success": results[-1].success and len(results) == len(steps),
                            "steps": [
                                {
                                    "action": f"({' '.join((r.operator, *r.arguments))})",
                                    "outcome": r.outcome,
                                    "sim_seconds": round(r.sim_seconds, 3),
                                    "wall_seconds": round(r.wall_seconds, 3),
                                    "predicted": list(r.predicted),
                                    "perceived": list(r.perceived),
                                    "error": r.error,
                                }
                                for r in results
                            ],
                            "world": truth,
                        }
                    )
                )
            else:
                for r in results:
                    print(
                        f"{r.operator} {' '.join(r.arguments)}: {r.outcome} "
                        f"({r.sim_seconds:.1f} s simulated, {r.wall_seconds:.2f} s wall)"
                    )
                    if r.error:
                        print(f"  error: {r.error}")
                print("ground truth:")
                for name, obj in truth["objects"].items():
                    where = f"held by {obj['held_by']}" if obj["held_by"] else f"on {obj['on']}"
                    region = f" ({obj['region']})" if obj.get("region") else ""
                    pos = ", ".join(f"{v:.3f}" for v in obj["position"])
                    contents = f" contains {', '.join(obj['contains'])}" if obj.get("contains") else ""
                    print(f"  {name}: {where}{region} at ({pos}){contents}")
                for name, door in truth["doors"].items():
                    print(f"  {name}: {'open' if door['open'] else 'closed'} ({door['angle']:.2f} rad)")
                x, y, yaw = truth["robot"]["pose"]
                print(f"  robot: at ({x:.3f}, {y:.3f}), yaw {yaw:.3f} rad")
            ok = len(results) == len(steps) and results[-1].success
            return 0 if ok else 1
    finally:
        memory.close()
