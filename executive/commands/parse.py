"""``taskexec parse "sentence" [--json]``: what a sentence is understood as, without running it."""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from executive.cli_common import add_common_arguments, open_memory

__all__ = ["format_request", "register"]


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the ``parse`` verb."""
    parser = subparsers.add_parser(
        "parse",
        help="show what a sentence is understood as (intent, goal, affordances, unknown words)",
        description="Parse a request in English against the robot's memory; nothing is executed.",
    )
    add_common_arguments(parser)
    parser.add_argument("sentence", nargs="+", help='the request, e.g. "bring me some juice"')
    parser.add_argument("--json", action="store_true", help="print the structured request as one JSON object")
    parser.set_defaults(handler=_parse)


def format_request(data: dict[str, Any]) -> str:
    """The structured request (``Request.to_dict()``) as lines people read."""
    # "see questions" only where there are questions: uncertain without any, the reasons
    # are the words not understood or not in memory, listed below
    doubt = "  (not certain: see questions)" if data["questions"] else "  (not certain: see below)"
    lines = [f"intent: {data['intent']}" + ("" if data["certain"] else doubt)]
    if data["goal"]:
        lines.append(f"goal: {data['goal']}")
    for command in data["commands"]:
        args = " ".join(f"{k}={v if v is not None else '?'}" for k, v in command["arguments"].items())
        lines.append(f"command: {command['operator']} {args}")
    if len(data["clauses"]) > 1 and not data["goal"] and not data["commands"]:
        for clause in data["clauses"]:
            what = clause["goal"] or (clause["command"] or {}).get("operator")
            lines.append(f"clause: {clause['intent']} {what}")
    for noun in data["nouns"]:
        extra = f" (any of {', '.join(noun['candidates'])})" if noun["kind"] == "variable" else ""
        lines.append(f"noun: {noun['text']!r} -> {noun['kind']} {' '.join(noun['symbols'])}{extra}")
    for symbol, affordance in data["affordances"].items():
        lines.append(f"affordance: {symbol}: {affordance}")
    if data["unresolved"]:
        lines.append(f"not in memory (for the replacement manager): {', '.join(data['unresolved'])}")
    for update in data["memory_updates"]:
        if update["kind"] == "location":
            lines.append(
                f"memory update: {update['subject']} is at {update['location']} (told by {update['source']})"
            )
        else:
            sign = "" if update["value"] else "not "
            lines.append(f"memory update: {sign}({update['predicate']} {' '.join(update['args'])})")
    if data["answer"]:
        answer = data["answer"]
        target = f" {answer['replacement']['symbols'][0]}" if answer["replacement"] else ""
        lines.append(f"answer: {answer['kind']}{target}")
    for question in data["questions"]:
        lines.append(f"question: {question['question']}")
    for written, read in data["corrections"].items():
        lines.append(f"read {written!r} as {read!r}")
    if data["unknown_words"]:
        lines.append(f"not understood: {', '.join(data['unknown_words'])}")
    lines += [f"note: {n}" for n in data["notes"]]
    return "\n".join(lines) + "\n"


def _parse(args: argparse.Namespace) -> int:
    from executive.language import Lexicon, parse_request

    sentence = " ".join(args.sentence)
    with open_memory(args, reading=True) as memory:
        lexicon = Lexicon.from_memory(memory)
    request = parse_request(sentence, lexicon)
    data = request.to_dict()
    if args.json:
        json.dump(data, sys.stdout)
        sys.stdout.write("\n")
    else:
        sys.stdout.write(format_request(data))
    return 0
