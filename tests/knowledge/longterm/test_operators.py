"""The operator library: specs and their invariants, the YAML loader, the kitchen file, the store."""

from __future__ import annotations

import contextlib
import math
from collections.abc import Iterator
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from pddl.parser.domain import DomainParser

from knowledge.errors import InternalError, UnknownEntity, WrongType
from knowledge.longterm import (
    EffectSpec,
    LongTermMemory,
    OperatorError,
    OperatorFileError,
    OperatorSpec,
    Parameter,
    load_operator_file,
    load_operator_text,
)
from knowledge.longterm.pddl_text import parse_sexpr

KITCHEN = Path(__file__).parents[3] / "knowledge" / "data" / "kitchen_operators.yaml"
VOCABULARY = {
    "robotAt",
    "objectAt",
    "inHand",
    "handEmpty",
    "graspable",
    "open",
    "behind",
    "contains",
    "mixed",
    "cleaned",
    "hasHand",
    # static facts of where the robot stands and reaches, whom it meets, what a tool affords
    "isLandmark",
    "reachableFrom",
    "outOfReach",
    "humanAt",
    "requested",
    "mixingTool",
    "particleRemover",
}
CONNECTIVES = {"and", "or", "not", "imply", "forall", "exists"}

MINIMAL = """\
version: 1
operators:
  - name: grasp
    statechart: GraspObject
    parameters: "?h - hand ?o - graspable"
    precondition: "(handEmpty ?h)"
    effects:
      - {literal: "(inHand ?o ?h)", observable: true}
      - {literal: "(not (handEmpty ?h))"}
"""


def _spec(**changes: object) -> OperatorSpec:
    fields: dict[str, object] = {
        "name": "grasp",
        "parameters": (Parameter("?h", "hand"), Parameter("?o", "graspable")),
        "precondition": "(handEmpty ?h)",
        "effects": (EffectSpec("(inHand ?o ?h)"), EffectSpec("(not (handEmpty ?h))")),
        "statechart": "GraspObject",
    }
    fields.update(changes)
    return OperatorSpec(**fields)  # type: ignore[arg-type]


# --- the kitchen operator file -----------------------------------------------------------


def test_kitchen_file_has_the_nine_operators_with_their_statecharts() -> None:
    ops = {op.name: op for op in load_operator_file(KITCHEN)}
    assert {name: op.statechart for name, op in ops.items()} == {
        "move": "MovePlatformToLandmark",
        "grasp": "GraspObject",
        "place": "PlaceObject",
        "open": "OpenDoor",
        "close": "CloseDoor",
        "pour": "Pour",
        "stir": "Stir",
        "handover": "HandOver",
        "wipe": "Wipe",
    }
    assert [p.type for p in ops["move"].parameters] == ["robot", "location", "location"]
    assert [(p.name, p.type) for p in ops["pour"].parameters][2:5] == [
        ("?src", "pourable"),
        ("?dst", "receptacle"),
        ("?x", "ingredient"),
    ]
    assert "(contains ?src ?x)" in ops["pour"].precondition
    assert [e.expression for e in ops["pour"].effects] == ["(contains ?dst ?x)", "(not (mixed ?dst))"]
    assert ops["handover"].effects[0].expression == "(inHand ?o ?hh)"
    assert "forall (?d - door)" in ops["grasp"].precondition


def test_kitchen_operators_map_their_parameters_onto_chart_inputs() -> None:
    ops = {op.name: op for op in load_operator_file(KITCHEN)}
    assert ops["grasp"].input_map == {"?h": "hand", "?o": "object", "?l": "location"}
    assert ops["move"].input_map == {"?to": "target"}  # the robot and the start are not passed
    binding = {"?r": "robot", "?h": "left_hand", "?src": "milk", "?dst": "bowl", "?x": "milk_i", "?l": "c"}
    assert ops["pour"].chart_inputs(binding) == {
        "hand": "left_hand",
        "source": "milk",
        "target": "bowl",
        "ingredient": "milk_i",
    }
    assert all(op.inputs for op in ops.values())


