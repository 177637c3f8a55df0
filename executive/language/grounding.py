"""Noun phrase -> what it refers to in memory, or the class it names.

Rules (docs/language.md, "Grounding"):

* The longest run of the phrase's words that the lexicon knows is its head: an entity's
  full name ("green cup" -> ``green_cup``), an entity's head noun ("cup" -> the three
  cups), or a class (label or synonym, after lemmatising the last word).
* The other words pick among the candidates: a modifier must be a word of the entity's
  name ("green"), an ordinal or trailing number its number ("the first plate",
  "plate 1"). A modifier no candidate has leaves none (a "yellow cup" is not a cup that
  memory knows) and the phrase falls back to its class.
* Determiners and numbers decide what several candidates mean: "a"/"some" or no
  determiner = any one of them (an existential variable); "the" = one the person has in
  mind, so the robot must ask (a :class:`Clarification`; the goal falls back to any one of
  them and the request is not certain); "the cups" = all of them; "two cups" = two
  distinct ones.
* No candidate but a class: the class passes through for the replacement manager;
  nothing at all: the noun passes through flagged as unknown.
* "it" / "them" / "this one" is the last phrase mentioned, in this utterance or before.
"""

from __future__ import annotations

import logging
from collections.abc import Sequence
from dataclasses import dataclass, field, replace

from executive.language.errors import NothingToReferTo, NotUnderstood
from executive.language.lemmatizer import noun_lemma
from executive.language.lexicon import Entity, Lexicon
from executive.language.request import Clarification, GroundedNoun, NounKind
from executive.language.tagger import Word
from executive.language.vocabulary import ADJECTIVES, MAX_COUNT, NUMBERS, ORDINALS

__all__ = ["SLOTS", "Grounder", "NounPhrase", "Slot"]

logger = logging.getLogger(__name__)


@dataclass(frozen=True)
class NounPhrase:
    """A noun phrase as parsed, not yet grounded."""

    words: tuple[Word, ...]
    determiner: str | None = None  #: "definite", "indefinite" or None
    number: int | None = None
    trailing_number: int | None = None
    pronoun: bool = False
    one: bool = False  #: "the green one"

    @property
    def text(self) -> str:
        """The phrase as read."""
        parts = []
        if self.number is not None:
            parts.append(str(self.number))
        parts += [w.read for w in self.words]
        if self.trailing_number is not None:
            parts.append(str(self.trailing_number))
        if self.one:
            parts.append("one")
        if self.pronoun and not parts:
            parts.append("it")
        return " ".join(parts)


@dataclass(frozen=True)
class Slot:
    """What a verb's argument must be: which entity kinds fit, and the preferred class."""

    name: str
    kinds: frozenset[str]
    prefer: tuple[str, ...] = ()


SLOTS: dict[str, Slot] = {
    "object": Slot("object", frozenset({"object"}), ("graspable",)),
    "ingredient": Slot("ingredient", frozenset({"object"}), ("graspable", "ingredient")),
    "container": Slot("container", frozenset({"object"}), ("container",)),
    "location": Slot("location", frozenset({"location"}), ("location",)),
    "door": Slot("door", frozenset({"door", "location"}), ("door",)),
    "place": Slot("place", frozenset({"location", "object"}), ("location", "container")),
    "hand": Slot("hand", frozenset({"hand"}), ("hand",)),
    "any": Slot("any", frozenset({"object", "location", "door", "agent", "hand"}), ()),
}


_SLOT_EXAMPLES = {
    "object": "bring me the green cup",
    "ingredient": "make a salad with corn and oil",
    "container": "pour the corn into the salad bowl",
    "location": "put the green cup on the dining table",
    "door": "open the fridge",
    "hand": "take the corn with your left hand",
}


def _a(noun: str) -> str:
    return f"an {noun}" if noun[:1] in "aeiou" else f"a {noun}"


