"""``taskexec demo``: the dinner scenario on the embedded defaults, with its outputs written to a folder."""

from __future__ import annotations

import argparse
import json
import logging
import sys
from pathlib import Path

from executive.cli_common import add_common_arguments, open_memory
from executive.commands.memory import memory_summary

__all__ = ["register"]

logger = logging.getLogger(__name__)


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the ``demo`` verb."""
    parser = subparsers.add_parser("demo", help="the dinner scenario end to end, pictures written")
    add_common_arguments(parser)
    parser.add_argument("--out", type=Path, default=Path("taskexec-demo"), help="folder for the outputs")
    parser.set_defaults(handler=_demo)


def _demo(args: argparse.Namespace) -> int:
    args.out.mkdir(parents=True, exist_ok=True)
    print("taskexec demo: opening the robot memory (the first run builds the ontology) ...", file=sys.stderr)
    with open_memory(args) as memory:
        summary = memory_summary(memory)
    (args.out / "memory.json").write_text(json.dumps(summary, indent=2), encoding="utf-8")
    print(f"memory: {summary['classes']['count']} classes, {len(summary['instances'])} believed objects, "
          f"{len(summary['navigation']['nodes'])} locations, {len(summary['longterm']['operators'])} operators")
    print(f"wrote {args.out / 'memory.json'}")
    return 0
