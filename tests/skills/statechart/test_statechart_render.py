"""Rendering every shipped chart, the chart catalogue, and the ``statechart`` CLI verb."""

from __future__ import annotations

import argparse
import re
import shutil
from pathlib import Path

import pytest

from executive.commands import statechart as statechart_command
from skills.charts import CHART_FILES, CHARTS_DIR, default_registry
from skills.statechart.errors import UnknownName
from skills.statechart.interpreter import Interpreter
from skills.statechart.model import SubstateKind
from skills.statechart.render import render, to_dot, to_mermaid, to_svg

NAMES = sorted(CHART_FILES)


def run_cli(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(prog="taskexec")
    sub = parser.add_subparsers(dest="command")
    statechart_command.register(sub)
    args = parser.parse_args(argv)
    return int(args.handler(args))


def test_every_yaml_file_in_the_charts_folder_is_catalogued_under_its_chart_name() -> None:
    files = {p.name for p in CHARTS_DIR.glob("*.yaml")}
    assert files <= set(CHART_FILES.values())
    assert all((CHARTS_DIR / f).is_file() for f in CHART_FILES.values())
    reg = default_registry()
    for name in NAMES:
        assert reg.load(name).name == name


@pytest.mark.parametrize("name", NAMES)
def test_dot_declares_every_node_it_connects_and_every_substate(name: str) -> None:
    chart = default_registry().load(name)
    dot = to_dot(chart)
    assert dot.count("{") == dot.count("}")
    declared = set(re.findall(r"^\s*(n_\w+) \[", dot, re.M))
    edges = re.findall(r"^\s*(n_\w+) -> (n_\w+)", dot, re.M)
    has_substates = any(state.substates for state in chart.states.values())
    assert edges or not has_substates  # a catalogue of leaf states (CommonStates) has no transitions
    for a, b in edges:
        assert a in declared and b in declared
    for path, sub, _ in chart.walk():
        nid = "n_" + "".join(c if c.isalnum() else "_" for c in path)
        assert nid in declared, path
        if sub.kind is SubstateKind.END:
            assert re.search(rf"{nid} \[shape=doublecircle", dot)


@pytest.mark.parametrize("name", NAMES)
def test_mermaid_has_every_transition(name: str) -> None:
    chart = default_registry().load(name)
    text = to_mermaid(chart)
    assert text.startswith("stateDiagram-v2")
    n_transitions = sum(len(s.transitions) for s in (chart.states[t] for t in chart.reachable()))
    assert len(re.findall(r" --> \w+ : ", text)) >= n_transitions - 0


def test_active_states_are_highlighted() -> None:
    chart = default_registry().load("BringObjectSkeleton")
    it = Interpreter(chart).start({"object": "cup", "destination": "table"})
    dot = to_dot(chart, it.configuration)
    assert re.search(
        r"n_BringObject_MoveToObject \[label=\"MoveToObject : MoveTo\", style=\"rounded,filled\"", dot
    )
    assert "class BringObject_MoveToObject active" in to_mermaid(chart, it.configuration)


def test_svg_comes_from_dot_when_installed_else_dot_text(monkeypatch: pytest.MonkeyPatch) -> None:
    chart = default_registry().load("DemoLoop")
    text, is_svg = to_svg(chart)
    assert is_svg == (shutil.which("dot") is not None)
    if is_svg:
        assert "<svg" in text and "DemoLoop" in text
    else:
        assert text == to_dot(chart)
    monkeypatch.setattr(shutil, "which", lambda _name: None)
    assert to_svg(chart) == (to_dot(chart), False)
    with pytest.raises(UnknownName, match="render format"):
        render(chart, "png")


def test_cli_lists_every_chart(capsys: pytest.CaptureFixture[str]) -> None:
    assert run_cli(["statechart", "list"]) == 0
    out = capsys.readouterr().out
    assert [line.split("\t")[0] for line in out.splitlines()] == NAMES


@pytest.mark.parametrize("fmt", ["dot", "mermaid", "svg"])
@pytest.mark.parametrize("name", NAMES)
def test_cli_renders_every_chart_in_every_format(name: str, fmt: str, tmp_path: Path) -> None:
    """SVG needs Graphviz's dot (Debian package graphviz): without it the verb writes nothing
    and exits 1 (DOT text in a .svg file was a broken picture)."""
    out = tmp_path / f"{name}.{fmt}"
    drawn = fmt != "svg" or shutil.which("dot") is not None
    assert run_cli(["statechart", "render", name, "--format", fmt, "--out", str(out)]) == (0 if drawn else 1)
    if not drawn:
        assert not out.exists()
        return
    text = out.read_text()
    expected = {"mermaid": "stateDiagram-v2", "dot": "digraph", "svg": "<svg"}[fmt]
    assert expected in text and (fmt != "mermaid" or text.startswith(expected))


def test_cli_render_of_an_unknown_chart_names_the_known_ones() -> None:
    with pytest.raises(UnknownName, match="BringObjectSkeleton"):
        run_cli(["statechart", "render", "BringObjekt"])