@dataclass
class Grounder:
    """Grounds the noun phrases of one utterance; collects what it could not use.

    One instance per utterance: it numbers the variables it makes (``?mug1``, ``?mug2``)
    and keeps the last mentioned phrase for pronouns.
    """

    lexicon: Lexicon
    last_object: GroundedNoun | None = None
    text: str = ""
    unknown_words: list[str] = field(default_factory=list)
    questions: list[Clarification] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    nouns: list[GroundedNoun] = field(default_factory=list)
    understood: list[str] = field(default_factory=list)
    _variables: dict[str, int] = field(default_factory=dict)

    def variable(self, class_name: str) -> str:
        """A fresh variable named after ``class_name``."""
        base = "".join(ch for ch in class_name.split("_")[0] if ch.isalnum()) or "x"
        self._variables[base] = self._variables.get(base, 0) + 1
        return f"?{base}{self._variables[base]}"

    def ground(self, phrase: NounPhrase, slot: str = "object", affordance: str | None = None) -> GroundedNoun:
        """Ground one phrase for an argument of kind ``slot`` (a key of :data:`SLOTS`).

        Raises:
            NothingToReferTo: a pronoun with nothing mentioned before it.
        """
        self.check_count(phrase.number)
        noun = self._ground(phrase, SLOTS[slot])
        if affordance is not None or noun.affordance is not None:
            noun = replace(noun, affordance=affordance or noun.affordance)
        self.nouns.append(noun)
        if noun.kind is not NounKind.UNKNOWN:
            self.understood.append(noun.text)
        entity = self.lexicon.entities.get(noun.symbols[0]) if noun.symbols else None
        if entity is None or entity.kind not in {"hand", "agent"}:
            self.last_object = noun
        return noun

    def check_count(self, number: int | None) -> None:
        """Refuse a count of zero or above :data:`MAX_COUNT` (NotUnderstood)."""
        if number is not None and not 1 <= number <= MAX_COUNT:
            raise NotUnderstood(
                self.text,
                understood=self.understood,
                not_understood=[str(number)],
                example="bring me two cups",
                reason=f"a count must be between 1 and {MAX_COUNT}",
            )

    def ground_words(
        self,
        text: str,
        slot: str = "object",
        determiner: str | None = "indefinite",
        affordance: str | None = None,
        number: int | None = None,
    ) -> GroundedNoun:
        """Ground a phrase the request implies but the person did not say ("a cup" of set the table)."""
        words = tuple(Word(w, w) for w in text.split())
        return self.ground(NounPhrase(words, determiner, number), slot, affordance)

    # -- the rules ----------------------------------------------------------------------

    def _ground(self, phrase: NounPhrase, slot: Slot) -> GroundedNoun:
        if phrase.pronoun:
            if self.last_object is None:
                raise NothingToReferTo(
                    self.text or "it",
                    understood=self.understood,
                    not_understood=["it"],
                    example="take the corn and put it on the counter",
                    reason="'it' refers to nothing mentioned before",
                )
            return self.last_object
        lexicon = self.lexicon
        tokens = [w.read for w in phrase.words]
        span = self._head_span(tokens)
        if span is None:
            if phrase.one:
                return self._one(phrase, tokens, slot)
            if not tokens:
                raise NothingToReferTo(
                    self.text or phrase.text,
                    understood=self.understood,
                    not_understood=[phrase.text],
                    example="bring me the green cup",
                    reason="the phrase names nothing",
                )
            self.unknown_words.extend(tokens)
            lemma = noun_lemma(tokens[-1]) if tokens else phrase.text
            return GroundedNoun(phrase.text, NounKind.UNKNOWN, (lemma,), None, phrase.number or 1)
        start, end, key = span
        if "of" in tokens[:start]:  # "a cup of juice": the juice is meant, the cup is how it comes
            cut = max(i for i, t in enumerate(tokens[:start]) if t == "of") + 1
            tokens, start, end = tokens[cut:], start - cut, end - cut
        modifiers = tokens[:start] + tokens[end:]
        plural = noun_lemma(tokens[end - 1]) != tokens[end - 1] and tokens[end - 1] not in lexicon.entities
        classes = lexicon.classes_for(key)
        exact = lexicon.entities.get(key)
        if phrase.trailing_number is not None and f"{key}_{phrase.trailing_number}" in lexicon.entities:
            exact = lexicon.entities[f"{key}_{phrase.trailing_number}"]
        if exact is not None:
            candidates: list[Entity] = [exact]
        else:
            candidates = list(lexicon.entities_for(key))
        fitting = [e for e in candidates if e.kind in slot.kinds]
        if (candidates and not fitting and exact is not None) or (candidates and not fitting and not classes):
            kinds = sorted({e.kind for e in candidates})
            raise NotUnderstood(
                self.text or phrase.text,
                understood=[*self.understood, phrase.text],
                not_understood=[],
                example=_SLOT_EXAMPLES.get(slot.name, "bring me the juice"),
                reason=f"{phrase.text!r} names {_a(' or '.join(kinds))}, "
                f"where the request needs {_a(slot.name)}",
            )
        candidates = fitting
        before_filter = list(candidates)
        unmatched: list[str] = []
        for word in modifiers:
            digit = (
                str(ORDINALS[word]) if word in ORDINALS else (str(NUMBERS[word]) if word in NUMBERS else word)
            )
            picked = [e for e in candidates if digit in e.tokens or word in e.tokens]
            if picked:
                candidates = picked
            elif word in ADJECTIVES or word in ORDINALS or word in lexicon.modifiers:
                unmatched.append(word)
            else:
                self.unknown_words.append(word)
        if phrase.trailing_number is not None and exact is None:
            digit = str(phrase.trailing_number)
            candidates = [e for e in candidates if digit in e.tokens]
            if not candidates:
                unmatched.append(digit)
        if unmatched:
            candidates = []
            self.notes.append(f"memory knows no {' '.join(unmatched)} {key.replace('_', ' ')}")
        if not candidates:
            return self._class_only(phrase, key, classes, before_filter, slot)
        return self._choose(phrase, key, candidates, classes, plural)

    def _head_span(self, tokens: Sequence[str]) -> tuple[int, int, str] | None:
        """The longest known run of words, rightmost first: ``(start, end, key)``."""
        lexicon = self.lexicon
        n = len(tokens)
        for length in range(n, 0, -1):
            for end in range(n, length - 1, -1):
                start = end - length
                words = list(tokens[start:end])
                if all(w in ORDINALS or w in NUMBERS for w in words):
                    continue
                for last in dict.fromkeys((words[-1], noun_lemma(words[-1]))):
                    key = "_".join([*words[:-1], last])
                    if lexicon.knows_phrase(key):
                        return start, end, key
        return None

    def _one(self, phrase: NounPhrase, tokens: Sequence[str], slot: Slot) -> GroundedNoun:
        """ "the green one": entities of the slot whose names have every modifier; "the one": "it"."""
        if not tokens:
            return self._ground(NounPhrase((), pronoun=True), slot)
        candidates = [
            e
            for e in self.lexicon.entities.values()
            if e.kind in slot.kinds
            and all(t in e.tokens or str(ORDINALS.get(t, "")) in e.tokens for t in tokens)
        ]
        if self.last_object is not None and self.last_object.candidates:
            narrowed = [e for e in candidates if e.name in self.last_object.candidates]
            candidates = narrowed or candidates
        if not candidates:
            self.unknown_words.extend(tokens or ["one"])
            return GroundedNoun(phrase.text, NounKind.UNKNOWN, ("one",))
        key = candidates[0].head
        return self._choose(phrase, key, candidates, (), False)

    def _class_only(
        self, phrase: NounPhrase, key: str, classes: Sequence[str], seen: Sequence[Entity], slot: Slot
    ) -> GroundedNoun:
        lexicon = self.lexicon
        options = list(classes)
        if not options and seen:
            options = [lexicon.common_class(seen)]
        ranked = [c for p in slot.prefer for c in options if lexicon.is_a(c, p)]
        if slot.name in {"location", "door"} and options and not ranked:
            raise NotUnderstood(
                self.text or phrase.text,
                understood=[*self.understood, phrase.text],
                not_understood=[],
                example=_SLOT_EXAMPLES[slot.name],
                reason=f"{phrase.text!r} names no {slot.name} memory knows",
            )
        ordered = list(dict.fromkeys([*ranked, *options]))
        if not ordered:
            self.unknown_words.append(phrase.text)
            return GroundedNoun(phrase.text, NounKind.UNKNOWN, (key,), None, phrase.number or 1)
        chosen = ordered[0]
        return GroundedNoun(
            phrase.text,
            NounKind.CLASS,
            (chosen,),
            chosen,
            phrase.number or 1,
            alternatives=tuple(ordered[1:]),
        )

    def _choose(
        self, phrase: NounPhrase, key: str, candidates: Sequence[Entity], classes: Sequence[str], plural: bool
    ) -> GroundedNoun:
        lexicon = self.lexicon
        names = tuple(e.name for e in candidates)
        count = phrase.number or 1
        if len(candidates) == 1 and count == 1:
            e = candidates[0]
            return GroundedNoun(phrase.text, NounKind.INSTANCE, (e.name,), e.class_name, 1, names)
        type_ = lexicon.common_class(candidates, classes)
        if phrase.number is not None:
            if count > len(candidates):
                self.notes.append(
                    f"asked for {count} {key.replace('_', ' ')}, memory knows {len(candidates)}"
                )
            variables = tuple(self.variable(type_) for _ in range(count))
            return GroundedNoun(phrase.text, NounKind.VARIABLE, variables, type_, count, names)
        if plural:
            if phrase.determiner == "indefinite":
                self.notes.append(f"'{phrase.text}' read as two of them")
                variables = tuple(self.variable(type_) for _ in range(2))
                return GroundedNoun(phrase.text, NounKind.VARIABLE, variables, type_, 2, names)
            return GroundedNoun(phrase.text, NounKind.INSTANCES, names, type_, len(names), names)
        if phrase.determiner == "definite":
            readable = [n.replace("_", " ") for n in names]
            listed = ", ".join(readable[:-1]) + f" or {readable[-1]}" if len(readable) > 1 else readable[0]
            self.questions.append(
                Clarification(
                    phrase.text,
                    names,
                    f"Which {key.replace('_', ' ')} do you mean: "
                    f"the {listed.replace(', ', ', the ').replace(' or ', ' or the ')}?",
                )
            )
        return GroundedNoun(phrase.text, NounKind.VARIABLE, (self.variable(type_),), type_, 1, names)