def test_only_mixed_and_cleaned_are_unobservable() -> None:
    for op in load_operator_file(KITCHEN):
        for effect in op.effects:
            assert effect.observable == (effect.predicate not in {"mixed", "cleaned"}), (op.name, effect)
    ops = {op.name: op for op in load_operator_file(KITCHEN)}
    assert [e.expression for e in ops["stir"].unobservable_effects()] == ["(mixed ?c)"]
    assert [e.expression for e in ops["wipe"].unobservable_effects()] == ["(cleaned ?l)"]


def _heads(expr: object) -> set[str]:
    if isinstance(expr, str) or not expr:
        return set()
    assert isinstance(expr, list)
    out = {expr[0]} if isinstance(expr[0], str) else set()
    if expr[0] in ("forall", "exists"):
        return out | _heads(expr[2])
    for item in expr[1:]:
        out |= _heads(item)
    return out


def test_kitchen_file_uses_only_the_architecture_vocabulary_plus_hasHand() -> None:
    used: set[str] = set()
    for op in load_operator_file(KITCHEN):
        used |= _heads(parse_sexpr(op.precondition))
        for e in op.effects:
            used |= _heads(parse_sexpr(e.expression))
    assert used - CONNECTIVES <= VOCABULARY
    assert "hasHand" in used


def test_kitchen_operators_form_a_domain_that_a_real_pddl_parser_accepts() -> None:
    ops = load_operator_file(KITCHEN)
    actions = "\n".join(
        f"(:action {op.name} :parameters ({' '.join(f'{p.name} - {p.type}' for p in op.parameters)})"
        f" :precondition {op.precondition} :effect (and {' '.join(e.expression for e in op.effects)}))"
        for op in ops
    )
    domain = f"""(define (domain kitchen)
      (:requirements :typing :negative-preconditions :universal-preconditions
                     :existential-preconditions :disjunctive-preconditions)
      (:types agent hand location graspable door ingredient - object robot human - agent
              container - graspable pourable receptacle - container)
      (:predicates (robotAt ?r - robot ?l - location) (objectAt ?o - graspable ?l - location)
        (inHand ?o - graspable ?h - hand) (handEmpty ?h - hand) (graspable ?o - graspable ?h - hand)
        (open ?d - door) (behind ?l - location ?d - door) (contains ?c - container ?x - ingredient)
        (mixed ?c - container) (cleaned ?l - location) (hasHand ?a - agent ?h - hand))
      {actions})"""
    parsed = DomainParser()(domain)
    assert sorted(a.name for a in parsed.actions) == sorted(op.name for op in ops)


# --- specs and their invariants ------------------------------------------------------------


def test_valid_spec_and_its_derived_values() -> None:
    spec = _spec(trials=4, successes=3, cost=2)
    assert spec.cost == 2.0 and isinstance(spec.cost, float)
    assert spec.success_rate == pytest.approx(4 / 6)
    assert _spec().success_rate == 0.5
    assert [e.positive for e in spec.effects] == [True, False]


def test_quantified_variables_are_in_scope_only_inside_their_body() -> None:
    _spec(precondition="(forall (?d - door) (open ?d))")
    with pytest.raises(OperatorError, match=r"\?d"):
        _spec(precondition="(and (forall (?d - door) (open ?d)) (open ?d))")


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"name": "grasp object"}, "not a PDDL name"),
        ({"name": ""}, "not a PDDL name"),
        ({"parameters": (Parameter("?h", "hand"), Parameter("?h", "graspable"))}, "more than once"),
        ({"precondition": "(handEmpty ?x)"}, r"undeclared variable \?x"),
        ({"precondition": "(and (handEmpty ?h)"}, "unclosed"),
        ({"precondition": "(handEmpty ?h))"}, "unexpected '\\)'"),
        ({"precondition": ")(handEmpty ?h)"}, "unbalanced"),
        ({"precondition": "handEmpty"}, "atom"),
        ({"effects": ()}, "at least one effect"),
        ({"effects": (EffectSpec("(inHand ?o ?hand)"),)}, r"undeclared variable \?hand"),
        ({"statechart": "Grasp Object"}, "statechart"),
        ({"trials": -1}, "non-negative"),
        ({"trials": 2, "successes": 3}, "exceed"),
        ({"trials": 1.5}, "non-negative integer"),
        ({"cost": 0}, "positive"),
        ({"cost": math.nan}, "finite"),
        ({"cost": True}, "finite number"),
    ],
)
def test_invalid_specs_are_rejected(changes: dict[str, object], message: str) -> None:
    with pytest.raises(OperatorError, match=message):
        _spec(**changes)


