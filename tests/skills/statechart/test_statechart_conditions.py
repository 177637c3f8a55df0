"""Condition literals: parsing into the typed AST, checks, and observers that fire once."""

from __future__ import annotations

import threading

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from skills.statechart.builder import ChartBuilder, param
from skills.statechart.conditions import (
    MISSING,
    And,
    CheckRegistry,
    Const,
    FieldRef,
    Literal,
    Not,
    Or,
    ParamRef,
    compile_condition,
    parse_condition,
    to_text,
)
from skills.statechart.errors import ConditionError
from skills.statechart.interpreter import Interpreter
from skills.statechart.listeners import ConditionFired, Recorder
from skills.statechart.observers import Observer

CHECKS = CheckRegistry.default()


def evaluate(text: str, data: dict[str, dict[str, object]], params: dict[str, object] | None = None) -> bool:
    def getter(f: FieldRef):  # type: ignore[no-untyped-def]
        return lambda env: env.get(f.scope, {}).get(f.key, MISSING)

    return compile_condition(parse_condition(text), getter, CHECKS, params or {}, initial_env=data)(data)


def test_literal_syntax_parses_into_the_typed_ast() -> None:
    expr = parse_condition(
        "distance(hand.pose, $target) < 0.01 or not (ft.force in [1, 2.5] and ft.on == true)"
    )
    assert expr == Or(
        (
            Literal("distance_less", FieldRef("hand", "pose"), (ParamRef("target"), Const(0.01))),
            Not(
                And(
                    (
                        Literal("in_range", FieldRef("ft", "force"), (Const(1), Const(2.5))),
                        Literal("equals", FieldRef("ft", "on"), (Const(True),)),
                    )
                )
            ),
        )
    )


@pytest.mark.parametrize(
    ("text", "data", "expected"),
    [
        ("s.x < 3", {"s": {"x": 2}}, True),
        ("s.x < 3", {"s": {"x": 3}}, False),
        ("s.x >= 3", {"s": {"x": 3}}, True),
        ("s.x in [1, 2]", {"s": {"x": 1.5}}, True),
        ("s.x in [1, 2]", {"s": {"x": 2.5}}, False),
        ("s.name == 'cup'", {"s": {"name": "cup"}}, True),
        ("s.name != 'cup'", {"s": {"name": "cup"}}, False),
        ("magnitude(s.f) > 5", {"s": {"f": [3.0, 4.0, 0.1]}}, True),
        ("magnitude(s.f) > 5", {"s": {"f": [3.0, 4.0, 0.0]}}, False),
        ("distance(s.a, s.b) < 0.1", {"s": {"a": [0, 0, 0], "b": [0.05, 0, 0]}}, True),
        ("distance(s.a, [1, 0, 0]) > 0.5", {"s": {"a": [0, 0, 0]}}, True),
        ("s.x < 3 and s.y > 1", {"s": {"x": 1, "y": 1}}, False),
        ("s.x < 3 or s.y > 1", {"s": {"x": 1, "y": 1}}, True),
        ("not s.x < 3", {"s": {"x": 1}}, False),
        ("s.missing < 3", {"s": {}}, False),
        ("s.x < t.y", {"s": {"x": 1}, "t": {"y": 2}}, True),
    ],
)
def test_checks_evaluate_as_documented(text: str, data: dict[str, dict[str, object]], expected: bool) -> None:
    assert evaluate(text, data) is expected


def test_pose_distance_reads_positions_of_poses() -> None:
    pose = {"position": [1.0, 0.0, 0.0], "orientation": [1.0, 0.0, 0.0, 0.0]}
    assert evaluate("distance(h.p, $goal) < 0.011", {"h": {"p": pose}}, {"goal": [1.0, 0.0, 0.01]})


@pytest.mark.parametrize(
    ("text", "fragment"),
    [
        ("s.x <", "end"),
        ("s.x < 3 s.y", "after a complete"),
        ("x < 3", "scope.field"),
        ("s.x ~ 3", "unexpected"),
        ("distance(s.x) < 1", "expected ','"),
        ("", "non-empty"),
    ],
)
def test_bad_conditions_name_the_problem(text: str, fragment: str) -> None:
    with pytest.raises(ConditionError, match=fragment):
        parse_condition(text)


_field = st.builds(
    FieldRef, st.sampled_from(["hand", "ft", "event"]), st.sampled_from(["x", "pose", "force"])
)
_num = st.one_of(st.integers(-1000, 1000), st.floats(-1e3, 1e3, allow_nan=False).map(lambda v: round(v, 3)))
_literal = st.one_of(
    st.builds(
        lambda f, op, v: Literal(op, f, (Const(v),)),
        _field,
        st.sampled_from(["less", "greater", "less_equal", "greater_equal", "equals"]),
        _num,
    ),
    st.builds(lambda f, lo, hi: Literal("in_range", f, (Const(lo), Const(hi))), _field, _num, _num),
    st.builds(lambda f: Literal("changed", f, ()), _field),
    st.builds(lambda f, g, d: Literal("distance_less", f, (g, Const(d))), _field, _field, _num),
    st.builds(lambda f, d: Literal("magnitude_greater", f, (Const(d),)), _field, _num),
)
_expr = st.recursive(
    _literal,
    lambda inner: st.one_of(
        st.builds(lambda xs: And(tuple(xs)), st.lists(inner, min_size=2, max_size=3)),
        st.builds(lambda xs: Or(tuple(xs)), st.lists(inner, min_size=2, max_size=3)),
        st.builds(Not, inner),
    ),
    max_leaves=8,
)


