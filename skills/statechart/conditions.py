"""Conditions: boolean expressions over literals, parsed into a typed AST (never evaluated as code).

A literal is a check on one data field: ``hand.force magnitude > 5`` is written
``magnitude(hand.force) > 5``. The same expressions serve two purposes:

* **conditions** installed on observers (``scope.field`` names an observer and one of its
  declared fields); they are evaluated in the thread that updates the observer and fire
  their event once, the first time they hold;
* **guards** on transitions, whose scopes are ``event`` (the event's payload), ``output``
  (the source state's outputs), ``input`` and ``local`` (the parent's parameters).

Syntax (``docs/statecharts.md`` has the full table)::

    expr    := term ("or" term)*
    term    := factor ("and" factor)*
    factor  := "not" factor | "(" expr ")" | literal
    literal := field OP operand            OP: < <= > >= == !=
             | field "in" "[" number "," number "]"
             | field "changed"
             | "distance" "(" field "," operand ")" ("<" | ">") number
             | "magnitude" "(" field ")" ("<" | ">") number
    operand := number | 'text' | true | false | $param | [x, y, z] | field

Checks are looked up in a :class:`CheckRegistry`, so a user can add checks; the
validator knows which field types each check takes.

One idea: the condition language, from text to a checked tree to a compiled test.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any

from skills.statechart.datatypes import pose_distance, vector_magnitude
from skills.statechart.errors import ConditionError

__all__ = [
    "MISSING",
    "And",
    "Check",
    "CheckRegistry",
    "Const",
    "Expr",
    "FieldRef",
    "Literal",
    "Not",
    "Operand",
    "Or",
    "ParamRef",
    "compile_condition",
    "fields_of",
    "parse_condition",
    "to_text",
    "validate_condition",
]


class _Missing:
    __slots__ = ()

    def __repr__(self) -> str:
        return "MISSING"


#: Returned by field getters when the data field has no value yet.
MISSING: Any = _Missing()


@dataclass(frozen=True)
class FieldRef:
    """A data field: ``scope.key`` (observer and field, or guard scope and key)."""

    scope: str
    key: str

    def __str__(self) -> str:
        return f"{self.scope}.{self.key}"


@dataclass(frozen=True)
class Const:
    """A constant operand."""

    value: Any


@dataclass(frozen=True)
class ParamRef:
    """``$key``: an input parameter of the state the condition belongs to, bound on entry."""

    key: str


Operand = FieldRef | Const | ParamRef


@dataclass(frozen=True)
class Literal:
    """One check on a data field, with its operands (thresholds, bounds, other fields)."""

    check: str
    subject: FieldRef
    args: tuple[Operand, ...] = ()


@dataclass(frozen=True)
class And:
    items: tuple[Expr, ...]


@dataclass(frozen=True)
class Or:
    items: tuple[Expr, ...]


@dataclass(frozen=True)
class Not:
    item: Expr


Expr = Literal | And | Or | Not


# ---------------------------------------------------------------- checks


@dataclass(frozen=True)
class Check:
    """A literal's check: ``test(subject_value, *operand_values) -> bool``.

    Attributes:
        subject_types: field types the subject may have (``None``: any type).
        arg_types: for each operand, the types it may have (``None``: any).
        stateful: the check compares with the value at installation (``changed``).
    """

    name: str
    test: Callable[..., bool]
    subject_types: frozenset[str] | None = None
    arg_types: tuple[frozenset[str] | None, ...] = ()
    stateful: bool = False
    symbol: str = ""


_NUM = frozenset({"int", "float", "any"})
_SPATIAL = frozenset({"pose", "vector3", "any"})
_VEC = frozenset({"vector3", "any"})


def _num(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _builtin_checks() -> list[Check]:
    return [
        Check("less", lambda a, b: _num(a) and _num(b) and a < b, _NUM, (_NUM,), symbol="<"),
        Check("less_equal", lambda a, b: _num(a) and _num(b) and a <= b, _NUM, (_NUM,), symbol="<="),
        Check("greater", lambda a, b: _num(a) and _num(b) and a > b, _NUM, (_NUM,), symbol=">"),
        Check("greater_equal", lambda a, b: _num(a) and _num(b) and a >= b, _NUM, (_NUM,), symbol=">="),
        Check("equals", lambda a, b: bool(a == b), None, (None,), symbol="=="),
        Check("not_equals", lambda a, b: bool(a != b), None, (None,), symbol="!="),
        Check("in_range", lambda a, lo, hi: _num(a) and lo <= a <= hi, _NUM, (_NUM, _NUM)),
        Check("changed", lambda a, initial: bool(a != initial), None, (), stateful=True),
        Check("distance_less", lambda a, b, d: pose_distance(a, b) < d, _SPATIAL, (_SPATIAL, _NUM)),
        Check("distance_greater", lambda a, b, d: pose_distance(a, b) > d, _SPATIAL, (_SPATIAL, _NUM)),
        Check("magnitude_less", lambda a, t: vector_magnitude(a) < t, _VEC, (_NUM,)),
        Check("magnitude_greater", lambda a, t: vector_magnitude(a) > t, _VEC, (_NUM,)),
    ]


class CheckRegistry:
    """The checks literals may use, keyed by name."""

    def __init__(self, checks: Iterable[Check] = ()) -> None:
        self._checks: dict[str, Check] = {}
        for c in checks:
            self.register(c)

    @classmethod
    def default(cls) -> CheckRegistry:
        """A fresh registry with the built-in checks (less, greater, in_range, changed,
        distance_less, magnitude_greater, ...)."""
        return cls(_builtin_checks())

    def register(self, check: Check) -> None:
        """Add (or replace) a check."""
        self._checks[check.name] = check

    def get(self, name: str) -> Check:
        """The check named ``name``, or :class:`ConditionError` listing the known ones."""
        try:
            return self._checks[name]
        except KeyError:
            raise ConditionError(
                f"unknown check {name!r}; known checks: {', '.join(sorted(self._checks))}"
            ) from None

    def names(self) -> tuple[str, ...]:
        return tuple(self._checks)


# ---------------------------------------------------------------- parser

_TOKEN = re.compile(
    r"""\s*(?:
        (?P<num>-?\d+(?:\.\d*)?(?:[eE][-+]?\d+)?|-?\.\d+(?:[eE][-+]?\d+)?)
      | (?P<str>'[^']*'|"[^"]*")
      | (?P<op><=|>=|==|!=|<|>)
      | (?P<punct>[()\[\],])
      | (?P<param>\$[A-Za-z_][A-Za-z0-9_]*)
      | (?P<name>[A-Za-z_][A-Za-z0-9_]*(?:\.[A-Za-z_][A-Za-z0-9_]*)*)
    )""",
    re.X,
)

_COMPARE = {
    "<": "less",
    "<=": "less_equal",
    ">": "greater",
    ">=": "greater_equal",
    "==": "equals",
    "!=": "not_equals",
}
_KEYWORDS = {"and", "or", "not", "in", "changed", "true", "false", "distance", "magnitude"}


@dataclass
class _Parser:
    text: str
    tokens: list[tuple[str, str, int]] = field(default_factory=list)
    pos: int = 0

    def fail(self, message: str) -> ConditionError:
        at = self.tokens[self.pos][2] if self.pos < len(self.tokens) else len(self.text)
        return ConditionError(f"condition {self.text!r}, at column {at + 1}: {message}")

    def tokenize(self) -> None:
        i = 0
        text = self.text
        while i < len(text):
            if text[i].isspace():
                i += 1
                continue
            m = _TOKEN.match(text, i)
            if not m or m.end() == i:
                raise ConditionError(
                    f"condition {text!r}, at column {i + 1}: unexpected character {text[i]!r}"
                )
            kind = m.lastgroup or ""
            value = m.group(kind)
            start = m.start(kind)
            self.tokens.append((kind, value, start))
            i = m.end()

    def peek(self) -> tuple[str, str]:
        if self.pos < len(self.tokens):
            k, v, _ = self.tokens[self.pos]
            return k, v
        return "end", ""

    def take(self) -> tuple[str, str]:
        tok = self.peek()
        if tok[0] == "end":
            raise self.fail("unexpected end of condition")
        self.pos += 1
        return tok

    def expect(self, value: str) -> None:
        _, v = self.peek()
        if v != value:
            raise self.fail(f"expected {value!r}, found {v or 'the end'!r}")
        self.pos += 1

    def is_word(self, word: str) -> bool:
        k, v = self.peek()
        return k == "name" and v == word

    def expr(self) -> Expr:
        items = [self.term()]
        while self.is_word("or"):
            self.pos += 1
            items.append(self.term())
        return items[0] if len(items) == 1 else Or(tuple(items))

    def term(self) -> Expr:
        items = [self.factor()]
        while self.is_word("and"):
            self.pos += 1
            items.append(self.factor())
        return items[0] if len(items) == 1 else And(tuple(items))

    def factor(self) -> Expr:
        if self.is_word("not"):
            self.pos += 1
            return Not(self.factor())
        if self.peek() == ("punct", "("):
            self.pos += 1
            inner = self.expr()
            self.expect(")")
            return inner
        return self.literal()

    def fieldref(self) -> FieldRef:
        k, v = self.take()
        if k != "name" or v in _KEYWORDS or "." not in v:
            self.pos -= 1
            raise self.fail(f"expected a data field 'scope.field', found {v!r}")
        scope, key = v.split(".", 1)
        return FieldRef(scope, key)

    def number(self) -> float | int:
        k, v = self.take()
        if k != "num":
            self.pos -= 1
            raise self.fail(f"expected a number, found {v!r}")
        return _to_number(v)

    def operand(self) -> Operand:
        k, v = self.peek()
        if k == "num":
            self.pos += 1
            return Const(_to_number(v))
        if k == "str":
            self.pos += 1
            return Const(v[1:-1])
        if k == "param":
            self.pos += 1
            return ParamRef(v[1:])
        if k == "name" and v in ("true", "false"):
            self.pos += 1
            return Const(v == "true")
        if (k, v) == ("punct", "["):
            self.pos += 1
            values = [self.number()]
            while self.peek() == ("punct", ","):
                self.pos += 1
                values.append(self.number())
            self.expect("]")
            return Const(tuple(float(x) for x in values))
        if k == "name":
            return self.fieldref()
        raise self.fail(f"expected a value, a $parameter or a data field, found {v or 'the end'!r}")

    def literal(self) -> Literal:
        if self.is_word("distance") or self.is_word("magnitude"):
            func = self.take()[1]
            self.expect("(")
            subject = self.fieldref()
            other: Operand | None = None
            if func == "distance":
                self.expect(",")
                other = self.operand()
            self.expect(")")
            k, op = self.take()
            if op not in ("<", ">"):
                self.pos -= 1
                raise self.fail(f"{func}(...) is compared with '<' or '>', found {op!r}")
            threshold = self.operand()
            suffix = "less" if op == "<" else "greater"
            args = (other, threshold) if other is not None else (threshold,)
            return Literal(f"{func}_{suffix}", subject, args)
        subject = self.fieldref()
        k, v = self.peek()
        if k == "op":
            self.pos += 1
            return Literal(_COMPARE[v], subject, (self.operand(),))
        if self.is_word("in"):
            self.pos += 1
            self.expect("[")
            lo = self.operand()
            self.expect(",")
            hi = self.operand()
            self.expect("]")
            return Literal("in_range", subject, (lo, hi))
        if self.is_word("changed"):
            self.pos += 1
            return Literal("changed", subject, ())
        raise self.fail(
            f"expected a comparison, 'in [lo, hi]' or 'changed' after {subject}, found {v or 'the end'!r}"
        )


def _to_number(text: str) -> float | int:
    return float(text) if any(c in text for c in ".eE") else int(text)


def parse_condition(text: str) -> Expr:
    """Parse a condition or guard; raises :class:`ConditionError` naming the column."""
    if not isinstance(text, str) or not text.strip():
        raise ConditionError(f"a condition must be a non-empty text, got {text!r}")
    p = _Parser(text)
    p.tokenize()
    expr = p.expr()
    if p.pos != len(p.tokens):
        raise p.fail(f"unexpected {p.tokens[p.pos][1]!r} after a complete condition")
    return expr


def to_text(expr: Expr) -> str:
    """The expression written back in the condition syntax (parses to an equal AST)."""
    if isinstance(expr, And):
        return " and ".join(_paren(i) for i in expr.items)
    if isinstance(expr, Or):
        return " or ".join(_paren(i) for i in expr.items)
    if isinstance(expr, Not):
        return f"not {_paren(expr.item)}"
    lit = expr
    name = lit.check
    inv = {v: k for k, v in _COMPARE.items()}
    if name in inv:
        return f"{lit.subject} {inv[name]} {_operand_text(lit.args[0])}"
    if name == "in_range":
        return f"{lit.subject} in [{_operand_text(lit.args[0])}, {_operand_text(lit.args[1])}]"
    if name == "changed":
        return f"{lit.subject} changed"
    if name.startswith("distance_"):
        op = "<" if name.endswith("less") else ">"
        return f"distance({lit.subject}, {_operand_text(lit.args[0])}) {op} {_operand_text(lit.args[1])}"
    if name.startswith("magnitude_"):
        op = "<" if name.endswith("less") else ">"
        return f"magnitude({lit.subject}) {op} {_operand_text(lit.args[0])}"
    args = ", ".join(_operand_text(a) for a in lit.args)
    return f"{name}({lit.subject}{', ' if args else ''}{args})"


def _paren(e: Expr) -> str:
    return f"({to_text(e)})" if isinstance(e, (And, Or)) else to_text(e)


def _operand_text(op: Operand) -> str:
    if isinstance(op, FieldRef):
        return str(op)
    if isinstance(op, ParamRef):
        return f"${op.key}"
    v = op.value
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return f"'{v}'"
    if isinstance(v, tuple):
        return "[" + ", ".join(repr(float(x)) for x in v) + "]"
    return repr(v)


def fields_of(expr: Expr) -> frozenset[FieldRef]:
    """Every data field the expression reads (subjects and field operands)."""
    out: set[FieldRef] = set()

    def walk(e: Expr) -> None:
        if isinstance(e, (And, Or)):
            for i in e.items:
                walk(i)
        elif isinstance(e, Not):
            walk(e.item)
        else:
            out.add(e.subject)
            out.update(a for a in e.args if isinstance(a, FieldRef))

    walk(expr)
    return frozenset(out)


def params_of(expr: Expr) -> frozenset[str]:
    """Every ``$parameter`` the expression refers to."""
    out: set[str] = set()

    def walk(e: Expr) -> None:
        if isinstance(e, (And, Or)):
            for i in e.items:
                walk(i)
        elif isinstance(e, Not):
            walk(e.item)
        else:
            out.update(a.key for a in e.args if isinstance(a, ParamRef))

    walk(expr)
    return frozenset(out)


def validate_condition(
    expr: Expr,
    field_type: Callable[[FieldRef], str | None],
    param_types: Mapping[str, str],
    checks: CheckRegistry,
    *,
    what: str = "condition",
) -> None:
    """Check every literal against the declared fields and parameters.

    Args:
        field_type: the declared type of a field, or None when the field does not exist
            (it should raise :class:`ConditionError` itself to list valid fields).
        param_types: the types of the ``$parameters`` the expression may use.
    """
    text = to_text(expr)

    def operand_type(op: Operand) -> str:
        if isinstance(op, FieldRef):
            t = field_type(op)
            if t is None:
                raise ConditionError(f"{what} {text!r}: unknown data field {op}")
            return t
        if isinstance(op, ParamRef):
            if op.key not in param_types:
                known = ", ".join(sorted(param_types)) or "none"
                raise ConditionError(
                    f"{what} {text!r}: unknown parameter ${op.key}; input parameters: {known}"
                )
            return param_types[op.key]
        v = op.value
        if isinstance(v, bool):
            return "bool"
        if isinstance(v, int):
            return "int"
        if isinstance(v, float):
            return "float"
        if isinstance(v, str):
            return "str"
        if isinstance(v, tuple) and len(v) == 3:
            return "vector3"
        return "any"

    def walk(e: Expr) -> None:
        if isinstance(e, (And, Or)):
            for i in e.items:
                walk(i)
            return
        if isinstance(e, Not):
            walk(e.item)
            return
        check = checks.get(e.check)
        st = operand_type(e.subject)
        if check.subject_types is not None and st not in check.subject_types:
            raise ConditionError(
                f"{what} {text!r}: check {e.check!r} needs a field of type "
                f"{' or '.join(sorted(check.subject_types - {'any'}))}, but {e.subject} is {st}"
            )
        if len(e.args) != len(check.arg_types):
            raise ConditionError(f"{what} {text!r}: check {e.check!r} takes {len(check.arg_types)} operands")
        for op, allowed in zip(e.args, check.arg_types, strict=True):
            ot = operand_type(op)
            if allowed is not None and ot not in allowed:
                raise ConditionError(
                    f"{what} {text!r}: check {e.check!r} needs an operand of type "
                    f"{' or '.join(sorted(allowed - {'any'}))}, got {ot}"
                )

    walk(expr)


Getter = Callable[[Any], Any]


def compile_condition(
    expr: Expr,
    getter: Callable[[FieldRef], Getter],
    checks: CheckRegistry,
    params: Mapping[str, Any] | None = None,
    initial_env: Any = None,
) -> Callable[[Any], bool]:
    """Turn the AST into a closure ``f(env) -> bool``.

    Args:
        getter: for a field, a function ``env -> value`` that returns :data:`MISSING` when
            the field has no value; a literal on a missing field is false.
        params: values of ``$parameters`` (bound now, at installation).
        initial_env: the environment at installation, for stateful checks (``changed``).
    """
    params = params or {}

    def operand(op: Operand) -> Getter:
        if isinstance(op, FieldRef):
            return getter(op)
        if isinstance(op, ParamRef):
            if op.key not in params:
                raise ConditionError(f"condition {to_text(expr)!r}: parameter ${op.key} has no value")
            value = params[op.key]
            return lambda env: value
        value = op.value
        return lambda env: value

    def build(e: Expr) -> Callable[[Any], bool]:
        if isinstance(e, And):
            parts = tuple(build(i) for i in e.items)
            return lambda env: all(p(env) for p in parts)
        if isinstance(e, Or):
            parts = tuple(build(i) for i in e.items)
            return lambda env: any(p(env) for p in parts)
        if isinstance(e, Not):
            inner = build(e.item)
            return lambda env: not inner(env)
        check = checks.get(e.check)
        test = check.test
        subject = getter(e.subject)
        if check.stateful:
            initial = subject(initial_env) if initial_env is not None else MISSING

            def stateful(env: Any) -> bool:
                v = subject(env)
                return v is not MISSING and bool(test(v, initial))

            return stateful
        args = tuple(operand(a) for a in e.args)
        if len(args) == 1:
            (a0,) = args

            def one(env: Any) -> bool:
                v = subject(env)
                if v is MISSING:
                    return False
                b = a0(env)
                if b is MISSING:
                    return False
                try:
                    return bool(test(v, b))
                except (TypeError, ValueError, ArithmeticError):
                    return False

            return one

        def many(env: Any) -> bool:
            v = subject(env)
            if v is MISSING:
                return False
            vals = [a(env) for a in args]
            if any(x is MISSING for x in vals):
                return False
            try:
                return bool(test(v, *vals))
            except (TypeError, ValueError, ArithmeticError):
                return False

        return many

    return build(expr)


def is_finite_number(v: Any) -> bool:
    """True for finite int/float values (not bool)."""
    return _num(v) and math.isfinite(float(v))