@pytest.mark.parametrize(
    ("expression", "message"),
    [
        ("(and (inHand ?o ?h) (open ?d))", "one literal"),
        ("(?o inHand)", "predicate name"),
        ("inHand", "literal"),
        ("(not (inHand ?o ?h) (open ?d))", "exactly one"),
        ("(inHand (hand ?h))", "nested"),
        ("()", "literal"),
        ("(inHand ?o ?h", "unclosed"),
    ],
)
def test_effects_must_be_literals(expression: str, message: str) -> None:
    with pytest.raises(OperatorError, match=message):
        EffectSpec(expression)


@pytest.mark.parametrize(("name", "type_"), [("h", "hand"), ("?1", "hand"), ("?h", "left hand"), ("?h", "")])
def test_invalid_parameters_are_rejected(name: str, type_: str) -> None:
    with pytest.raises(OperatorError):
        Parameter(name, type_)


# --- the store ----------------------------------------------------------------------------


@pytest.fixture
def memory(tmp_path: Path) -> Iterator[LongTermMemory]:
    with LongTermMemory(tmp_path / "longterm.sqlite3") as m:
        m.put_operators(load_operator_file(KITCHEN))
        yield m


def test_operators_round_trip_through_the_store(memory: LongTermMemory) -> None:
    assert memory.operators() == tuple(sorted(load_operator_file(KITCHEN), key=lambda o: o.name))
    assert memory.operator("stir").effects == (EffectSpec("(mixed ?c)", observable=False),)


def test_unknown_operator_names_close_matches(memory: LongTermMemory) -> None:
    with pytest.raises(UnknownEntity, match="did you mean 'grasp'"):
        memory.operator("grasb")
    with pytest.raises(UnknownEntity, match="'handover'"):
        memory.record_trial("hand_over", True)
    assert all(op.trials == 0 for op in memory.operators())


def test_record_trial_counts_trials_and_successes(memory: LongTermMemory) -> None:
    for success in (True, False, True, True):
        memory.record_trial("open", success)
    spec = memory.operator("open")
    assert (spec.trials, spec.successes) == (4, 3)
    assert memory.operator("close").trials == 0


def test_reloading_the_operator_file_keeps_learned_counts(memory: LongTermMemory) -> None:
    memory.record_trial("grasp", True)
    changed = _spec(name="grasp", cost=3.0)
    memory.put_operator(changed)
    stored = memory.operator("grasp")
    assert (stored.cost, stored.trials, stored.successes, len(stored.parameters)) == (3.0, 1, 1, 2)
    memory.put_operator(_spec(name="grasp", trials=9, successes=2), keep_statistics=False)
    stored = memory.operator("grasp")
    assert (stored.trials, stored.successes) == (9, 2)


def test_input_mapping_survives_a_reopen(tmp_path: Path) -> None:
    path = tmp_path / "longterm.sqlite3"
    spec = _spec(name="fetch", inputs=(("?o", "thing"), ("?h", "gripper")))
    with LongTermMemory(path) as m:
        m.put_operator(spec)
    with LongTermMemory(path) as m:
        stored = m.operator("fetch")
    assert stored.inputs == (("?o", "thing"), ("?h", "gripper"))  # file order kept
    assert stored == spec


def test_put_operator_needs_a_spec(memory: LongTermMemory) -> None:
    """A bug of the caller: an InternalError (status 1), still a TypeError for code catching that."""
    with pytest.raises(WrongType, match="needs an OperatorSpec, got dict") as caught:
        memory.put_operator({"name": "grasp"})  # type: ignore[arg-type]
    assert isinstance(caught.value, InternalError) and isinstance(caught.value, TypeError)


