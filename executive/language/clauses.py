"""What a builder of the sentence reader works with: a parsed clause's parts, the grounder,
what it returns, the registry of builders by grammar rule, and goal text.

A builder (:mod:`executive.language.intents`) gets the clause's parts (tokens and noun
phrases, in order) and a :class:`Build` with the grounder and the lexicon, and returns
an :class:`Outcome`. Goals are PDDL expression text; a phrase that means "any one" (or
"two distinct") of several instances becomes an ``exists`` with pairwise
``(not (= ?a ?b))`` (:func:`assemble_goal`).
"""

from __future__ import annotations

import itertools
import logging
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

from executive.language.errors import NotUnderstood
from executive.language.grounding import Grounder, NounPhrase
from executive.language.lexicon import Lexicon
from executive.language.request import (
    Answer,
    Clarification,
    Clause,
    GroundedNoun,
    MemoryUpdate,
    NounKind,
)
from executive.language.tagger import Tagged
from knowledge.errors import AlreadyRegistered

__all__ = [
    "BUILDERS",
    "DIRECT_ONLY",
    "EXAMPLES",
    "Arg",
    "Build",
    "Builder",
    "Outcome",
    "Part",
    "Parts",
    "assemble_goal",
    "atoms",
    "builder",
]

logger = logging.getLogger(__name__)


Part = Tagged | NounPhrase | tuple[NounPhrase, ...]


#: A sentence of each kind that the parser understands (for NotUnderstood messages).
EXAMPLES: dict[str, str] = {
    "V_BRING": "bring me the juice",
    "WANT": "I'd like some juice",
    "V_PUT": "put the green cup on the dining table",
    "V_SET": "set the table for two people",
    "V_MAKE": "make a salad with corn and oil",
    "V_POUR": "pour the corn into the salad bowl",
    "V_STIR": "stir the salad with the whisk",
    "V_CLEAN": "wipe the dining table with the sponge",
    "V_OPEN": "open the fridge",
    "V_CLOSE": "close the fridge",
    "V_GO": "go to the fridge",
    "V_GO_TO": "move to the counter",
    "V_TAKE": "take the corn with your left hand",
    "V_PUTDOWN": "put down the cup",
    "V_HANDOVER": "hand over the juice",
    "V_USE": "use the milk instead",
    "V_STOP": "stop",
    "V_CONSUME": "I'd like to drink some juice",
    "BE": "the corn is in the fridge",
    "FIND": "you can find the corn in the fridge",
    "EACH": "set the table for two people",
}


#: Rules that only exist in direct-command mode; a sentence with one of them runs every
#: clause (open/close included) as an operator call.
DIRECT_ONLY = frozenset({"go", "take", "put_down", "handover"})


@dataclass(frozen=True)
class Parts:
    """The children of one parsed clause: tokens and noun phrases in their order."""

    rule: str
    items: tuple[Part, ...]

    def has(self, *types: str) -> bool:
        """True when a token of one of ``types`` is among the parts."""
        return any(isinstance(p, Tagged) and p.type in types for p in self.items)

    def token(self, *types: str) -> Tagged | None:
        """The first token of one of ``types``."""
        for p in self.items:
            if isinstance(p, Tagged) and p.type in types:
                return p
        return None

    def groups(self) -> list[tuple[NounPhrase, ...]]:
        """Every noun phrase (or list of them), in order, each as a tuple."""
        out: list[tuple[NounPhrase, ...]] = []
        for p in self.items:
            if isinstance(p, NounPhrase):
                out.append((p,))
            elif isinstance(p, tuple):
                out.append(p)
        return out

    def after(self, *types: str) -> tuple[NounPhrase, ...] | None:
        """The noun phrase(s) right after the first token of one of ``types``."""
        for i, p in enumerate(self.items):
            if isinstance(p, Tagged) and p.type in types and i + 1 < len(self.items):
                nxt = self.items[i + 1]
                if isinstance(nxt, NounPhrase):
                    return (nxt,)
                if isinstance(nxt, tuple):
                    return nxt
        return None

    def verb(self) -> Tagged | None:
        """The clause's verb token."""
        for p in self.items:
            if isinstance(p, Tagged) and (p.type.startswith("V_") or p.type in {"WANT", "FIND", "THERE"}):
                return p
        return None


@dataclass
class Outcome:
    """What a builder made: a clause, a memory update, an answer, or "stop"."""

    clause: Clause | None = None
    update: MemoryUpdate | None = None
    answer: Answer | None = None
    stop: bool = False
    rule: str = ""
    roles: dict[str, str | None] = field(default_factory=dict)
    #: the operator call this goal clause becomes in a sequence of direct commands
    as_command: tuple[str, dict[str, str | None]] | None = None


