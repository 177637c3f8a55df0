"""Sentence -> :class:`Request`: tag, parse with the lark grammar, ground, build.

:func:`parse_request` is the entry point; :class:`RequestParser` keeps the dialogue
context between utterances (for "it") when a session talks to the robot. The only
exception either raises for any text is :class:`executive.language.errors.NotUnderstood`
(or its subclass :class:`NothingToReferTo`).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Any

from lark import Lark, Token, Transformer
from lark.exceptions import LarkError, UnexpectedInput

from executive.language.clauses import DIRECT_ONLY, EXAMPLES, Build, Outcome, Parts
from executive.language.errors import NotUnderstood
from executive.language.grounding import Grounder, NounPhrase
from executive.language.intents import BUILDERS
from executive.language.lemmatizer import noun_lemma
from executive.language.lexicon import Lexicon
from executive.language.request import (
    Answer,
    Clause,
    Context,
    DirectCommand,
    Intent,
    MemoryUpdate,
    NounKind,
    Request,
)
from executive.language.tagger import MAX_CHARACTERS, Tagged, TaggedLexer, Word, tag
from executive.language.vocabulary import ADJECTIVES, ORDINALS

__all__ = ["GRAMMAR_PATH", "RequestParser", "grammar", "parse_request"]

logger = logging.getLogger(__name__)

#: The grammar file (documented in docs/language.md).
GRAMMAR_PATH = Path(__file__).with_name("grammar.lark")


@lru_cache(maxsize=1)
def grammar() -> Lark:
    """The LALR(1) parser of ``grammar.lark`` over tagged words (built once per process).

    ``strict`` makes lark refuse a grammar with any shift/reduce conflict, so an edit that
    makes the grammar ambiguous fails at once instead of silently preferring a reading.
    ``cache`` keeps lark's LALR tables in the temporary folder, keyed by the grammar, the
    options and lark's version (so an edited grammar is analysed, and checked, again):
    building them took about a third of a second of every ``taskexec parse``.
    """
    return Lark(
        GRAMMAR_PATH.read_text(encoding="utf-8"),
        parser="lalr",
        lexer=TaggedLexer,
        start="start",
        strict=True,
        cache=True,
    )


@dataclass(frozen=True)
class _Sentence:
    clauses: tuple[Parts, ...] = ()
    other: Parts | None = None


class _ToParts(Transformer[Token, Any]):
    """Parse tree -> noun phrases, clause parts and sentences."""

    def __init__(self, tags: list[Tagged]) -> None:
        super().__init__()
        self._tags = tags

    def _item(self, token: Token) -> Tagged:
        position = token.start_pos
        if isinstance(position, int) and 0 <= position < len(self._tags):
            return self._tags[position]
        return Tagged(token.type, ())

    def _np(self, children: list[Any], *, one: bool = False, pronoun: bool = False) -> NounPhrase:
        determiner: str | None = None
        number: int | None = None
        trailing: int | None = None
        words: list[Word] = []
        for child in children:
            item = self._item(child)
            if item.type in {"DET_DEF", "DET_INDEF"} and words:
                continue  # "a cup of the juice": the first determiner counts
            if item.type == "OF":
                words.extend(item.words)
            elif item.type == "DET_DEF":
                determiner = "definite"
            elif item.type == "DET_INDEF":
                determiner = "indefinite"
            elif item.type == "NUMBER":
                if words:
                    trailing = item.number
                else:
                    number = item.number
            elif item.type in {"WORD", "SALAD"}:
                words.extend(item.words)
        return NounPhrase(tuple(words), determiner, number, trailing, pronoun=pronoun, one=one)

    def noun(self, children: list[Any]) -> NounPhrase:
        return self._np(children)

    def one(self, children: list[Any]) -> NounPhrase:
        return self._np(children, one=True)

    def pronoun(self, children: list[Any]) -> NounPhrase:
        return NounPhrase((), pronoun=True)

    def nps(self, children: list[Any]) -> tuple[NounPhrase, ...]:
        return tuple(c for c in children if isinstance(c, NounPhrase))

    def __default__(self, data: Any, children: list[Any], meta: Any) -> Any:
        name = str(data)
        items = tuple(self._item(c) if isinstance(c, Token) else c for c in children)
        if name == "start":
            return [c for c in children if isinstance(c, _Sentence)]
        if name == "sentence":
            return next((c for c in children if isinstance(c, _Sentence)), _Sentence())
        if name == "clauses":
            return _Sentence(clauses=tuple(c for c in children if isinstance(c, Parts)))
        parts = Parts(name, items)
        if name in BUILDERS and name not in _clause_rules():
            return _Sentence(other=parts)
        return parts


@lru_cache(maxsize=1)
def _clause_rules() -> frozenset[str]:
    """The rules that are alternatives of ``clause`` in the grammar (they may be chained)."""
    return frozenset(str(r.expansion[0].name) for r in grammar().rules if str(r.origin.name) == "clause")


def _example_for(tags: list[Tagged]) -> str:
    if any(item.type == "EACH" for item in tags):
        return EXAMPLES["EACH"]
    for item in tags:
        if item.type in EXAMPLES:
            return EXAMPLES[item.type]
    return EXAMPLES["V_BRING"]


@dataclass
class RequestParser:
    """Parses utterances against one lexicon, remembering the last object mentioned.

    Use :meth:`parse` for each utterance of a dialogue; rebuild with a new lexicon when
    memory gained or lost instances.
    """

    lexicon: Lexicon
    context: Context = field(default_factory=Context)

    def parse(self, text: str) -> Request:
        """Parse ``text`` and keep its context for the next utterance."""
        request = parse_request(text, self.lexicon, self.context)
        self.context = request.context
        return request


def parse_request(text: str, lexicon: Lexicon, context: Context | None = None) -> Request:
    """Understand one utterance.

    Args:
        text: what the person typed or said.
        lexicon: the words memory can ground (:meth:`Lexicon.from_memory`).
        context: the dialogue so far (the last object mentioned, for "it").

    Returns:
        the structured request.

    Raises:
        NotUnderstood: no request matches; the error says what was understood, what was
            not, and gives a sentence that works.
    """
    context = context or Context()
    if not isinstance(text, str) or len(text) > MAX_CHARACTERS:
        raise NotUnderstood(str(text)[:80], reason=f"an utterance is at most {MAX_CHARACTERS} characters")
    tags = tag(text, lexicon)
    if not any(t.type not in {"_SEP", "_POLITE"} for t in tags):
        raise NotUnderstood(text, reason="there is no request in it", example=EXAMPLES["V_BRING"])
    try:
        sentences: list[_Sentence] = _ToParts(tags).transform(grammar().parse(tags))  # type: ignore[arg-type]
    except (UnexpectedInput, LarkError) as exc:
        understood = [t.value for t in tags if t.type not in {"WORD", "_SEP", "COMMA"} and t.value]
        words = [t.value for t in tags if t.type == "WORD"]
        known = [w for w in words if _known_word(w, lexicon)]
        unknown = [w for w in words if w not in known]
        raise NotUnderstood(
            text,
            understood=understood + known,
            not_understood=[*unknown, _near(exc, tags)],
            example=_example_for(tags),
            reason="the words do not form a request the grammar knows",
        ) from None
    grounder = Grounder(lexicon, last_object=context.last_object, text=text)
    build = Build(lexicon, grounder, text, pending=context.question)
    outcomes: list[Outcome] = []
    for sentence in sentences:
        for parts in (*sentence.clauses, *((sentence.other,) if sentence.other else ())):
            outcome = BUILDERS[parts.rule](parts, build)
            outcome.rule = outcome.rule or parts.rule
            outcomes.append(outcome)
    return _assemble(text, outcomes, grounder, tags, lexicon)


def _known_word(word: str, lexicon: Lexicon) -> bool:
    return (
        lexicon.knows_phrase(word)
        or lexicon.knows_phrase(noun_lemma(word))
        or word in lexicon.modifiers
        or word in ADJECTIVES
        or word in ORDINALS
    )


def _near(exc: Exception, tags: list[Tagged]) -> str:
    token = getattr(exc, "token", None)
    if isinstance(token, Token):
        if token.type == "$END":
            return f"(the sentence ends after {tags[-1].value!r})" if tags else "(nothing)"
        return f"(no request goes on with {str(token.value) or token.type!r} there)"
    return f"(after {tags[-1].value!r})" if tags else "(nothing)"


#: predicates that say where an object is; an object has one place at a time
_PLACE_PREDICATES = frozenset({"objectAt", "inHand"})


def _is_place_atom(node: object) -> bool:
    from domains.goal.ast import Atom

    return isinstance(node, Atom) and node.predicate in _PLACE_PREDICATES


def _placed_objects(goal: str, *, only: bool) -> frozenset[str] | None:
    """Objects whose place ``goal`` sets (first argument of a positive objectAt/inHand).

    With ``only``, None unless the goal says nothing but such places (a bring's goal).
    """
    from domains.goal.ast import And, Atom, Exists, Not, nnf, walk
    from domains.goal.parser import parse_formula
    from knowledge.errors import TaskexecError

    try:
        formula = nnf(parse_formula(goal))
    except TaskexecError:
        return None
    nodes = list(walk(formula))
    negated = {id(n.arg) for n in nodes if isinstance(n, Not)}
    out: set[str] = set()
    for node in nodes:
        if isinstance(node, Atom) and id(node) not in negated and node.predicate in _PLACE_PREDICATES:
            out.add(str(getattr(node.args[0], "name", node.args[0])))
        elif only and not (isinstance(node, And | Exists) or _is_place_atom(node)):
            return None
    return frozenset(out)


def _final_goals(clauses: list[Clause], grounder: Grounder) -> list[str]:
    """The clauses' goals, without a bring that a later clause takes further.

    "fetch the salad bowl and place it on the sideboard": the fetch is the way to the
    sideboard, not a wish to hold the bowl; a later clause that sets where the same
    objects end up supersedes a bring's ``(inHand X human_hand)`` (both cannot hold at
    once, and the person asked for the last one).
    """
    goals = [(c, c.goal) for c in clauses if c.goal is not None]
    kept: list[str] = []
    for k, (clause, goal) in enumerate(goals):
        assert goal is not None
        brought = _placed_objects(goal, only=True) if clause.intent is Intent.BRING else None
        if brought:
            later: set[str] = set()
            for _, g in goals[k + 1 :]:
                later |= _placed_objects(g or "", only=False) or frozenset()
            if brought <= later:
                grounder.notes.append(
                    f"{', '.join(sorted(brought))}: fetched on the way to where the request puts "
                    f"{'it' if len(brought) == 1 else 'them'}, not handed over"
                )
                continue
        kept.append(goal)
    return kept


def _assemble(
    text: str, outcomes: list[Outcome], grounder: Grounder, tags: list[Tagged], lexicon: Lexicon
) -> Request:
    direct = any(o.rule in DIRECT_ONLY for o in outcomes)
    clauses: list[Clause] = []
    for o in outcomes:
        if o.clause is None:
            continue
        clause = o.clause
        if direct and o.as_command is not None and clause.command is None:
            operator, roles = o.as_command
            params = lexicon.operators.get(operator)
            names = [p for p, _ in params] if params else list(roles)
            clause = Clause(
                Intent.DIRECT,
                command=DirectCommand(operator, tuple((n, roles.get(n)) for n in names)),
                nouns=clause.nouns,
            )
        clauses.append(clause)
    updates = tuple(o.update for o in outcomes if o.update is not None)
    answers = [o.answer for o in outcomes if o.answer is not None]
    stop = any(o.stop for o in outcomes)
    goals = _final_goals(clauses, grounder)
    commands = tuple(c.command for c in clauses if c.command is not None)
    if stop:
        intent = Intent.STOP
    elif len(clauses) > 1:
        intent = Intent.SEQUENCE
    elif clauses:
        intent = clauses[0].intent
    elif answers:
        intent = Intent.ANSWER
    else:
        intent = Intent.TELL
    goal: str | None = None
    if not stop and goals and not commands:
        goal = goals[0] if len(goals) == 1 else f"(and {' '.join(goals)})"
    if not stop and goals and commands:
        grounder.notes.append("goals and direct commands in one utterance: run the clauses in order")
        commands_out: tuple[DirectCommand, ...] = ()
    else:
        commands_out = () if stop else commands
    nouns = tuple(grounder.nouns)
    affordances = tuple(
        dict.fromkeys(
            (s, n.affordance) for n in nouns if n.affordance for s in n.symbols if not s.startswith("?")
        )
    )
    affordances += tuple(
        dict.fromkeys(
            (n.class_name, n.affordance)
            for n in nouns
            if n.affordance and n.kind is NounKind.VARIABLE and n.class_name
        )
    )
    unresolved = tuple(dict.fromkeys(n.symbol for n in nouns if n.kind in {NounKind.CLASS, NounKind.UNKNOWN}))
    answer: Answer | None = answers[-1] if answers else None
    questions = tuple(grounder.questions)
    updates_out: tuple[MemoryUpdate, ...] = updates
    corrections = tuple(dict.fromkeys((w.text, w.read) for t in tags for w in t.words if w.text != w.read))
    last = grounder.last_object
    return Request(
        text=text,
        intent=intent,
        goal=goal,
        commands=commands_out,
        clauses=tuple(clauses),
        nouns=nouns,
        affordances=tuple(dict.fromkeys(affordances)),
        unresolved=unresolved,
        memory_updates=updates_out,
        answer=answer,
        questions=questions,
        unknown_words=tuple(dict.fromkeys(grounder.unknown_words)),
        corrections=corrections,
        notes=tuple(dict.fromkeys(grounder.notes)),
        certain=not questions and not any(n.kind is NounKind.UNKNOWN for n in nouns),
        context=Context(last_object=last, question=questions[0] if questions else None),
    )