# --- the loader -------------------------------------------------------------------------------


def test_minimal_file_loads_with_default_observable_and_cost() -> None:
    (spec,) = load_operator_text(MINIMAL)
    assert spec == _spec()
    assert [e.observable for e in spec.effects] == [True, True]


def _error(text: str, source: str = "ops.yaml") -> OperatorFileError:
    with pytest.raises(OperatorFileError) as info:
        load_operator_text(text, source)
    return info.value


def test_inputs_load_in_file_order_and_default_to_none() -> None:
    text = MINIMAL.replace(
        "    statechart: GraspObject\n",
        '    statechart: GraspObject\n    inputs: {"?o": object, "?h": hand}\n',
    )
    (spec,) = load_operator_text(text)
    assert spec.inputs == (("?o", "object"), ("?h", "hand"))
    assert load_operator_text(MINIMAL)[0].inputs == ()


@pytest.mark.parametrize(
    ("inputs", "field", "fragments"),
    [
        # a parameter the operator does not declare
        ('{"?o": object, "?x": extra}', "operators[0].inputs.?x", ("?x", "does not declare", "?h, ?o")),
        # unquoted in a flow mapping, ?h reads as the key h
        ("{?h: hand}", "operators[0].inputs.h", ("not a parameter variable", "quote it")),
        ('{"?h": "2hand"}', "operators[0].inputs.?h", ("chart input", "letters, digits")),
        ('{"?h": hand, "?o": hand}', "operators[0].inputs.?o", ("?h and ?o", "'hand'")),
    ],
)
def test_bad_inputs_name_the_operator_and_the_field(
    inputs: str, field: str, fragments: tuple[str, ...]
) -> None:
    text = MINIMAL.replace(
        "    statechart: GraspObject\n", f"    statechart: GraspObject\n    inputs: {inputs}\n"
    )
    err = _error(text)
    assert err.field == field and err.line == 5, str(err)
    assert "operator 'grasp'" in str(err)
    for fragment in fragments:
        assert fragment in str(err)


def test_inputs_must_be_a_mapping_of_names() -> None:
    for bad in ("[hand, object]", '{"?h": 3}'):
        text = MINIMAL.replace(
            "    statechart: GraspObject\n", f"    statechart: GraspObject\n    inputs: {bad}\n"
        )
        assert (_error(text).field or "").startswith("operators[0].inputs")


@pytest.mark.parametrize(
    ("inputs", "message"),
    [
        ((("?x", "thing"),), "does not declare"),
        ((("?o", "thing"), ("?o", "other")), "more than once"),
        ((("?o", "thing"), ("?h", "thing")), "both map onto chart input 'thing'"),
        ((("?o", "a b"),), "chart input"),
        (("?o",), "inputs must map parameters"),
    ],
)
def test_spec_inputs_are_checked(inputs: object, message: str) -> None:
    with pytest.raises(OperatorError, match=message):
        _spec(inputs=inputs)
    assert _spec(inputs={"?o": "thing"}).inputs == (("?o", "thing"),)


def test_yaml_syntax_error_names_file_and_line() -> None:
    err = _error(MINIMAL.replace("statechart: GraspObject", "statechart: [GraspObject"))
    assert err.source == "ops.yaml" and err.line is not None and err.line >= 4
    assert str(err).startswith(f"ops.yaml:{err.line}")


def test_schema_error_names_field_path_and_line() -> None:
    err = _error(MINIMAL.replace("observable: true", "observable: sometimes"))
    assert err.field == "operators[0].effects[0].observable"
    assert err.line == 8
    assert "ops.yaml:8 at operators[0].effects[0].observable" in str(err)


def test_missing_field_names_the_operator() -> None:
    err = _error(MINIMAL.replace("    statechart: GraspObject\n", ""))
    assert err.field == "operators[0]" and "statechart" in str(err) and err.line == 3


