"""Pieces every command-line verb shares: the common flags and opening the memory they name."""

from __future__ import annotations

import argparse
import logging
from pathlib import Path
from typing import TYPE_CHECKING

from knowledge.scenario import Scenario, load_scenario

if TYPE_CHECKING:  # the memory pulls in owlready2 and SQLite: imported only by verbs that use it
    from knowledge.memory import RobotMemory

__all__ = ["add_common_arguments", "open_memory", "scenario_from_args"]

logger = logging.getLogger(__name__)


def add_common_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the flags every verb takes: ``--scenario``, ``--memory`` and ``-v``."""
    parser.add_argument(
        "--scenario",
        default="dinner",
        metavar="NAME|FILE",
        help="a shipped scenario name or a scenario YAML file (default: dinner)",
    )
    parser.add_argument(
        "--memory",
        type=Path,
        default=None,
        metavar="PATH",
        help="where the persistent memory lives (default: $TASKEXEC_HOME or the user data directory)",
    )
    parser.add_argument("-v", "--verbose", action="count", default=0, help="more log output on stderr")


def add_answer_arguments(parser: argparse.ArgumentParser, *, yes_help: str, no_help: str) -> None:
    """``--yes`` / ``--no``: answer every object-replacement question (``args.yes``: True, False, None)."""
    answers = parser.add_mutually_exclusive_group()
    answers.add_argument("--yes", dest="yes", action="store_const", const=True, default=None, help=yes_help)
    answers.add_argument("--no", dest="yes", action="store_const", const=False, help=no_help)


def scenario_from_args(args: argparse.Namespace) -> Scenario:
    """The scenario named by ``--scenario``."""
    return load_scenario(args.scenario)


def open_memory(args: argparse.Namespace) -> RobotMemory:
    """The robot memory for ``--memory`` with the beliefs of ``--scenario`` loaded."""
    from knowledge.memory import RobotMemory

    return RobotMemory.open(args.memory, scenario_from_args(args))
