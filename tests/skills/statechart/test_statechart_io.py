"""Loading charts: the four stages and the load-time checks, each error pointing at its source."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from skills.statechart.errors import (
    ChartLoadError,
    ConditionError,
    InvalidTransition,
    ParameterMappingError,
    StatechartError,
    UnknownState,
    UnknownType,
)
from skills.statechart.io import format_path, load_chart, load_chart_text, load_profiles
from skills.statechart.model import MappingSource, MappingTarget, SubstateKind

GOOD = """\
chart: Fetch
observers:
  hand: {pose: pose, force: vector3}
states:
  - name: Fetch
    inputs:
      object: entity
      speed: {type: float, default: 0.5}
    outputs:
      found: {type: entity, optional: true}
    substates:
      - {name: Find, state: Search}
      - name: Grab
        state: Grab
        conditions: [{event: touched, when: "magnitude(hand.force) > 5"}]
        timers: [{event: timeout, after: 2.5}]
      - {name: Done, kind: end}
      - {name: Failed, kind: end}
    initial:
      target: Find
      mappings: [{from: parent.input.object, to: what}]
    transitions:
      - source: Find
        event: found
        target: Grab
        guard: "output.count > 0"
        mappings:
          - {from: output.pose, to: target, via: position_of}
          - {value: 2, to: attempts}
      - {source: Grab, event: touched, target: Done,
         mappings: [{from: parent.input.object, to: parent.output.found}]}
      - {source: Grab, event: timeout, target: Failed}
  - name: Search
    inputs: {what: entity}
    outputs: {pose: {type: pose, optional: true}, count: {type: int, optional: true}}
  - name: Grab
    inputs: {target: vector3, attempts: {type: int, default: 1}}
"""


def with_line(text: str, old: str, new: str) -> str:
    assert old in text, old
    return text.replace(old, new, 1)


def test_a_good_chart_builds_the_model_it_describes() -> None:
    chart = load_chart_text(GOOD, "fetch.yaml", validate=False)
    fetch = chart.root_state
    assert [s.name for s in fetch.substates] == ["Find", "Grab", "Done", "Failed"]
    assert fetch.substate("Done").kind is SubstateKind.END
    t = fetch.transitions[0]
    assert (t.source, t.event, t.target) == ("Find", "found", "Grab")
    assert t.mappings[0].source is MappingSource.OUTPUT and t.mappings[0].via == "position_of"
    assert t.mappings[1].source is MappingSource.VALUE and t.mappings[1].value == 2
    assert fetch.transitions[1].mappings[0].target is MappingTarget.PARENT_OUTPUT
    assert fetch.substate("Grab").timers[0].after == 2.5
    assert fetch.origin == "fetch.yaml:5 at states[0]"


def test_the_pose_to_vector_mapping_without_converter_is_a_type_mismatch_naming_chart_state_parameter() -> (
    None
):
    bad = with_line(
        GOOD, "{from: output.pose, to: target, via: position_of}", "{from: output.pose, to: target}"
    )
    with pytest.raises(ParameterMappingError) as info:
        load_chart_text(bad, "fetch.yaml")
    msg = str(info.value)
    assert "chart 'Fetch'" in msg and "state 'Grab'" in msg and "parameter 'target'" in msg
    assert "pose cannot be mapped into vector3" in msg
    assert "fetch.yaml:23 at states[0].transitions[0]" in msg
    assert info.value.parameter == "target"


def test_a_required_input_without_mapping_or_default_is_rejected_before_running() -> None:
    bad = with_line(GOOD, "mappings: [{from: parent.input.object, to: what}]", "mappings: []")
    with pytest.raises(ParameterMappingError, match=r"state 'Search', parameter 'what'.*no mapping"):
        load_chart_text(bad, "fetch.yaml")


def test_a_constant_of_the_wrong_type_is_rejected() -> None:
    bad = with_line(GOOD, "{value: 2, to: attempts}", "{value: two, to: attempts}")
    with pytest.raises(ParameterMappingError, match=r"'attempts'.*not a int"):
        load_chart_text(bad, "fetch.yaml")


def test_inter_level_transitions_are_rejected_at_load_time() -> None:
    bad = with_line(
        GOOD,
        "{source: Grab, event: timeout, target: Failed}",
        "{source: Grab, event: timeout, target: Search/Failed}",
    )
    with pytest.raises(InvalidTransition) as info:
        load_chart_text(bad, "fetch.yaml")
    assert "inter-level" in str(info.value)
    assert "states[0].transitions[2]" in str(info.value)


def test_a_transition_to_a_state_of_another_parent_is_inter_level_too() -> None:
    text = """\
chart: P
states:
  - name: P
    substates: [{name: A, state: Q}, {name: B, state: Q}]
    initial: A
    transitions: [{source: A, event: e, target: Inner}]
  - name: Q
    substates: [{name: Inner, kind: end}]
    initial: Inner
