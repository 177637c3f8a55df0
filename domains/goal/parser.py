"""Parser of the goal language (PDDL goal expressions plus a counting form).

The same grammar reads the operators' PDDL-text preconditions and effects (with their
``?parameters``), so there is one parser for both. Every syntax error names line and
column [1-based]; nothing is evaluated as code.

Grammar::

    formula := (and formula*) | (or formula*) | (not formula) | (imply formula formula)
             | (exists (typed-vars) formula) | (forall (typed-vars) formula)
             | (at-least N (?x - class) formula) | (= term term) | (predicate term*)
    effect  := (and effect*) | (not atom) | atom | (when formula effect)
             | (forall (typed-vars) effect)
    typed-vars := ?a ?b - type ?c - type ...      (untyped variables are of type object)
    term    := ?variable | constant
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass

from domains.errors import GoalSyntaxError
from domains.goal.ast import (
    TRUE,
    And,
    AtLeast,
    Atom,
    Const,
    Effect,
    Equals,
    Exists,
    Forall,
    Formula,
    Imply,
    Not,
    Or,
    Term,
    TypedVar,
    Var,
)

__all__ = [
    "MAX_COUNT",
    "MAX_DEPTH",
    "MAX_GOAL_CHARS",
    "SExpr",
    "goal_of_problem_text",
    "parse_effects",
    "parse_formula",
    "parse_typed_vars",
    "read_sexprs",
]

_NAME = re.compile(r"[A-Za-z][A-Za-z0-9_\-]*\Z")
_KEYWORDS = {"and", "or", "not", "imply", "exists", "forall", "at-least", "=", "when"}


@dataclass(frozen=True)
class SExpr:
    """A token (``items`` is None) or a parenthesised list, with its position."""

    text: str
    items: tuple[SExpr, ...] | None
    line: int
    column: int

    @property
    def is_list(self) -> bool:
        return self.items is not None


#: Limits on what a goal may be: each is far beyond any request a person makes, and each
#: keeps a short input from exhausting the machine (a goal nested 500 deep overflowed
#: Python's stack; a count of 10^11 asked the grounder for that many variables).
MAX_GOAL_CHARS = 100_000
MAX_DEPTH = 64  #: parentheses open at once
MAX_COUNT = 100  #: the largest N of (at-least N ...)


def read_sexprs(text: str, source: str = "<goal>") -> list[SExpr]:
    """Read every top-level s-expression of ``text`` (``;`` starts a comment).

    Raises:
        GoalSyntaxError: unbalanced parentheses, a text longer than :data:`MAX_GOAL_CHARS`
            or nested deeper than :data:`MAX_DEPTH`.
    """
    if len(text) > MAX_GOAL_CHARS:
        raise GoalSyntaxError(
            f"the text is {len(text)} characters long; a goal may have at most {MAX_GOAL_CHARS}",
            1,
            1,
            source,
        )
    stack: list[tuple[list[SExpr], int, int]] = []
    top: list[SExpr] = []
    line, col = 1, 1
    i, n = 0, len(text)
    while i < n:
        ch = text[i]
        if ch == "\n":
            line, col = line + 1, 1
            i += 1
            continue
        if ch.isspace():
            i += 1
            col += 1
            continue
        if ch == ";":
            while i < n and text[i] != "\n":
                i += 1
            continue
        if ch == "(":
            if len(stack) >= MAX_DEPTH:
                raise GoalSyntaxError(f"nested deeper than {MAX_DEPTH} levels", line, col, source)
            stack.append(([], line, col))
            i += 1
            col += 1
            continue
        if ch == ")":
            if not stack:
                raise GoalSyntaxError("unexpected ')'", line, col, source)
            items, l0, c0 = stack.pop()
            node = SExpr("(", tuple(items), l0, c0)
            (stack[-1][0] if stack else top).append(node)
            i += 1
            col += 1
            continue
        j = i
        while j < n and not text[j].isspace() and text[j] not in "();":
            j += 1
        node = SExpr(text[i:j], None, line, col)
        (stack[-1][0] if stack else top).append(node)
        col += j - i
        i = j
    if stack:
        _, l0, c0 = stack[-1]
        raise GoalSyntaxError("'(' is never closed", l0, c0, source)
    return top


class _Parser:
    def __init__(self, source: str, parameters: Mapping[str, str]) -> None:
        self.source = source
        self.parameters = dict(parameters)

    def error(self, node: SExpr, message: str) -> GoalSyntaxError:
        return GoalSyntaxError(message, node.line, node.column, self.source)

    def head(self, node: SExpr) -> str:
        if not node.is_list:
            raise self.error(node, f"expected '(', found {node.text!r}")
        assert node.items is not None
        if not node.items:
            raise self.error(node, "empty expression '()'")
        first = node.items[0]
        if first.is_list:
            raise self.error(first, "expected a predicate or connective name, found '('")
        return first.text.lower() if first.text.lower() in _KEYWORDS else first.text

    def term(self, node: SExpr, scope: Mapping[str, str]) -> Term:
        if node.is_list:
            raise self.error(node, "expected a constant or ?variable, found '('")
        text = node.text
        if text.startswith("?"):
            name = text[1:]
            if not _NAME.match(name):
                raise self.error(node, f"bad variable name {text!r}")
            if name not in scope:
                raise self.error(node, f"variable {text!r} is not bound by a quantifier or parameter")
            return Var(name, (node.line, node.column))
        if not _NAME.match(text):
            raise self.error(node, f"bad constant name {text!r} (letters, digits, '_' and '-' only)")
        return Const(text, (node.line, node.column))

    def typed_vars(self, node: SExpr) -> tuple[TypedVar, ...]:
        if not node.is_list:
            raise self.error(node, f"expected a variable list '(?x - type ...)', found {node.text!r}")
        assert node.items is not None
        out: list[TypedVar] = []
        pending: list[SExpr] = []
        items = list(node.items)
        k = 0
        while k < len(items):
            item = items[k]
            if item.is_list:
                raise self.error(item, "expected ?variable, '-' or a type name, found '('")
            if item.text == "-":
                if not pending:
                    raise self.error(item, "'-' without variables before it")
                if k + 1 >= len(items) or items[k + 1].is_list or items[k + 1].text.startswith("?"):
                    raise self.error(item, "'-' must be followed by a type name")
                type_node = items[k + 1]
                if not _NAME.match(type_node.text):
                    raise self.error(type_node, f"bad type name {type_node.text!r}")
                out.extend(TypedVar(p.text[1:], type_node.text, (p.line, p.column)) for p in pending)
                pending = []
                k += 2
                continue
            if not item.text.startswith("?") or not _NAME.match(item.text[1:]):
                raise self.error(item, f"expected ?variable, found {item.text!r}")
            pending.append(item)
            k += 1
        out.extend(TypedVar(p.text[1:], "object", (p.line, p.column)) for p in pending)
        if not out:
            raise self.error(node, "a quantifier needs at least one variable")
        names = [v.name for v in out]
        for v in out:
            if names.count(v.name) > 1:
                raise GoalSyntaxError(f"variable '?{v.name}' declared twice", *v.pos, self.source)
        return tuple(out)

    def arity(self, node: SExpr, word: str, n: int) -> tuple[SExpr, ...]:
        assert node.items is not None
        args = node.items[1:]
        if len(args) != n:
            raise self.error(node, f"'{word}' takes {n} argument(s), got {len(args)}")
        return args

    def formula(self, node: SExpr, scope: Mapping[str, str]) -> Formula:
        word = self.head(node)
        assert node.items is not None
        args = node.items[1:]
        if word == "and":
            return And(tuple(self.formula(a, scope) for a in args))
        if word == "or":
            return Or(tuple(self.formula(a, scope) for a in args))
        if word == "not":
            (a,) = self.arity(node, word, 1)
            return Not(self.formula(a, scope))
        if word == "imply":
            a, b = self.arity(node, word, 2)
            return Imply(self.formula(a, scope), self.formula(b, scope))
        if word in ("exists", "forall"):
            vs_node, body = self.arity(node, word, 2)
            vs = self.typed_vars(vs_node)
            inner = {**scope, **{v.name: v.type for v in vs}}
            return (Exists if word == "exists" else Forall)(vs, self.formula(body, inner))
        if word == "at-least":
            n_node, vs_node, body = self.arity(node, word, 3)
            if (
                n_node.is_list
                or not n_node.text.isascii()
                or not n_node.text.isdigit()
                or int(n_node.text) < 1
            ):
                raise self.error(n_node, "'at-least' needs a positive whole number first")
            if len(n_node.text) > 6 or int(n_node.text) > MAX_COUNT:
                raise self.error(n_node, f"'at-least' counts at most {MAX_COUNT} things, got {n_node.text}")
            vs = self.typed_vars(vs_node)
            if len(vs) != 1:
                raise self.error(
                    vs_node, "'at-least' counts exactly one variable: (at-least N (?x - class) ...)"
                )
            inner = {**scope, vs[0].name: vs[0].type}
            return AtLeast(int(n_node.text), vs[0], self.formula(body, inner), (node.line, node.column))
        if word == "=":
            a, b = self.arity(node, word, 2)
            return Equals(self.term(a, scope), self.term(b, scope))
        if word == "when":
            raise self.error(node, "'when' is only allowed in effects")
        if not _NAME.match(word):
            raise self.error(node.items[0], f"bad predicate name {word!r}")
        return Atom(word, tuple(self.term(a, scope) for a in args), (node.line, node.column))

    def atom(self, node: SExpr, scope: Mapping[str, str]) -> Atom:
        result = self.formula(node, scope)
        if not isinstance(result, Atom):
            raise self.error(node, "expected a predicate atom '(predicate arg...)'")
        return result

    def effects(
        self, node: SExpr, scope: Mapping[str, str], condition: Formula, vs: tuple[TypedVar, ...]
    ) -> list[Effect]:
        word = self.head(node)
        assert node.items is not None
        args = node.items[1:]
        if word == "and":
            out: list[Effect] = []
            for a in args:
                out.extend(self.effects(a, scope, condition, vs))
            return out
        if word == "not":
            (a,) = self.arity(node, word, 1)
            return [Effect(self.atom(a, scope), False, condition, vs)]
        if word == "when":
            c, e = self.arity(node, word, 2)
            cond = self.formula(c, scope)
            combined = cond if condition == TRUE else And((condition, cond))
            return self.effects(e, scope, combined, vs)
        if word == "forall":
            vs_node, body = self.arity(node, word, 2)
            new = self.typed_vars(vs_node)
            inner = {**scope, **{v.name: v.type for v in new}}
            return self.effects(body, inner, condition, vs + new)
        if word in _KEYWORDS:
            raise self.error(node, f"'{word}' is not allowed in an effect")
        return [Effect(self.atom(node, scope), True, condition, vs)]


def _single(text: str, source: str) -> SExpr:
    nodes = read_sexprs(text, source)
    if not nodes:
        raise GoalSyntaxError("empty expression", 1, 1, source)
    if len(nodes) > 1:
        extra = nodes[1]
        raise GoalSyntaxError(
            "more than one expression; wrap them in (and ...)", extra.line, extra.column, source
        )
    return nodes[0]


def parse_formula(
    text: str, *, parameters: Mapping[str, str] | None = None, source: str = "<goal>"
) -> Formula:
    """Parse one goal or precondition expression.

    Args:
        text: the expression, e.g. ``"(objectAt green_cup dining_table)"``.
        parameters: variables in scope (operator parameters: name without ``?`` -> type).
        source: named in error messages (a file name, or ``<goal>``).

    Raises:
        GoalSyntaxError: malformed text, with line and column.
    """
    parser = _Parser(source, parameters or {})
    return parser.formula(_single(text, source), parser.parameters)


def parse_effects(
    text: str, *, parameters: Mapping[str, str] | None = None, source: str = "<effect>"
) -> list[Effect]:
    """Parse an effect expression (literal, ``and``, ``when``, ``forall``) into flat effects."""
    parser = _Parser(source, parameters or {})
    return parser.effects(_single(text, source), parser.parameters, TRUE, ())


def parse_typed_vars(text: str, source: str = "<parameters>") -> tuple[TypedVar, ...]:
    """Parse ``(?a - t ?b - u)``."""
    parser = _Parser(source, {})
    return parser.typed_vars(_single(text, source))


def goal_of_problem_text(text: str, source: str) -> Formula:
    """The ``:goal`` of a full PDDL problem file ``(define (problem ...) ... (:goal ...))``."""
    nodes = read_sexprs(text, source)
    if len(nodes) != 1 or not nodes[0].is_list:
        raise GoalSyntaxError("expected one (define (problem ...) ...) form", 1, 1, source)
    define = nodes[0]
    assert define.items is not None
    if not define.items or define.items[0].is_list or define.items[0].text.lower() != "define":
        raise GoalSyntaxError("expected (define (problem ...) ...)", define.line, define.column, source)
    for section in define.items[1:]:
        if (
            section.is_list
            and section.items
            and not section.items[0].is_list
            and section.items[0].text.lower() == ":goal"
        ):
            if len(section.items) != 2:
                raise GoalSyntaxError(
                    "(:goal ...) holds exactly one expression", section.line, section.column, source
                )
            parser = _Parser(source, {})
            return parser.formula(section.items[1], {})
    raise GoalSyntaxError("the problem file has no (:goal ...) section", define.line, define.column, source)