def _normal(e):  # type: ignore[no-untyped-def]
    """Flatten nested and/or the way the parser does, and ints written as floats."""
    if isinstance(e, (And, Or)):
        items = []
        for i in e.items:
            n = _normal(i)
            if type(n) is type(e):
                items.extend(n.items)
            else:
                items.append(n)
        return type(e)(tuple(items))
    if isinstance(e, Not):
        return Not(_normal(e.item))
    return e


@settings(max_examples=150, deadline=None, derandomize=True)
@given(_expr)
def test_printing_and_parsing_round_trip(expr) -> None:  # type: ignore[no-untyped-def]
    text = to_text(expr)
    assert _normal(parse_condition(text)) == _normal(expr)


def test_observer_conditions_fire_once_in_the_updating_thread() -> None:
    b = ChartBuilder("C")
    r = b.state("C", inputs=[param("target", "vector3")])
    r.substate("Reach", "R", conditions=[("reached", "distance(hand.pos, $goal) < 0.02")]).end("Done")
    r.initial("Reach", [])
    r.transition("Reach", "reached", "Done")
    b.state("R", inputs=[param("goal", "vector3", default=(1.0, 0.0, 0.0))])
    b.observer("hand", {"pos": "vector3"})
    hand = Observer("hand", {"pos": "vector3"})
    it = Interpreter(b.build(), observers=[hand])
    rec = Recorder()
    it.attach(rec)
    it.start({"target": [0.0, 0.0, 0.0]})
    assert hand.installed() == 1
    hand.update(pos=[0.5, 0.0, 0.0])
    assert not it.finished
    fired_in: list[str] = []
    t = threading.Thread(
        target=lambda: (hand.update(pos=[0.99, 0.0, 0.0]), fired_in.append("x")), name="sensor"
    )
    t.start()
    t.join()
    assert it.outcome == "Done"
    assert len(rec.of(ConditionFired)) == 1
    assert hand.installed() == 0  # fired once, then removed
    hand.update(pos=[1.0, 0.0, 0.0])
    assert len(rec.of(ConditionFired)) == 1


def test_conditions_are_removed_when_their_state_is_left() -> None:
    b = ChartBuilder("C")
    r = b.state("C")
    r.substate("Watch", "W", conditions=[("hot", "t.temp > 50")]).substate("Idle", "W").initial("Watch")
    r.transition("Watch", "leave", "Idle").transition("Idle", "hot", "Watch")
    b.state("W")
    b.observer("t", {"temp": "float"})
    t = Observer("t", {"temp": "float"})
    it = Interpreter(b.build(), observers=[t]).start()
    it.send("leave")
    assert t.installed() == 0
    t.update(temp=80.0)
    assert it.configuration[-1] == "C/Idle"


def test_changed_compares_with_the_value_at_installation() -> None:
    b = ChartBuilder("C")
    r = b.state("C")
    r.substate("Watch", "W", conditions=[("moved", "door.angle changed")]).end("Moved").initial("Watch")
    r.transition("Watch", "moved", "Moved")
    b.state("W")
    b.observer("door", {"angle": "float"})
    door = Observer("door", {"angle": "float"})
    door.update(angle=0.0)
    it = Interpreter(b.build(), observers=[door]).start()
    door.update(angle=0.0)
    assert not it.finished
    door.update(angle=0.3)
    assert it.outcome == "Moved"


def test_observer_rejects_unknown_fields_and_wrong_types() -> None:
    o = Observer("ft", {"force": "vector3"})
    with pytest.raises(Exception, match="forse"):
        o.update(forse=[0, 0, 0])
    with pytest.raises(Exception, match="vector3"):
        o.update(force="high")


def test_sensor_updates_racing_with_state_changes_never_raise_in_the_sensor_thread() -> None:
    b = ChartBuilder("C")
    r = b.state("C")
    r.substate("Watch", "W", conditions=[("hot", "t.temp > 1000")]).substate("Idle", "W").initial("Watch")
    r.transition("Watch", "toggle", "Idle").transition("Idle", "toggle", "Watch")
    b.state("W")
    b.observer("t", {"temp": "float"})
    t = Observer("t", {"temp": "float"})
    it = Interpreter(b.build(), observers=[t]).start()
    errors: list[BaseException] = []
    stop = threading.Event()

    def sensor() -> None:
        try:
            v = 0.0
            while not stop.is_set():
                v += 1.0
                t.update(temp=v % 500)
        except BaseException as exc:
            errors.append(exc)

    th = threading.Thread(target=sensor)
    th.start()
    for _ in range(400):
        it.send("toggle")
    stop.set()
    th.join()
    assert not errors
    assert t.installed() == (1 if it.configuration[-1] == "C/Watch" else 0)
