"""The ``taskexec`` command line.

Machine-readable output (``--json``) goes to stdout and nothing else does; logs and
progress go to stderr. Exit status: 0 success; 1 the task failed (reported), or something
failed inside taskexec (one line on stderr, ``-v`` adds the stack); 2 the user's input was
wrong (one line on stderr naming it, no traceback).
"""

from __future__ import annotations

import argparse
import importlib
import json
import logging
import os
import sys
import traceback
from collections.abc import Sequence
from pathlib import Path

from executive.cli_common import add_common_arguments
from executive.commands import COMMAND_MODULES
from executive.errors import Interrupted
from knowledge.errors import InternalError, TaskexecError

__all__ = ["add_common_arguments", "build_parser", "main"]

logger = logging.getLogger(__name__)

EXIT_OK = 0
EXIT_TASK_FAILED = 1
EXIT_USAGE = 2
EXIT_BROKEN_PIPE = 141  #: as a process killed by SIGPIPE: 128 + 13


def build_parser() -> argparse.ArgumentParser:
    """Build the argument parser, one subparser per module in ``COMMAND_MODULES``."""
    parser = argparse.ArgumentParser(
        prog="taskexec",
        description="Knowledge-based task executive for service robots.",
    )
    parser.add_argument("--version", action="version", version=f"taskexec {_version()}")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND")
    subparsers.required = True
    for module_name in COMMAND_MODULES:
        module = importlib.import_module(module_name)
        module.register(subparsers)
    return parser


def _version() -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("taskexec")
    except PackageNotFoundError:  # run from a source tree that was never installed
        return "unknown (not installed)"


def _configure_logging(verbosity: int) -> None:
    level = logging.WARNING if verbosity == 0 else logging.INFO if verbosity == 1 else logging.DEBUG
    logging.basicConfig(level=level, stream=sys.stderr, format="%(levelname)s %(name)s: %(message)s")


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status instead of calling ``sys.exit``."""
    parser = build_parser()
    try:
        args = parser.parse_args(list(argv) if argv is not None else None)
    except SystemExit as exc:  # argparse reports usage errors with status 2
        return int(exc.code or 0)
    _configure_logging(getattr(args, "verbose", 0))
    if getattr(args, "memory", None) is None and os.environ.get("TASKEXEC_HOME"):
        args.memory = Path(os.environ["TASKEXEC_HOME"])
        args.memory_flag = "TASKEXEC_HOME"  # named in errors about the folder
    verbose = getattr(args, "verbose", 0)
    as_json = bool(getattr(args, "json", False))
    try:
        return int(args.handler(args))
    except InternalError as exc:
        return _internal(args.command, exc, verbose, as_json)
    except TaskexecError as exc:
        print(f"taskexec {args.command}: error: {_one_line(exc)}", file=sys.stderr)
        _json_error(as_json, "input", exc, EXIT_USAGE)
        return EXIT_USAGE
    except KeyboardInterrupt as exc:
        kept = f"; {exc}" if isinstance(exc, Interrupted) and str(exc) else ""
        print(f"taskexec {args.command}: interrupted{kept}", file=sys.stderr)
        return 130
    except BrokenPipeError:
        # the reader went away (`taskexec memory show | head`): stop quietly, as cat does;
        # stdout goes to /dev/null so that the flush at exit does not fail again
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return EXIT_BROKEN_PIPE
    except Exception as exc:  # a bug: one line, the stack with -v
        return _internal(args.command, exc, verbose, as_json)


def _one_line(exc: BaseException) -> str:
    return " ".join(str(exc).split()) or type(exc).__name__


def _json_error(as_json: bool, kind: str, exc: BaseException, status: int) -> None:
    """With ``--json`` the error is one JSON object on stdout too (stdout holds JSON only)."""
    if as_json:
        error = {"kind": kind, "type": type(exc).__name__, "message": _one_line(exc)}
        print(json.dumps({"success": False, "status": status, "error": error}))


def _internal(command: str, exc: BaseException, verbose: int, as_json: bool = False) -> int:
    """A failure inside taskexec: one line, the stack only when asked for (status 1)."""
    if verbose:
        traceback.print_exception(exc, file=sys.stderr)
    hint = "" if verbose else " (run with -v for the stack)"
    print(
        f"taskexec {command}: internal error: {type(exc).__name__}: {_one_line(exc)}{hint}",
        file=sys.stderr,
    )
    _json_error(as_json, "internal", exc, EXIT_TASK_FAILED)
    return EXIT_TASK_FAILED


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
