"""The goal language: round trips (hypothesis), positions of syntax errors, named errors, goal files."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from domains.errors import (
    ArityError,
    GoalFileError,
    GoalSyntaxError,
    NoInstance,
    TypeMismatch,
    UnknownConstant,
    UnknownPredicate,
    UnknownType,
)
from domains.generate import build_model
from domains.goal import (
    And,
    AtLeast,
    Atom,
    Const,
    Equals,
    Exists,
    Forall,
    Imply,
    Not,
    Or,
    TypedVar,
    Var,
    load_goal_file,
    lower_counts,
    parse_effects,
    parse_formula,
    to_text,
)

NAMES = st.sampled_from(["red_cup", "plate_1", "sideboard", "left_hand", "x-y", "a1"])
PREDS = st.sampled_from(["objectAt", "inHand", "open", "p"])
TYPES = st.sampled_from(["cup", "plate", "object", "location"])


def formulas(bound: tuple[str, ...] = ()) -> st.SearchStrategy[Any]:
    terms = NAMES.map(Const) if not bound else st.one_of(NAMES.map(Const), st.sampled_from(bound).map(Var))
    atom = st.builds(lambda p, a: Atom(p, tuple(a)), PREDS, st.lists(terms, max_size=3))
    eq = st.builds(Equals, terms, terms)

    def extend(inner: st.SearchStrategy[Any]) -> st.SearchStrategy[Any]:
        return st.one_of(
            st.builds(Not, inner),
            st.lists(inner, max_size=2).map(lambda xs: And(tuple(xs))),
            st.lists(inner, max_size=2).map(lambda xs: Or(tuple(xs))),
            st.builds(Imply, inner, inner),
        )

    base = st.one_of(atom, eq)
    return st.recursive(base, extend, max_leaves=5)


@st.composite
def quantified(draw: Any) -> Any:
    n = draw(st.integers(1, 2))
    names = tuple(f"v{i}" for i in range(n))
    vs = tuple(TypedVar(v, draw(TYPES)) for v in names)
    body = draw(formulas(names))
    kind = draw(st.sampled_from([Exists, Forall, "count"]))
    if kind == "count":
        return AtLeast(draw(st.integers(1, 4)), vs[0], draw(formulas(names[:1])))
    return kind(vs, body)


@settings(max_examples=100, deadline=None)
@given(st.one_of(formulas(), quantified()))
def test_text_of_a_formula_parses_back_to_an_equal_tree(formula: Any) -> None:
    assert parse_formula(to_text(formula)) == formula


@settings(max_examples=60, deadline=None)
@given(quantified())
def test_counting_form_lowers_to_exists_with_pairwise_inequality(formula: Any) -> None:
    lowered = lower_counts(formula)
    if isinstance(formula, AtLeast):
        assert isinstance(lowered, Exists)
        assert len(lowered.vars) == formula.count
        names = {v.name for v in lowered.vars}
        inequalities = [
            a
            for a in lowered.body.args
            if isinstance(a, Not)
            and isinstance(a.arg, Equals)
            and isinstance(a.arg.left, Var)
            and isinstance(a.arg.right, Var)
            and a.arg.left.name != a.arg.right.name
            and {a.arg.left.name, a.arg.right.name} <= names
        ]
        assert len(inequalities) == formula.count * (formula.count - 1) // 2


@pytest.mark.parametrize(
    ("text", "line", "column", "words"),
    [
        ("(objectAt red_cup", 1, 1, "never closed"),
        ("(and\n  (objectAt red_cup sideboard))\n)", 3, 1, "unexpected ')'"),
        ("(and (objectAt ?x sideboard))", 1, 16, "not bound"),
        ("(exists (?c - ) (objectAt ?c sideboard))", 1, 13, "followed by a type"),
        ("(at-least two (?p - plate) (objectAt ?p dining_table))", 1, 11, "positive whole number"),
        ("(not (a) (b))", 1, 1, "takes 1"),
        ("()", 1, 1, "empty"),
        ("(objectAt red_cup sideboard) (open fridge_door)", 1, 30, "more than one"),
        ("(and\n    (objectAt red$cup sideboard))", 2, 15, "bad constant"),
    ],
)
def test_syntax_errors_name_line_and_column(text: str, line: int, column: int, words: str) -> None:
    with pytest.raises(GoalSyntaxError) as info:
        parse_formula(text)
    assert (info.value.line, info.value.column) == (line, column)
    assert words in str(info.value)
    assert f"{line}:{column}" in str(info.value)


def test_effects_flatten_when_and_forall() -> None:
    effects = parse_effects(
        "(and (inHand ?o ?h) (not (handEmpty ?h)) (when (open ?d) (forall (?x - cup) (objectAt ?x ?l))))",
        parameters={"o": "graspable", "h": "hand", "d": "door", "l": "location"},
    )
    assert [(e.atom.predicate, e.positive) for e in effects] == [
        ("inHand", True),
        ("handEmpty", False),
        ("objectAt", True),
    ]
    assert effects[2].vars == (TypedVar("x", "cup"),)
    assert effects[2].condition == Atom("open", (Var("d"),))


@pytest.mark.parametrize(
    ("goal", "error", "words"),
    [
        ("(objAt salad_bowl sideboard)", UnknownPredicate, "did you mean 'objectAt'"),
        ("(objectAt salad_bowl sidebord)", UnknownConstant, "did you mean 'sideboard'"),
        ("(objectAt salad_bowl)", ArityError, "takes 2"),
        ("(objectAt dining_table salad_bowl)", TypeMismatch, "must be a graspable"),
        ("(exists (?c - cupp) (objectAt ?c sideboard))", UnknownType, "cupp"),
        ("(inHand corn left_hand)", NoInstance, "no instance of corn in memory"),
    ],
)
def test_bad_goals_raise_their_named_error(dinner_inputs: Any, goal: str, error: type, words: str) -> None:
    with pytest.raises(error) as info:
        build_model(dinner_inputs, goal)
    assert words in str(info.value)


def test_no_instance_lists_every_missing_class(dinner_inputs: Any) -> None:
    with pytest.raises(NoInstance) as info:
        build_model(dinner_inputs, "(and (contains salad_bowl corn) (contains salad_bowl oil))")
    assert info.value.names == ("corn", "oil")


def test_error_positions_point_at_the_bad_symbol(dinner_inputs: Any) -> None:
    with pytest.raises(UnknownConstant) as info:
        build_model(dinner_inputs, "(and\n  (objectAt salad_bowl sidebord))")
    assert str(info.value).startswith("2:24:")


def test_goal_files_pddl_expression_problem_and_yaml(tmp_path: Path) -> None:
    expr = tmp_path / "g.pddl"
    expr.write_text("; bowl\n(objectAt salad_bowl sideboard)\n")
    problem = tmp_path / "p.pddl"
    problem.write_text("(define (problem x) (:domain kitchen)\n  (:goal (and (open fridge_door))))\n")
    yml = tmp_path / "g.yaml"
    yml.write_text("goal: (inHand juice human_hand)\naffordances:\n  juice: [drink]\n")
    assert load_goal_file(expr).goal == Atom("objectAt", (Const("salad_bowl"), Const("sideboard")))
    assert load_goal_file(problem).goal == And((Atom("open", (Const("fridge_door"),)),))
    spec = load_goal_file(yml)
    assert spec.affordances == {"juice": ("drink",)}
    assert spec.goal == Atom("inHand", (Const("juice"), Const("human_hand")))


@pytest.mark.parametrize(
    ("name", "text", "error", "words"),
    [
        ("g.txt", "(open fridge_door)", GoalFileError, "unknown suffix"),
        ("g.yaml", "goal: [1, 2]", GoalFileError, "'goal' must be"),
        ("g.yaml", "goal: (open x)\ncolour: red\n", GoalFileError, "unknown key"),
        ("g.yaml", "goal: (open x\n", GoalSyntaxError, "never closed"),
        ("g.yaml", "goal: {: x\n", GoalFileError, "not valid YAML"),
        ("g.pddl", "(define (problem x) (:domain d))", GoalSyntaxError, "no (:goal"),
    ],
)
def test_bad_goal_files_name_the_file(tmp_path: Path, name: str, text: str, error: type, words: str) -> None:
    path = tmp_path / name
    path.write_text(text)
    with pytest.raises(error) as info:
        load_goal_file(path)
    assert words in str(info.value)
    assert str(path) in str(info.value)


def test_yaml_goal_syntax_error_points_at_file_line(tmp_path: Path) -> None:
    path = tmp_path / "g.yaml"
    path.write_text("affordances: {}\ngoal: |\n  (and\n    (objectAt juice)\n")
    with pytest.raises(GoalSyntaxError) as info:
        load_goal_file(path)
    assert info.value.line == 3


@settings(max_examples=60, deadline=None)
@given(
    depth=st.integers(min_value=1, max_value=3000),
    wrapper=st.sampled_from(["not", "and", "or"]),
    junk=st.text(alphabet="()?- \n;abcx19²é\x00", max_size=40),
)
def test_any_nesting_is_parsed_or_refused_with_a_position(depth: int, wrapper: str, junk: str) -> None:
    """However deep or damaged, a goal parses or raises GoalSyntaxError naming where: never
    Python's recursion limit (500 levels of (not ...) once overflowed it)."""
    from domains.goal.parser import MAX_DEPTH, parse_formula

    text = f"({wrapper} " * depth + "(objectAt cup counter)" + ")" * depth + junk
    try:
        parse_formula(text)
    except GoalSyntaxError as exc:
        assert exc.line >= 1 and exc.column >= 1
        if depth + 1 > MAX_DEPTH:
            assert "nested deeper" in str(exc) or "unexpected" in str(exc) or "never closed" in str(exc)
    else:
        assert depth + 1 <= MAX_DEPTH


def test_conjuncts_flatten_nested_ands_in_order() -> None:
    from domains.goal.ast import conjuncts

    goal = parse_formula("(and (a x) (and (b y) (and (c z))) (or (d w) (e v)))")
    assert [to_text(part) for part in conjuncts(goal)] == ["(a x)", "(b y)", "(c z)", "(or (d w) (e v))"]
    single = parse_formula("(not (a x))")
    assert conjuncts(single) == [single]
