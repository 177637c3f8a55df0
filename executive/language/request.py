"""What a sentence was understood as: the structured request the executive acts on.

Everything here is a frozen dataclass, so a parsed request can be logged, compared in
tests, turned into JSON (:meth:`Request.to_dict`) and handed between threads without
copies. The parser fills these records; nothing downstream changes them.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, field
from typing import Any

from executive.language.errors import NoSuchArgument

__all__ = [
    "Answer",
    "Clarification",
    "Clause",
    "Context",
    "DirectCommand",
    "GroundedNoun",
    "Intent",
    "MemoryUpdate",
    "NounKind",
    "Request",
]


class Intent(enum.Enum):
    """What the person wants, one value per kind of utterance the parser knows."""

    BRING = "bring"  #: an object into the human's hand
    PUT = "put"  #: an object at a location
    SET_TABLE = "set_table"  #: a cup and a plate at each of N place settings
    MAKE_SALAD = "make_salad"  #: ingredients in the salad bowl, then mixed
    POUR = "pour"  #: an ingredient into a container
    STIR = "stir"  #: a container's contents mixed
    CLEAN = "clean"  #: a surface wiped
    OPEN = "open"  #: a door open
    CLOSE = "close"  #: a door closed
    DIRECT = "direct"  #: one operator, no planning (go to, take, put down, hand over, ...)
    SEQUENCE = "sequence"  #: several clauses in one utterance, executed in order
    TELL = "tell"  #: a statement that updates memory ("the corn is in the fridge")
    ANSWER = "answer"  #: yes / no / "use the juice instead"
    STOP = "stop"  #: stop what is running


class NounKind(enum.Enum):
    """How a noun phrase was grounded."""

    INSTANCE = "instance"  #: one known entity of memory (an object, location, door, agent or hand)
    INSTANCES = "instances"  #: every one of several known entities ("the cups")
    VARIABLE = "variable"  #: any entity of a class: an existential variable in the goal
    CLASS = "class"  #: a class the ontology knows but memory has no instance of (for replacement)
    UNKNOWN = "unknown"  #: a noun neither memory nor the ontology knows (passed on, flagged)


@dataclass(frozen=True)
class GroundedNoun:
    """One noun phrase and what it refers to.

    Attributes:
        text: the words of the phrase as the person wrote them (after spelling correction).
        kind: how it was grounded.
        symbols: the constants it stands for (instances), or the class name (CLASS,
            UNKNOWN: the lemma), or the variables (VARIABLE, ``?mug1``).
        class_name: the class of the referent (for VARIABLE: the variables' type).
        count: how many distinct entities the phrase asks for (1 unless a number or plural).
        candidates: the instances the phrase could mean (ambiguity, existential choices).
        alternatives: other classes the words could name (CLASS, when several matched).
        affordance: what the request wants to do with it ("drink", "pour", ...), if anything.
    """

    text: str
    kind: NounKind
    symbols: tuple[str, ...]
    class_name: str | None = None
    count: int = 1
    candidates: tuple[str, ...] = ()
    alternatives: tuple[str, ...] = ()
    affordance: str | None = None

    @property
    def symbol(self) -> str:
        """The first symbol (the one used where the phrase names one entity)."""
        return self.symbols[0]

    def to_dict(self) -> dict[str, Any]:
        """Plain data for JSON."""
        return {
            "text": self.text,
            "kind": self.kind.value,
            "symbols": list(self.symbols),
            "class": self.class_name,
            "count": self.count,
            "candidates": list(self.candidates),
            "alternatives": list(self.alternatives),
            "affordance": self.affordance,
        }


@dataclass(frozen=True)
class DirectCommand:
    """One fully named operator call of direct-command mode.

    ``arguments`` follows the operator's parameter list (names without ``?``); a value of
    ``None`` is a parameter the person did not say and the executive fills in from memory
    (the robot's current location, a free hand, where the object stands).
    """

    operator: str
    arguments: tuple[tuple[str, str | None], ...]

    def argument(self, name: str) -> str | None:
        """The value of parameter ``name`` (without ``?``); :class:`NoSuchArgument` (a
        ``KeyError``) for a name the operator lacks."""
        for key, value in self.arguments:
            if key == name:
                return value
        raise NoSuchArgument(name, self.operator, [key for key, _ in self.arguments])

    def to_dict(self) -> dict[str, Any]:
        """Plain data for JSON."""
        return {"operator": self.operator, "arguments": {k: v for k, v in self.arguments}}


@dataclass(frozen=True)
class MemoryUpdate:
    """A fact a person told the robot.

    ``kind`` is ``"location"`` (``subject`` is at ``location``: the input of the
    human-feedback location strategy; ``subject`` may be a class when memory has no
    instance yet) or ``"relation"`` (``predicate(args) = value``, such as ``open
    fridge_door`` false for "the fridge is closed").
    """

    kind: str
    subject: str | None = None
    subject_is_class: bool = False
    location: str | None = None
    predicate: str | None = None
    args: tuple[str, ...] = ()
    value: bool = True
    source: str = "human"

    def to_dict(self) -> dict[str, Any]:
        """Plain data for JSON."""
        if self.kind == "location":
            return {
                "kind": self.kind,
                "subject": self.subject,
                "subject_is_class": self.subject_is_class,
                "location": self.location,
                "value": self.value,
                "source": self.source,
            }
        return {
            "kind": self.kind,
            "predicate": self.predicate,
            "args": list(self.args),
            "value": self.value,
            "source": self.source,
        }


@dataclass(frozen=True)
class Answer:
    """A reply to a question of the robot.

    ``kind`` is ``"yes"``, ``"no"``, ``"replace"`` ("use the juice instead": ``replacement``
    is what to use) or ``"choose"`` ("the green one": ``replacement`` is the one meant).
    """

    kind: str
    replacement: GroundedNoun | None = None

    def to_dict(self) -> dict[str, Any]:
        """Plain data for JSON."""
        return {"kind": self.kind, "replacement": self.replacement.to_dict() if self.replacement else None}


@dataclass(frozen=True)
class Clarification:
    """A question the robot should ask before acting, because a phrase is ambiguous."""

    phrase: str
    candidates: tuple[str, ...]
    question: str

    def to_dict(self) -> dict[str, Any]:
        """Plain data for JSON."""
        return {"phrase": self.phrase, "candidates": list(self.candidates), "question": self.question}


@dataclass(frozen=True)
class Clause:
    """One request inside an utterance: a goal (planning mode) or a command (direct mode)."""

    intent: Intent
    goal: str | None = None
    command: DirectCommand | None = None
    nouns: tuple[GroundedNoun, ...] = ()

    def to_dict(self) -> dict[str, Any]:
        """Plain data for JSON."""
        return {
            "intent": self.intent.value,
            "goal": self.goal,
            "command": self.command.to_dict() if self.command else None,
            "nouns": [n.to_dict() for n in self.nouns],
        }


@dataclass(frozen=True)
class Context:
    """What the dialogue remembers between utterances.

    ``last_object`` is the last phrase mentioned (for "it"); ``question`` the clarification
    the last request left open, so that a bare "the green one" is read as its answer.
    """

    last_object: GroundedNoun | None = None
    question: Clarification | None = None


@dataclass(frozen=True)
class Request:
    """The structured result of parsing one utterance.

    Attributes:
        text: the utterance as given.
        intent: the intent of the only clause, or SEQUENCE for several.
        goal: the goal in the goal language (PDDL expression text), None in direct mode
            or for statements, answers and "stop". For a SEQUENCE of goal clauses only:
            their conjunction.
        commands: the operator calls of direct mode, in order.
        clauses: each clause with its own goal or command.
        nouns: every noun phrase with its grounding.
        affordances: (symbol, affordance) hints for the replacement manager.
        unresolved: symbols that name a class (or an unknown noun) instead of an instance:
            the replacement manager must find or replace them before planning.
        memory_updates: facts told.
        answer: the reply, for ANSWER.
        questions: clarifications to ask; when present, ``goal`` is the existential
            fallback ("any one of them") and ``certain`` is False.
        unknown_words: words that played no part in the understood meaning.
        corrections: (written, read as) for words read as a lexicon word one edit away.
        notes: plain-language remarks (too few place settings, a number larger than the
            known instances, ...).
        certain: False when the result rests on a choice the person did not make.
        context: the dialogue context after this utterance.
    """

    text: str
    intent: Intent
    goal: str | None = None
    commands: tuple[DirectCommand, ...] = ()
    clauses: tuple[Clause, ...] = ()
    nouns: tuple[GroundedNoun, ...] = ()
    affordances: tuple[tuple[str, str], ...] = ()
    unresolved: tuple[str, ...] = ()
    memory_updates: tuple[MemoryUpdate, ...] = ()
    answer: Answer | None = None
    questions: tuple[Clarification, ...] = ()
    unknown_words: tuple[str, ...] = ()
    corrections: tuple[tuple[str, str], ...] = ()
    notes: tuple[str, ...] = ()
    certain: bool = True
    context: Context = field(default_factory=Context, compare=False)

    def affordance_map(self) -> dict[str, list[str]]:
        """symbol -> affordances, the form the replacement manager takes (``{"soda": ["drink"]}``)."""
        out: dict[str, list[str]] = {}
        for symbol, affordance in self.affordances:
            out.setdefault(symbol, []).append(affordance)
        return out

    @property
    def direct(self) -> bool:
        """True when the request is a list of operator calls (direct-command mode)."""
        return bool(self.commands) and self.goal is None

    def to_dict(self) -> dict[str, Any]:
        """Plain data: the body of ``taskexec parse --json``."""
        return {
            "text": self.text,
            "intent": self.intent.value,
            "goal": self.goal,
            "commands": [c.to_dict() for c in self.commands],
            "clauses": [c.to_dict() for c in self.clauses],
            "nouns": [n.to_dict() for n in self.nouns],
            "affordances": {symbol: affordance for symbol, affordance in self.affordances},
            "unresolved": list(self.unresolved),
            "memory_updates": [u.to_dict() for u in self.memory_updates],
            "answer": self.answer.to_dict() if self.answer else None,
            "questions": [q.to_dict() for q in self.questions],
            "unknown_words": list(self.unknown_words),
            "corrections": {a: b for a, b in self.corrections},
            "notes": list(self.notes),
            "certain": self.certain,
        }
