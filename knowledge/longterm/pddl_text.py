"""A light check of the PDDL text in operator specifications.

The operator library stores preconditions and effects as PDDL text; the ``domains``
package parses them fully when it builds a planning domain. Catching the common mistakes
here (unbalanced parentheses, a typo in a parameter name, an effect that is not a literal)
lets a bad operator file fail when it is loaded, with the file and field in the message,
instead of deep inside domain generation. This is deliberately not a PDDL parser: it knows
s-expressions, variables, and the scoping of ``forall``/``exists``, nothing else.
"""

from __future__ import annotations

import re
from collections.abc import Iterable

from knowledge.longterm.errors import OperatorError

__all__ = [
    "MAX_DEPTH",
    "NAME_PATTERN",
    "VARIABLE_PATTERN",
    "PddlTextError",
    "SExpr",
    "check_expression",
    "check_literal",
    "parse_sexpr",
    "parse_typed_parameters",
]

#: PDDL-safe names: operators, predicates, types, statecharts.
NAME_PATTERN = re.compile(r"[A-Za-z][A-Za-z0-9_\-]*")
#: Variables: ``?`` followed by a name.
VARIABLE_PATTERN = re.compile(r"\?[A-Za-z][A-Za-z0-9_\-]*")

_QUANTIFIERS = frozenset({"forall", "exists"})
_CONNECTIVES = _QUANTIFIERS | {"and", "or", "not", "imply", "when"}
_TOKEN = re.compile(r"\(|\)|[^\s()]+")

SExpr = str | list["SExpr"]


#: Deepest nesting accepted; operator text is a few levels deep, and this bounds recursion.
MAX_DEPTH = 64


class PddlTextError(OperatorError):
    """Malformed PDDL text; the message says what is wrong and where (character offset)."""


def _strip_comments(text: str) -> str:
    return "\n".join(line.split(";", 1)[0] for line in text.splitlines())


def parse_sexpr(text: str) -> SExpr:
    """Parse exactly one s-expression (a list or an atom) from ``text``.

    Raises:
        PddlTextError: empty text, unbalanced parentheses, or more than one expression.
    """
    stack: list[list[SExpr]] = []
    result: SExpr | None = None
    for match in _TOKEN.finditer(_strip_comments(text)):
        token = match.group()
        if result is not None:
            raise PddlTextError(
                f"unexpected {token!r} at offset {match.start()} after the complete expression"
            )
        if token == "(":
            if len(stack) >= MAX_DEPTH:
                raise PddlTextError(
                    f"expression nested deeper than {MAX_DEPTH} levels at offset {match.start()}"
                )
            stack.append([])
        elif token == ")":
            if not stack:
                raise PddlTextError(f"unbalanced ')' at offset {match.start()}")
            done = stack.pop()
            if stack:
                stack[-1].append(done)
            else:
                result = done
        elif stack:
            stack[-1].append(token)
        else:
            result = token
    if stack:
        raise PddlTextError(f"{len(stack)} unclosed '(' (missing ')' at the end)")
    if result is None:
        raise PddlTextError("empty expression")
    return result


def _variables(expr: SExpr) -> Iterable[str]:
    if isinstance(expr, str):
        if expr.startswith("?"):
            yield expr
        return
    for item in expr:
        yield from _variables(item)


def _check_atom(atom: str) -> None:
    if atom.startswith("?") and not VARIABLE_PATTERN.fullmatch(atom):
        raise PddlTextError(f"{atom!r} is not a valid variable (use ?name)")


def _check_scope(expr: SExpr, scope: frozenset[str], declared: Iterable[str]) -> None:
    if isinstance(expr, str):
        _check_atom(expr)
        if expr.startswith("?") and expr not in scope:
            names = ", ".join(sorted(declared)) or "none"
            raise PddlTextError(f"uses undeclared variable {expr}; declared parameters: {names}")
        return
    if expr and expr[0] in _QUANTIFIERS:
        if len(expr) != 3 or not isinstance(expr[1], list):
            raise PddlTextError(
                f"({expr[0]} ...) needs a variable list and one body: ({expr[0]} (?x - type) body)"
            )
        bound = [v for v in _variables(expr[1])]
        for v in bound:
            _check_atom(v)
        _check_scope(expr[2], scope | frozenset(bound), declared)
        return
    for item in expr:
        _check_scope(item, scope, declared)