@dataclass
class Build:
    """What builders share: the lexicon and the utterance's grounder."""

    lexicon: Lexicon
    grounder: Grounder
    text: str
    pending: Clarification | None = None

    def not_understood(self, reason: str, example: str) -> NotUnderstood:
        """The error for a clause that parsed but cannot be made into a request."""
        g = self.grounder
        return NotUnderstood(
            self.text, understood=g.understood, not_understood=g.unknown_words, example=example, reason=reason
        )

    @property
    def robot(self) -> str | None:
        """The robot agent's name."""
        return self.lexicon.robot

    @property
    def human_hand(self) -> str:
        """The human's hand (``human_hand``): the target of bring."""
        return self.lexicon.human_hand or "human_hand"

    def location(self, noun: GroundedNoun) -> GroundedNoun:
        """A location phrase where things are put: the fridge means its shelf."""
        if noun.kind is NounKind.INSTANCE:
            placed = self.lexicon.placement_in(noun.symbol)
            if placed != noun.symbol:
                return GroundedNoun(
                    noun.text,
                    noun.kind,
                    (placed,),
                    self.lexicon.entities[placed].class_name,
                    1,
                    (placed,),
                    (),
                    noun.affordance,
                )
        return noun

    def door(self, noun: GroundedNoun) -> GroundedNoun:
        """A door phrase: a location with a door means the door (the fridge -> ``fridge_door``)."""
        if noun.kind is NounKind.INSTANCE:
            entity = self.lexicon.entities.get(noun.symbol)
            if entity is not None and entity.kind == "location":
                door = (
                    self.lexicon.door_of(entity.name)
                    or self.lexicon.door_of(entity.part_of or "")
                    or self.lexicon.door_of(entity.landmark or "")
                )
                if door is None:
                    raise self.not_understood(
                        f"{noun.text!r} has no door to open or close", EXAMPLES["V_OPEN"]
                    )
                return GroundedNoun(noun.text, noun.kind, (door,), "door", 1, (door,), (), noun.affordance)
        return noun


Builder = Callable[[Parts, Build], Outcome]


#: Grammar rule name -> builder. Register with :func:`builder`.
BUILDERS: dict[str, Builder] = {}


def builder(rule: str) -> Callable[[Builder], Builder]:
    """Register ``fn`` as the builder of grammar rule ``rule``."""

    def register(fn: Builder) -> Builder:
        if rule in BUILDERS:
            raise AlreadyRegistered(f"a builder for rule {rule!r} is already registered")
        BUILDERS[rule] = fn
        return fn

    return register


Arg = str | GroundedNoun


def _symbols(arg: Arg) -> tuple[str, ...]:
    return (arg,) if isinstance(arg, str) else arg.symbols


def atoms(predicate: str, *args: Arg, negated: bool = False) -> list[str]:
    """``(predicate a b)`` for every combination of the arguments' symbols."""
    out = []
    for combo in itertools.product(*(_symbols(a) for a in args)):
        atom = f"({predicate} {' '.join(combo)})"
        out.append(f"(not {atom})" if negated else atom)
    return out


def _typed_vars(pairs: Sequence[tuple[str, str]]) -> str:
    parts: list[str] = []
    for type_, group in itertools.groupby(pairs, key=lambda p: p[1]):
        parts.append(" ".join(v for v, _ in group) + f" - {type_}")
    return " ".join(parts)


def assemble_goal(body: Sequence[str], nouns: Sequence[GroundedNoun]) -> str:
    """The goal text: the atoms, existentially closed over the nouns' variables.

    Each noun's own variables are pairwise distinct (``two cups`` are two cups); the
    variables are declared in the order of the nouns.
    """
    variables: list[tuple[str, str]] = []
    distinct: list[str] = []
    seen: set[str] = set()
    for noun in nouns:
        if noun.kind is not NounKind.VARIABLE or noun.symbols[0] in seen:
            continue
        seen.update(noun.symbols)
        variables += [(v, noun.class_name or "object") for v in noun.symbols]
        distinct += [f"(not (= {a} {b}))" for a, b in itertools.combinations(noun.symbols, 2)]
    parts = list(dict.fromkeys([*distinct, *body]))
    inner = parts[0] if len(parts) == 1 else f"(and {' '.join(parts)})"
    if not variables:
        return inner
    return f"(exists ({_typed_vars(variables)}) {inner})"