"""
    with pytest.raises(InvalidTransition, match=r"'Inner'.*not one of its substates \['A', 'B'\]"):
        load_chart_text(text, "p.yaml")


def test_schema_errors_name_the_path_and_line() -> None:
    bad = with_line(
        GOOD,
        "      - {source: Grab, event: timeout, target: Failed}",
        "      - {source: Grab, event: timeout, target: 7}",
    )
    with pytest.raises(ChartLoadError) as info:
        load_chart_text(bad, "fetch.yaml")
    assert info.value.path == "states[0].transitions[2].target"
    assert info.value.line == 32
    assert str(info.value).startswith("fetch.yaml:32 at states[0].transitions[2].target")


def test_unknown_keys_are_schema_errors_that_list_the_allowed_keys() -> None:
    bad = with_line(GOOD, "  - name: Search\n", "  - name: Search\n    input: {}\n")
    with pytest.raises(ChartLoadError, match=r"states\[1\].*allowed keys:.*inputs"):
        load_chart_text(bad, "fetch.yaml")


def test_yaml_syntax_errors_name_the_line() -> None:
    with pytest.raises(ChartLoadError) as info:
        load_chart_text("chart: X\nstates:\n  - name: [X\n", "broken.yaml")
    assert info.value.line is not None and info.value.line >= 3
    assert "broken.yaml" in str(info.value)


def test_duplicate_keys_are_rejected() -> None:
    with pytest.raises(ChartLoadError, match="'chart' appears twice"):
        load_chart_text("chart: X\nchart: Y\nstates: []\n", "dup.yaml")


def test_unknown_types_states_and_condition_fields_list_the_valid_names() -> None:
    with pytest.raises(UnknownType, match="did you mean 'float'"):
        load_chart_text(with_line(GOOD, "{type: float, default: 0.5}", "{type: flaot, default: 0.5}"))
    with pytest.raises(UnknownState, match="did you mean 'Search'"):
        load_chart_text(with_line(GOOD, "{name: Find, state: Search}", "{name: Find, state: Serch}"))
    with pytest.raises(ConditionError, match=r"no field 'forse'.*fields: force, pose"):
        load_chart_text(with_line(GOOD, "magnitude(hand.force)", "magnitude(hand.forse)"))
    with pytest.raises(ConditionError, match="needs a field of type vector3"):
        load_chart_text(with_line(GOOD, "magnitude(hand.force)", "magnitude(hand.pose)"))
    with pytest.raises(ChartLoadError, match=r"conditions\[0\]\.when.*column"):
        load_chart_text(with_line(GOOD, "magnitude(hand.force) > 5", "magnitude(hand.force) >"))


def test_guards_are_checked_against_the_source_outputs() -> None:
    with pytest.raises(ConditionError, match="no output parameter 'cnt'"):
        load_chart_text(with_line(GOOD, "output.count > 0", "output.cnt > 0"))


def test_substates_need_exactly_one_initial_state() -> None:
    text = "chart: X\nstates:\n  - name: X\n    substates: [{name: A, kind: end}]\n"
    with pytest.raises(InvalidTransition, match="no initial substate"):
        load_chart_text(text)


def test_a_state_containing_itself_is_rejected() -> None:
    text = "chart: X\nstates:\n  - name: X\n    substates: [{name: A, state: X}]\n    initial: A\n"
    with pytest.raises(InvalidTransition, match="contains itself"):
        load_chart_text(text)


def test_json_files_load_like_yaml(tmp_path: Path) -> None:
    import yaml

    data = yaml.safe_load(GOOD)
    path = tmp_path / "fetch.json"
    path.write_text(json.dumps(data, indent=2), encoding="utf-8")
    chart = load_chart(path)
    assert chart.name == "Fetch" and len(chart.root_state.transitions) == 3


def test_includes_bring_templates_from_other_files(tmp_path: Path) -> None:
    (tmp_path / "lib.yaml").write_text("chart: Leaf\nstates:\n  - name: Leaf\n    inputs: {n: int}\n")
    (tmp_path / "main.yaml").write_text(
        "chart: Main\ninclude: [lib.yaml]\nstates:\n  - name: Main\n    substates: [{name: L, state: Leaf}]\n"
        "    initial: {target: L, mappings: [{value: 3, to: n}]}\n"
    )
    chart = load_chart(tmp_path / "main.yaml")
    assert set(chart.states) == {"Main", "Leaf"}
    with pytest.raises(ChartLoadError, match="does not exist"):
        (tmp_path / "bad.yaml").write_text("chart: B\ninclude: [nope.yaml]\nstates: [{name: B}]\n")
        load_chart(tmp_path / "bad.yaml")


def test_missing_file_is_a_load_error(tmp_path: Path) -> None:
    with pytest.raises(ChartLoadError, match="cannot read"):
        load_chart(tmp_path / "none.yaml")


def test_profiles_section_loads_as_a_tree(tmp_path: Path) -> None:
    path = tmp_path / "p.yaml"
    path.write_text(
        "chart: X\nprofiles:\n  - {name: root, defaults: {S: {v: 1}}}\n"
        "  - {name: sim, parent: root}\nstates: [{name: X}]\n"
    )
    tree = load_profiles(path)
    assert tree.root == "root" and tree.resolve("sim", "S", "v") == (True, 1)
    path.write_text("chart: X\nprofiles:\n  - {name: root, defualts: {}}\nstates: [{name: X}]\n")
    with pytest.raises(ChartLoadError, match=r"profiles\[0\]"):
        load_profiles(path)


def test_format_path_writes_indices_in_brackets() -> None:
    assert format_path(("states", 2, "transitions", 0, "target")) == "states[2].transitions[0].target"
    assert format_path(()) == ""


def test_every_error_is_a_statechart_error() -> None:
    for exc in (ChartLoadError, InvalidTransition, ParameterMappingError, UnknownState, ConditionError):
        assert issubclass(exc, StatechartError)