def check_expression(text: str, parameters: Iterable[str]) -> SExpr | None:
    """Check a precondition: one balanced list expression using only ``parameters``.

    Variables bound by ``forall``/``exists`` are in scope inside their body. Empty text
    means "no precondition" and returns None.

    Raises:
        PddlTextError: unbalanced text, an atom instead of a list, or an undeclared variable.
    """
    if not text.strip():
        return None
    expr = parse_sexpr(text)
    if isinstance(expr, str):
        raise PddlTextError(f"expected a parenthesised expression, got the atom {expr!r}")
    declared = tuple(parameters)
    _check_scope(expr, frozenset(declared), declared)
    return expr


def check_literal(text: str, parameters: Iterable[str] | None = None) -> tuple[bool, str, tuple[str, ...]]:
    """Check an effect literal ``(pred t1 ...)`` or ``(not (pred t1 ...))``.

    Args:
        text: the literal.
        parameters: declared variables; None skips the scope check.

    Returns:
        ``(positive, predicate, terms)``.

    Raises:
        PddlTextError: not a literal, a bad predicate name, or an undeclared variable.
    """
    expr = parse_sexpr(text)
    positive = True
    if isinstance(expr, list) and expr and expr[0] == "not":
        if len(expr) != 2:
            raise PddlTextError(f"(not ...) takes exactly one literal, got {len(expr) - 1}")
        positive, expr = False, expr[1]
    if isinstance(expr, str) or not expr:
        raise PddlTextError("an effect must be a literal such as (inHand ?o ?h) or (not (open ?d))")
    head, *terms = expr
    if head in _CONNECTIVES:
        raise PddlTextError(
            f"an effect is one literal, not ({head} ...); list each literal as its own effect"
        )
    if not isinstance(head, str) or not (NAME_PATTERN.fullmatch(head) or head == "="):
        raise PddlTextError(f"predicate name {head!r} is not a PDDL name")
    for term in terms:
        if not isinstance(term, str):
            raise PddlTextError(
                f"literal ({head} ...) has a nested expression as argument; arguments are names"
            )
        _check_atom(term)
        if not term.startswith("?") and not NAME_PATTERN.fullmatch(term):
            raise PddlTextError(f"argument {term!r} of ({head} ...) is not a PDDL name or variable")
    if parameters is not None:
        declared = tuple(parameters)
        _check_scope(expr, frozenset(declared), declared)
    return positive, head, tuple(str(t) for t in terms)


def parse_typed_parameters(text: str) -> tuple[tuple[str, str], ...]:
    """Parse a PDDL typed variable list: ``"?r - robot ?from ?to - location"``.

    Every variable needs a type. Returns ``((name, type), ...)`` in order.

    Raises:
        PddlTextError: a missing type, a bad variable or type name, or a repeated variable.
    """
    tokens = text.split()
    result: list[tuple[str, str]] = []
    pending: list[str] = []
    i = 0
    while i < len(tokens):
        token = tokens[i]
        if token == "-":
            if not pending:
                raise PddlTextError(f"'-' at token {i + 1} has no variables before it")
            if i + 1 >= len(tokens):
                raise PddlTextError(f"'-' at the end: a type name must follow ({' '.join(pending)} - type)")
            type_name = tokens[i + 1]
            if not NAME_PATTERN.fullmatch(type_name):
                raise PddlTextError(f"type {type_name!r} is not a PDDL name")
            result.extend((v, type_name) for v in pending)
            pending = []
            i += 2
            continue
        if not VARIABLE_PATTERN.fullmatch(token):
            raise PddlTextError(f"{token!r} is not a variable (use ?name) in the parameter list")
        pending.append(token)
        i += 1
    if pending:
        raise PddlTextError(f"{' '.join(pending)} have no type; write '{' '.join(pending)} - type'")
    seen: set[str] = set()
    for name, _ in result:
        if name in seen:
            raise PddlTextError(f"variable {name} is declared twice")
        seen.add(name)
    return tuple(result)
