"""Goals achieved earlier in a session stay achieved, unless the new request contradicts them.

Beyond the dissertation: its user study saw plans undo what an earlier request had
achieved (a cup put on the table, taken away again by the next plan). The ledger keeps
the ground literals of every goal reached in the session; each new goal is planned
together with those that still hold and do not contradict it, so the planner must leave
them as they are. A protected literal contradicts the new goal when the new goal asks for
its negation, or puts the same object somewhere else (an object is at one place or in one
hand at a time). Each literal given up is reported with the reason, so the monitor can
say when and why it undoes an earlier goal.
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from dataclasses import dataclass

from domains.goal.ast import And, Atom, Const, Formula, Not, to_text

__all__ = ["GoalLedger", "Protection", "Undone", "contradiction", "ground_literals"]

logger = logging.getLogger(__name__)

#: Predicates that place an object: an object satisfies at most one of them at a time.
PLACING = frozenset({"objectAt", "inHand"})


@dataclass(frozen=True)
class Undone:
    """An earlier goal literal given up, with the reason in words."""

    literal: str
    reason: str

    def text(self) -> str:
        return f"undoing the earlier goal {self.literal}: {self.reason}"


@dataclass(frozen=True)
class Protection:
    """The goal to plan for: the new goal plus the earlier literals kept."""

    goal: Formula
    protected: tuple[str, ...]
    undone: tuple[Undone, ...]


def ground_literals(goal: Formula) -> list[tuple[Atom, bool]]:
    """The ground literals among ``goal``'s top-level conjuncts, as (atom, positive)."""
    out: list[tuple[Atom, bool]] = []
    stack = [goal]
    while stack:
        f = stack.pop(0)
        if isinstance(f, And):
            stack[:0] = list(f.args)
        elif isinstance(f, Atom) and all(isinstance(t, Const) for t in f.args):
            out.append((f, True))
        elif isinstance(f, Not) and isinstance(f.arg, Atom) and all(isinstance(t, Const) for t in f.arg.args):
            out.append((f.arg, False))
    return out


def _args(atom: Atom) -> tuple[str, ...]:
    return tuple(t.name for t in atom.args if isinstance(t, Const))


def _text(atom: Atom, positive: bool) -> str:
    return to_text(atom) if positive else f"(not {to_text(atom)})"


def contradiction(old: tuple[Atom, bool], new: tuple[Atom, bool]) -> str | None:
    """Why the new literal contradicts the old one, or None when both can hold together."""
    (oa, op), (na, np_) = old, new
    if oa == na and op != np_:
        return f"the new request asks for {_text(na, np_)}"
    same_object = _args(oa)[:1] == _args(na)[:1]
    if op and np_ and oa.predicate in PLACING and na.predicate in PLACING and oa != na and same_object:
        where = "at" if na.predicate == "objectAt" else "in"
        return f"the new request wants {_args(na)[0]} {where} {_args(na)[-1]}"
    return None


class GoalLedger:
    """The goal literals reached in this session, oldest first."""

    def __init__(self) -> None:
        self._literals: list[tuple[Atom, bool]] = []

    @property
    def literals(self) -> tuple[str, ...]:
        return tuple(_text(a, p) for a, p in self._literals)

    def record(self, goal: Formula) -> None:
        """Add the ground literals of a goal just reached; drop older ones it contradicts."""
        new = ground_literals(goal)
        kept = [old for old in self._literals if not any(contradiction(old, n) for n in new)]
        for lit in new:
            if lit not in kept:
                kept.append(lit)
        self._literals = kept

    def forget(self, literal: str) -> None:
        self._literals = [x for x in self._literals if _text(*x) != literal]

    def protect(self, goal: Formula, holds: Callable[[Formula], bool]) -> Protection:
        """``goal`` with every earlier literal that still holds and does not contradict it.

        Args:
            goal: the new goal (memory names).
            holds: whether a literal holds in the current memory; literals that no longer
                hold (someone else changed them) are neither protected nor restored.
        """
        new = ground_literals(goal)
        protected: list[tuple[Atom, bool]] = []
        undone: list[Undone] = []
        for old in self._literals:
            if old in new:
                continue
            why = next((w for n in new if (w := contradiction(old, n)) is not None), None)
            formula: Formula = old[0] if old[1] else Not(old[0])
            if why is not None:
                if holds(formula):
                    undone.append(Undone(_text(*old), why))
                continue
            if holds(formula):
                protected.append(old)
        if not protected:
            return Protection(goal, (), tuple(undone))
        parts = [goal, *(a if p else Not(a) for a, p in protected)]
        flat: list[Formula] = []
        for part in parts:
            flat.extend(part.args if isinstance(part, And) else (part,))
        return Protection(And(tuple(flat)), tuple(_text(a, p) for a, p in protected), tuple(undone))
