"""The goal rewrite itself: renaming constants and quantifier types, and mapping back."""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from domains.goal.ast import (
    And,
    AtLeast,
    Atom,
    Const,
    Exists,
    Formula,
    Not,
    TypedVar,
    Var,
    constants,
    to_text,
)
from domains.goal.parser import parse_formula
from executive.replacement.rewrite import SymbolMap, goal_symbols, rename_symbols

NAMES = st.sampled_from(["corn", "soda", "juice", "salad_bowl", "human_hand", "table", "glass"])
ATOMS = st.builds(
    lambda p, args: Atom(p, tuple(Const(a) for a in args)),
    st.sampled_from(["contains", "inHand", "objectAt"]),
    st.lists(NAMES, min_size=1, max_size=3),
)
FORMULAS: st.SearchStrategy[Formula] = st.recursive(
    ATOMS,
    lambda inner: st.one_of(
        st.builds(Not, inner),
        st.builds(lambda xs: And(tuple(xs)), st.lists(inner, min_size=1, max_size=3)),
    ),
    max_leaves=8,
)


@given(FORMULAS, st.dictionaries(NAMES, st.sampled_from(["x1", "x2", "x3"]), max_size=3))
def test_rename_replaces_exactly_the_mapped_constants(formula: Formula, mapping: dict[str, str]) -> None:
    renamed = rename_symbols(formula, mapping, {})
    expected = {mapping.get(c, c) for c in constants(formula)}
    assert constants(renamed) == expected
    assert parse_formula(to_text(renamed)) == renamed


@given(FORMULAS, st.permutations(["a1", "a2", "a3", "a4", "a5", "a6", "a7"]))
def test_an_injective_rename_is_undone_by_its_back_map(formula: Formula, fresh: list[str]) -> None:
    words = sorted(constants(formula))
    forward = dict(zip(words, fresh, strict=False))
    back = SymbolMap({v: k for k, v in forward.items()})
    assert rename_symbols(rename_symbols(formula, forward, {}), dict(back), {}) == formula
    assert all(back(forward[w]) == w for w in words)


def test_symbols_lists_constants_in_order_and_the_counts_types_need() -> None:
    goal = parse_formula(
        "(and (contains salad_bowl corn) (at-least 2 (?x - glass) (objectAt ?x table))"
        " (exists (?y - glass) (inHand ?y human_hand)))"
    )
    consts, types = goal_symbols(goal)
    assert consts == ["salad_bowl", "corn", "table", "human_hand"]
    assert dict(types) == {"glass": 2}
    renamed = rename_symbols(goal, {}, {"glass": "cup"})
    assert isinstance(renamed, And)
    inner = renamed.args[1]
    assert isinstance(inner, AtLeast) and inner.var == TypedVar("x", "cup")
    exists = renamed.args[2]
    assert isinstance(exists, Exists) and exists.vars[0].type == "cup"
    assert Var("x") in inner.body.args  # type: ignore[union-attr]
