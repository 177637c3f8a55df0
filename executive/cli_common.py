"""Pieces every command-line verb shares: the common flags and opening the memory they name."""

from __future__ import annotations

import argparse
import contextlib
import logging
import math
import os
import shlex
from collections.abc import Iterator
from pathlib import Path
from typing import TYPE_CHECKING

from knowledge.scenario import Scenario, load_scenario

if TYPE_CHECKING:  # the memory pulls in owlready2 and SQLite: imported only by verbs that use it
    from knowledge.memory import RobotMemory

__all__ = [
    "add_common_arguments",
    "check_output_dir",
    "check_output_file",
    "memory_dir",
    "open_memory",
    "operator_call",
    "positive_seconds",
    "saying_what_memory_kept",
    "scenario_from_args",
    "seed",
]

#: the largest seed: numpy's generators take seeds up to 2**32 - 1 per word; one word suffices
MAX_SEED = 2**32 - 1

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
        type=_memory_path,
        default=None,
        metavar="PATH",
        help="where the persistent memory lives (default: $TASKEXEC_HOME or the user data directory)",
    )
    parser.add_argument("-v", "--verbose", action="count", default=0, help="more log output on stderr")


def _memory_path(text: str) -> Path:
    """``--memory``: not empty (``Path("")`` is the current folder, where the databases then
    appeared unasked)."""
    if not text.strip():
        raise argparse.ArgumentTypeError("empty; give the folder where the memory lives")
    return Path(text)


def add_answer_arguments(parser: argparse.ArgumentParser, *, yes_help: str, no_help: str) -> None:
    """``--yes`` / ``--no``: answer every object-replacement question (``args.yes``: True, False, None)."""
    answers = parser.add_mutually_exclusive_group()
    answers.add_argument("--yes", dest="yes", action="store_const", const=True, default=None, help=yes_help)
    answers.add_argument("--no", dest="yes", action="store_const", const=False, help=no_help)


@contextlib.contextmanager
def saying_what_memory_kept(memory: RobotMemory) -> Iterator[None]:
    """Turn Ctrl-C inside the block into :class:`executive.errors.Interrupted` naming what
    long-term memory kept from this command."""
    from executive.errors import Interrupted

    try:
        yield
    except Interrupted:
        raise
    except KeyboardInterrupt as exc:
        raise Interrupted(memory.longterm.recorded_summary()) from exc


def scenario_from_args(args: argparse.Namespace) -> Scenario:
    """The scenario named by ``--scenario``."""
    return load_scenario(args.scenario)


def open_memory(args: argparse.Namespace, *, reading: bool = False) -> RobotMemory:
    """The robot memory for ``--memory`` with the beliefs of ``--scenario`` loaded.

    ``reading``: for a command that only reads memory. The stores are opened read-only, so
    that nothing on disk changes and a read-only folder works; only where they do not exist
    yet or are out of date is memory opened as usual, which creates or updates them. The
    sentence reader's lemma table is read from the same folder, and made there only by a
    command that may write it.
    """
    from executive.language.lemmatizer import use_folder
    from knowledge.errors import StoreNotReady
    from knowledge.memory import RobotMemory
    from knowledge.prior.paths import default_home

    scenario = scenario_from_args(args)
    flag = getattr(args, "memory_flag", "--memory")
    if reading:
        try:
            memory = RobotMemory.open(args.memory, scenario, read_only=True)
        except StoreNotReady:
            pass
        else:
            use_folder(default_home(args.memory), write=False)
            return memory
    memory = RobotMemory.open(memory_dir(args.memory, flag), scenario)
    use_folder(default_home(args.memory), write=True)
    return memory


def memory_dir(path: Path | None, flag: str = "--memory") -> Path | None:
    """``--memory`` (or ``$TASKEXEC_HOME``) checked and created as a folder; None: the default.

    Raises:
        UsageError: a path that is a file, or one that cannot be created (the reason named).
    """
    if path is not None:
        _make_folder(path, flag, "memory folder")
    return path


def _make_folder(path: Path, flag: str, what: str = "folder") -> None:
    """Create ``path`` as a folder (parents too); UsageError naming ``flag`` when it cannot be."""
    from executive.errors import UsageError

    if path.exists() and not path.is_dir():
        raise UsageError(f"{flag} {path}: is a file, not a {what}")
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise UsageError(f"{flag} {path}: cannot create the {what}: {exc.strerror or exc}") from None


def seed(text: str) -> int:
    """``--seed``: a whole number from 0 to :data:`MAX_SEED` (argparse type)."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a whole number: {text!r}") from None
    if not 0 <= value <= MAX_SEED:
        raise argparse.ArgumentTypeError(f"{value} is outside 0..{MAX_SEED}")
    return value


def positive_seconds(text: str) -> float:
    """A time limit [s]: a finite number above 0 (argparse type; ``nan`` and ``inf`` refused)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number of seconds: {text!r}") from None
    if not (math.isfinite(value) and value > 0.0):
        raise argparse.ArgumentTypeError(f"{text!r} is not a finite number of seconds above 0")
    return value


def operator_call(text: str) -> list[str]:
    """``OPERATOR ARG...`` as one argument (``do --before``): the words, at least the operator."""
    try:
        words = shlex.split(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(f"{text!r}: {exc}") from None
    if not words:
        raise argparse.ArgumentTypeError("an empty step; give the operator and its arguments")
    return words


def check_output_file(path: Path, flag: str = "--out") -> None:
    """Make the folder of ``path``, or fail before any work when ``path`` cannot be written
    as a file (status 2)."""
    from executive.errors import UsageError

    if path.is_dir():
        raise UsageError(f"{flag} {path}: is a directory; give a file name")
    parent = path.parent
    _make_folder(parent, flag)
    if not os.access(parent, os.W_OK | os.X_OK) or (path.exists() and not os.access(path, os.W_OK)):
        raise UsageError(f"{flag} {path}: not writable")


def check_output_dir(path: Path, flag: str = "--out") -> None:
    """Create ``path`` as a folder, or fail before any work when it cannot be one (status 2)."""
    from executive.errors import UsageError

    _make_folder(path, flag)
    if not os.access(path, os.W_OK | os.X_OK):
        raise UsageError(f"{flag} {path}: not writable")
