"""What a replacement did to a goal: each replaced symbol, the rewritten goal, the questions
asked on the way; and the goal's symbols as the manager finds and renames them.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from typing import Any, Literal

from domains.goal.ast import (
    And,
    AtLeast,
    Atom,
    Const,
    Equals,
    Exists,
    Forall,
    Formula,
    Imply,
    Not,
    Or,
    Term,
    TypedVar,
    to_text,
    walk,
)
from executive.replacement.errors import (
    StrategyOutcome,
)
from executive.replacement.hypotheses import Hypothesis
from executive.replacement.responder import Answer, Question, Responder

__all__ = [
    "Recorder",
    "Replacement",
    "ReplacementKind",
    "Rewrite",
    "SymbolMap",
    "goal_symbols",
    "rename_symbols",
]

ReplacementKind = Literal["instance", "location", "hypothesis", "object", "type"]


@dataclass(frozen=True)
class Replacement:
    """One symbol the manager filled in.

    Attributes:
        word: what the goal said (the person's word, a class, a quantifier type).
        symbol: what the planner gets (an instance, a place, a class for a type).
        kind: ``instance`` (the class's instance in memory), ``location`` (a class of
            place made a scenario place), ``hypothesis`` (a guessed instance), ``object``
            (another object, confirmed by the person), ``type`` (a quantifier's class
            replaced by another class).
        source: the strategy, or ``memory`` when memory answered directly.
        confidence: the (trust-weighted) confidence of the choice, 1.0 for memory.
        explanation: why, in words.
    """

    word: str
    symbol: str
    kind: ReplacementKind
    source: str
    confidence: float
    explanation: str


class SymbolMap(Mapping[str, str]):
    """Planner symbol -> the person's word; calling it maps a symbol (unknown ones map to themselves)."""

    def __init__(self, pairs: Mapping[str, str]) -> None:
        self._pairs = dict(pairs)

    def __getitem__(self, key: str) -> str:
        return self._pairs[key]

    def __iter__(self) -> Iterator[str]:
        return iter(self._pairs)

    def __len__(self) -> int:
        return len(self._pairs)

    def __call__(self, symbol: str) -> str:
        return self._pairs.get(symbol, symbol)

    def __repr__(self) -> str:
        return f"SymbolMap({self._pairs!r})"


@dataclass(frozen=True)
class Rewrite:
    """The goal as the planner should get it, and how it came about.

    Attributes:
        goal: the rewritten goal.
        replacements: every symbol filled in, in goal order.
        hypotheses: the hypothesis instances made for this goal.
        questions: questions asked and their answers.
        back: planner symbol -> the word of the original goal.
        original: the goal as given.
        outcomes: what each strategy asked answered (for the report).
    """

    goal: Formula
    replacements: tuple[Replacement, ...]
    hypotheses: tuple[Hypothesis, ...]
    questions: tuple[Answer, ...]
    back: SymbolMap
    original: Formula
    outcomes: tuple[StrategyOutcome, ...] = field(default=())

    @property
    def changed(self) -> bool:
        return self.goal != self.original

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready summary for ``run --json`` (``replacements`` and ``questions``)."""
        return {
            "goal": to_text(self.goal),
            "original_goal": to_text(self.original),
            "replacements": [
                {
                    "word": r.word,
                    "symbol": r.symbol,
                    "kind": r.kind,
                    "source": r.source,
                    "confidence": r.confidence,
                    "explanation": r.explanation,
                }
                for r in self.replacements
            ],
            "hypotheses": [
                {
                    "name": h.name,
                    "class": h.class_name,
                    "location": h.location,
                    "source": h.source,
                    "status": h.status,
                }
                for h in self.hypotheses
            ],
            "questions": [
                {"kind": a.question.kind, "question": a.question.text, "answer": a.answer}
                for a in self.questions
            ],
        }


class Recorder:
    """Passes questions on to the responder and keeps each with its answer."""

    def __init__(self, inner: Responder, log: list[Answer]) -> None:
        self.inner = inner
        self.log = log

    def confirm(self, question: Question) -> bool:
        answer = bool(self.inner.confirm(question))
        self.log.append(Answer(question, answer))
        return answer

    def where(self, question: Question) -> str | None:
        answer = self.inner.where(question)
        self.log.append(Answer(question, answer))
        return answer


def goal_symbols(formula: Formula) -> tuple[list[str], list[tuple[str, int]]]:
    """Constants in order of first appearance, and (type, instances needed) of quantifiers."""
    constants: dict[str, None] = {}
    types: dict[str, int] = {}
    for node in walk(formula):
        terms: tuple[Term, ...] = ()
        if isinstance(node, Atom):
            terms = node.args
        elif isinstance(node, Equals):
            terms = (node.left, node.right)
        for t in terms:
            if isinstance(t, Const):
                constants.setdefault(t.name, None)
        if isinstance(node, AtLeast):
            types[node.var.type] = max(types.get(node.var.type, 0), node.count)
        elif isinstance(node, Exists):
            for v in node.vars:
                types[v.type] = max(types.get(v.type, 0), 1)
    return list(constants), list(types.items())


def rename_symbols(formula: Formula, consts: Mapping[str, str], types: Mapping[str, str]) -> Formula:
    """``formula`` with constants and quantifier types renamed (top-down, applied once)."""
    if not consts and not types:
        return formula

    def term(t: Term) -> Term:
        return Const(consts[t.name], t.pos) if isinstance(t, Const) and t.name in consts else t

    def var(v: TypedVar) -> TypedVar:
        return TypedVar(v.name, types.get(v.type, v.type), v.pos)

    def go(f: Formula) -> Formula:
        if isinstance(f, Atom):
            return Atom(f.predicate, tuple(term(t) for t in f.args), f.pos)
        if isinstance(f, Equals):
            return Equals(term(f.left), term(f.right))
        if isinstance(f, Not):
            return Not(go(f.arg))
        if isinstance(f, And):
            return And(tuple(go(a) for a in f.args))
        if isinstance(f, Or):
            return Or(tuple(go(a) for a in f.args))
        if isinstance(f, Imply):
            return Imply(go(f.left), go(f.right))
        if isinstance(f, Exists):
            return Exists(tuple(var(v) for v in f.vars), go(f.body))
        if isinstance(f, Forall):
            return Forall(tuple(var(v) for v in f.vars), go(f.body))
        if isinstance(f, AtLeast):
            return AtLeast(f.count, var(f.var), go(f.body), f.pos)
        return f

    return go(formula)
