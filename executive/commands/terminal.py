"""The person at the terminal: the lines they type and their answers to the robot's questions.

Shared by ``session`` (requests and answers typed while the robot works) and ``run``
(``--responder prompt``), so neither verb imports the other.
"""

from __future__ import annotations

import os
import sys
from typing import TextIO

__all__ = ["PROMPT", "TerminalAnswers", "TerminalLines"]

PROMPT = "you> "


class TerminalLines:
    """Lines the person types, read through a private stream on a duplicate of stdin's descriptor.

    Why not ``input()`` on ``sys.stdin``: the planners run in worker processes forked from
    the robot's thread, and a child started by ``multiprocessing`` first closes
    ``sys.stdin``. Forked while the main thread sits in ``input()``, the child inherits
    ``sys.stdin``'s buffer lock as held and blocks on it forever (the planner call then
    waits for a child that never starts). Reading through our own buffered stream leaves
    ``sys.stdin`` unlocked, so the child closes it at once; nothing in the child touches
    our stream. Without a real descriptor (a test's ``StringIO``) ``stdin`` is read as is.

    Args:
        stdin: the input (default ``sys.stdin``).
        out: where the prompt goes (default ``sys.stdout``).
    """

    def __init__(self, stdin: TextIO | None = None, out: TextIO | None = None) -> None:
        source = stdin if stdin is not None else sys.stdin
        self._out = out if out is not None else sys.stdout
        self._own = False
        try:
            fd = source.fileno()
        except (AttributeError, OSError, ValueError):  # no descriptor: read the object itself
            self._stream: TextIO = source
        else:
            self._stream = open(  # noqa: SIM115 - lives as long as the session, closed by close()
                os.dup(fd), encoding=getattr(source, "encoding", None) or "utf-8", errors="replace"
            )
            self._own = True

    def __call__(self) -> str:
        self._out.write(PROMPT)
        self._out.flush()
        line = self._stream.readline()
        if not line:
            raise EOFError
        return line.rstrip("\n")

    def close(self) -> None:
        if self._own:
            self._stream.close()


class TerminalAnswers:
    """The ``ask`` of the ``prompt`` responder: the question on stderr, the answer a line of stdin.

    stdout stays free for ``--json``. Lines are read through
    :class:`TerminalLines` (not ``input()``: planners fork worker
    processes, see there). At the end of input every question gets an empty answer, which
    declines a replacement and answers "I don't know" to an open question.
    """

    def __init__(self, stdin: TextIO | None = None, out: TextIO | None = None) -> None:
        self._out = out if out is not None else sys.stderr
        self._lines = TerminalLines(stdin, self._out)
        self._ended = False

    def __call__(self, question: str) -> str:
        print(f"the robot asks you: {question.strip()}", file=self._out, flush=True)
        if self._ended:
            return ""
        try:
            return self._lines()
        except EOFError:
            self._ended = True
            print("(end of input: no answer)", file=self._out, flush=True)
            return ""

    def close(self) -> None:
        self._lines.close()
