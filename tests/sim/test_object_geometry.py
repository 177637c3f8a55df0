"""The simulator builds objects from its own geometry file, never from the robot's models."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

from knowledge.scenario import load_scenario, shipped_scenarios
from sim.errors import SceneError
from sim.objects import default_geometry, geometry_for, load_geometry

ROOT = Path(__file__).resolve().parents[2]


def test_every_shipped_scenario_object_has_a_geometry() -> None:
    table = default_geometry()
    for name in shipped_scenarios():
        for obj in load_scenario(name).world.objects:
            assert obj.class_name in table, (name, obj.name, obj.class_name)


def test_an_instance_painted_in_a_palette_colour_keeps_its_class_shape() -> None:
    cup, red = geometry_for("cup", "cup"), geometry_for("red_cup", "cup")
    assert cup is not None and red is not None
    assert (red.kind, red.dims, red.mass) == (cup.kind, cup.dims, cup.mass) and red.rgba != cup.rgba
    assert geometry_for("x", "flying_teapot") is None


def test_the_simulator_reads_no_prior_knowledge_of_objects() -> None:
    for module in ("sim/objects.py", "sim/scene.py", "sim/session.py"):
        tree = ast.parse((ROOT / module).read_text(encoding="utf-8"))
        imported = {n.module for n in ast.walk(tree) if isinstance(n, ast.ImportFrom) and n.module}
        assert "knowledge.prior.object_models" not in imported, module
        assert "object_models" not in {n.attr for n in ast.walk(tree) if isinstance(n, ast.Attribute)}, module
    # the robot interface builds the world from the scenario alone (the robot's models stay the robot's)
    tree = ast.parse((ROOT / "sim/robot_interface.py").read_text(encoding="utf-8"))
    calls = [
        n for n in ast.walk(tree) if isinstance(n, ast.Call) and getattr(n.func, "id", None) == "build_world"
    ]
    assert calls and all(len(c.args) == 1 and not c.keywords for c in calls)


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ("cup: {}\n", "classes"),
        ("classes:\n  cup: {kind: cone, dims: [1, 1], mass: 1}\n", "classes.cup.kind"),
        ("classes:\n  cup: {kind: box, dims: [1, 1], mass: 1}\n", "classes.cup.dims"),
        ("classes:\n  cup: {kind: box, dims: [1, 1, 1], mass: 0}\n", "classes.cup.mass"),
        ("classes:\n  cup: {kind: box, dims: [1, 1, 1], mass: 1, rgba: [1, 0]}\n", "classes.cup.rgba"),
        ("classes: [\n", "object_geometry.yaml"),
    ],
)
def test_a_bad_geometry_file_names_the_class_and_field(text: str, words: str) -> None:
    with pytest.raises(SceneError, match=words.replace(".", r"\.")):
        load_geometry(text)