def test_unknown_field_is_rejected() -> None:
    err = _error(
        MINIMAL.replace("    statechart: GraspObject\n", "    statechart: GraspObject\n    colour: red\n")
    )
    assert "colour" in str(err)


def test_undeclared_variable_names_the_precondition_field() -> None:
    err = _error(MINIMAL.replace('precondition: "(handEmpty ?h)"', 'precondition: "(handEmpty ?hand)"'))
    assert err.field == "operators[0].precondition" and err.line == 6 and "?hand" in str(err)


def test_bad_effect_literal_names_its_field() -> None:
    err = _error(MINIMAL.replace('"(inHand ?o ?h)"', '"(inHand ?o ?h"'))
    assert err.field == "operators[0].effects[0].literal" and err.line == 8


def test_untyped_parameter_is_rejected() -> None:
    err = _error(MINIMAL.replace('"?h - hand ?o - graspable"', '"?h - hand ?o"'))
    assert err.field == "operators[0].parameters" and "?o" in str(err)


def test_duplicate_operator_is_rejected() -> None:
    twice = MINIMAL + MINIMAL.split("operators:\n", 1)[1]
    err = _error(twice)
    assert err.field == "operators[1].name" and "twice" in str(err)


@pytest.mark.parametrize(
    ("text", "fragment"),
    [
        ("", "(top level)"),
        ("- a\n- b\n", "(top level)"),
        ("operators: 3\n", "operators"),
        ("version: 2\noperators: []\n", "version"),
    ],
)
def test_wrong_top_level_shapes_are_schema_errors(text: str, fragment: str) -> None:
    assert fragment in str(_error(text))


def test_unreadable_files_are_reported(tmp_path: Path) -> None:
    with pytest.raises(OperatorFileError, match=r"missing\.yaml.*cannot read"):
        load_operator_file(tmp_path / "missing.yaml")
    latin = tmp_path / "latin.yaml"
    latin.write_bytes("operators: []\n# caf\xe9\n".encode("latin-1"))
    with pytest.raises(OperatorFileError, match=r"latin\.yaml.*UTF-8"):
        load_operator_file(latin)


def test_impossible_yaml_date_is_an_operator_file_error() -> None:
    assert "cannot be read" in str(_error("operators: []\nwhen: 2001-13-45\n"))


KITCHEN_TEXT = KITCHEN.read_text(encoding="utf-8")
YAML_CHARS = st.sampled_from(
    [*"(){}[]:-?#&*!|>'\"%@` \n\t,?~=", "- ", ": ", "\n  ", "  - ", "!!python/object "]
)


@st.composite
def mangled(draw: st.DrawFn) -> str:
    text = KITCHEN_TEXT
    for _ in range(draw(st.integers(min_value=1, max_value=4))):
        i = draw(st.integers(min_value=0, max_value=len(text)))
        j = draw(st.integers(min_value=i, max_value=min(len(text), i + 40)))
        action = draw(st.sampled_from(["delete", "insert", "replace", "duplicate"]))
        noise = "".join(draw(st.lists(YAML_CHARS, min_size=1, max_size=6)))
        if action == "delete":
            text = text[:i] + text[j:]
        elif action == "insert":
            text = text[:i] + noise + text[i:]
        elif action == "replace":
            text = text[:i] + noise + text[j:]
        else:
            text = text[:j] + text[i:j] + text[j:]
    return text


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(text=mangled())
def test_mangled_kitchen_file_gives_operators_or_an_operator_file_error(text: str) -> None:
    try:
        specs = load_operator_text(text, "mangled.yaml")
    except OperatorFileError as exc:
        assert str(exc).startswith("mangled.yaml")
    else:
        assert all(isinstance(s, OperatorSpec) for s in specs)


@settings(max_examples=100, deadline=None)
@given(text=st.text(max_size=200))
def test_arbitrary_text_gives_operators_or_an_operator_file_error(text: str) -> None:
    with contextlib.suppress(OperatorFileError):  # any other exception fails the test
        load_operator_text(text, "random.yaml")
