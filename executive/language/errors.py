"""Errors of request understanding: a sentence the parser cannot map onto a request.

These are the only exceptions :func:`executive.language.parse_request` raises for any
text a person types (the property tests feed it random and mangled strings to hold it to
that). Each message says what was understood, what was not, and a sentence that would work.
"""

from __future__ import annotations

from collections.abc import Sequence

from executive.errors import ExecutiveError
from knowledge.errors import InternalError

__all__ = ["LanguageError", "LexiconError", "NoSuchArgument", "NotUnderstood", "NothingToReferTo"]


class LanguageError(ExecutiveError):
    """Root of the language errors."""


class NotUnderstood(LanguageError):
    """A sentence that maps onto no request.

    Attributes:
        text: the sentence.
        understood: the words or meanings that were recognised (verbs, grounded nouns).
        not_understood: the words that were not.
        example: a sentence of the same kind that the parser does understand.
        reason: a short explanation.
    """

    def __init__(
        self,
        text: str,
        *,
        understood: Sequence[str] = (),
        not_understood: Sequence[str] = (),
        example: str = "bring me the juice",
        reason: str = "no request matches these words",
    ) -> None:
        self.text = text
        self.understood = tuple(understood)
        self.not_understood = tuple(not_understood)
        self.example = example
        self.reason = reason
        got = ", ".join(repr(w) for w in self.understood) or "nothing"
        missed = ", ".join(repr(w) for w in self.not_understood) or "nothing"
        super().__init__(
            f"did not understand {text!r}: {reason}; understood {got}; not understood {missed}; "
            f"a sentence that works: {example!r}"
        )


class NothingToReferTo(NotUnderstood):
    """A pronoun ("it", "them") with no object mentioned before it."""


class LexiconError(LanguageError):
    """A lexicon built from sources that do not fit together (an instance of an unknown class)."""


class NoSuchArgument(LanguageError, InternalError, KeyError):
    """A direct command asked for an argument its operator does not have (a bug of the
    caller: the names are the operator's parameters, without ``?``)."""

    def __init__(self, name: str, operator: str, known: Sequence[str]) -> None:
        self.name = name
        super().__init__(
            f"operator {operator!r} has no parameter {name!r}; its parameters: {', '.join(known) or 'none'}"
        )

    def __str__(self) -> str:
        return str(self.args[0])  # the message as written: KeyError's own str quotes it
