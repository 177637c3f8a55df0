"""``taskexec session``: a person types requests and answers; the robot works meanwhile.

Each line is a request (an English sentence, or a goal expression in parentheses), an
answer to the robot's open question, or a command: ``stop`` stops the robot safely,
``status`` says what it is doing, ``quit`` ends the session. The robot works in a
background thread, so the person can say ``stop`` at any moment; progress lines (plans,
steps, replans, undone goals) appear as they happen. Requests of one session share the
monitor, so goals reached earlier stay protected. Plain text (no extra dependency).
"""

from __future__ import annotations

import argparse
import logging
import queue
import sys
import threading
from collections.abc import Callable
from typing import TYPE_CHECKING, Any, TextIO

from executive.cli_common import add_common_arguments, open_memory, saying_what_memory_kept, seed
from executive.commands.requests import Request, understand
from executive.commands.terminal import TerminalLines

if TYPE_CHECKING:
    from executive.monitor.robot_session import RobotSession
    from executive.replacement import Question

__all__ = ["ConsoleResponder", "Conversation", "register", "run_conversation"]

logger = logging.getLogger(__name__)


class ConsoleResponder:
    """Puts the robot's questions to the person and waits for the answer typed next."""

    def __init__(self, say: Callable[[str], None], timeout: float = 300.0) -> None:
        self.say = say
        self.timeout = timeout
        self.pending: Question | None = None
        self._answers: queue.Queue[str] = queue.Queue()

    def answer(self, text: str) -> None:
        self._answers.put(text)

    def _ask(self, question: Question, hint: str) -> str:
        self.pending = question
        self.say(f"robot asks: {question.text} {hint}")
        try:
            return self._answers.get(timeout=self.timeout).strip()
        except queue.Empty:
            return ""
        finally:
            self.pending = None

    def confirm(self, question: Question) -> bool:
        return self._ask(question, "(yes/no)").lower().startswith(("y", "ok", "sure"))

    def where(self, question: Question) -> str | None:
        answer = self._ask(question, "(a place, or 'I don't know')")
        return None if not answer or "know" in answer.lower() else answer


class Conversation:
    """The session's dialogue logic, separate from the terminal so it can be tested in process.

    Args:
        session: the robot at work.
        responder: the console responder the session's monitor asks.
        say: writes one line to the person.
    """

    def __init__(
        self, session: RobotSession, responder: ConsoleResponder, say: Callable[[str], None]
    ) -> None:
        from executive.monitor import describe

        self.session = session
        self.responder = responder
        self.say = say
        self._worker: threading.Thread | None = None
        self.reports: list[dict[str, Any]] = []

        def show(event: Any) -> None:
            line = describe(event)
            if line:
                say(line)

        session.monitor.subscribe(show)

    @property
    def busy(self) -> bool:
        return self._worker is not None and self._worker.is_alive()

    def handle(self, line: str) -> bool:
        """Act on one typed line; returns False when the session should end."""
        text = line.strip()
        if not text:
            return True
        if self.responder.pending is not None:
            self.responder.answer(text)
            return True
        word = text.lower().rstrip(".!")
        if word in ("quit", "exit", "bye"):
            if self.busy:
                self.session.monitor.stop()
                self.wait()
            return False
        if word in ("stop", "halt"):
            if self.busy:
                self.session.monitor.stop()
                self.say("stopping ...")
            else:
                self.say("the robot is idle")
            return True
        if word == "status":
            self.say("working" if self.busy else "idle; type a request")
            return True
        if self.busy:
            self.say("the robot is still working; say 'stop' first or wait")
            return True
        try:
            request = self._understand(text)
        except Exception as exc:  # bad input: say so, keep the session
            from knowledge.errors import TaskexecError

            if not isinstance(exc, TaskexecError):
                raise
            self.say(f"I did not understand: {exc}")
            return True
        self._worker = threading.Thread(target=self._work, args=(request,), name="robot", daemon=True)
        self._worker.start()
        return True

    def wait(self, timeout: float | None = None) -> None:
        if self._worker is not None:
            self._worker.join(timeout)

    def _understand(self, text: str) -> Any:
        if text.startswith("("):
            from domains.goal import parse_goal_text

            return Request(parse_goal_text(text, "request").text.strip(), {}, "goal")
        return understand(text, self.session.memory)

    def _work(self, request: Any) -> None:
        try:
            result = self.session.request(request.goal, request.affordances)
            report = self.session.report(result)
            self.reports.append(report)
            if report["success"] != result.success:
                self.say(f"the simulator does not confirm it: {report['failure_reason']}")
        except Exception as exc:
            from knowledge.errors import is_internal

            if is_internal(exc):  # a failure inside taskexec (a skill's bug too): keep its stack
                logger.exception("the request failed")
            self.say(f"cannot do that: {exc}")


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the ``session`` verb."""
    parser = subparsers.add_parser("session", help="type requests and answers while the robot works")
    add_common_arguments(parser)
    parser.add_argument(
        "--seed", type=seed, default=0, help="seed of the simulation's randomness (default 0)"
    )
    parser.add_argument(
        "--max-replans", type=int, default=5, metavar="N", help="replans per request (default 5)"
    )
    parser.set_defaults(handler=_session)


def run_conversation(conversation: Conversation, read: Callable[[], str], out: TextIO) -> int:
    """Read lines until ``quit`` or end of input; returns the exit status."""
    while True:
        try:
            line = read()
        except EOFError:
            conversation.wait()
            break
        except KeyboardInterrupt:
            conversation.session.monitor.stop()
            conversation.wait()
            break
        if not conversation.handle(line):
            break
    conversation.wait()
    return 0


def _session(args: argparse.Namespace) -> int:
    from executive.monitor import MonitorConfig
    from executive.monitor.robot_session import RobotSession

    lock = threading.Lock()

    def say(text: str) -> None:
        with lock:
            print(text, file=sys.stdout, flush=True)

    memory = open_memory(args)
    responder = ConsoleResponder(say)
    session = RobotSession(
        memory, seed=args.seed, responder=responder, config=MonitorConfig(max_replans=args.max_replans)
    )
    try:
        say("taskexec session: type a request (e.g. 'put the salad bowl on the sideboard'), 'stop' or 'quit'")
        lines = TerminalLines()
        try:
            with saying_what_memory_kept(memory):
                return run_conversation(Conversation(session, responder, say), lines, sys.stdout)
        finally:
            lines.close()
    finally:
        session.close()
        memory.close()
