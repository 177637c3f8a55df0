"""Object models: the shipped file, ancestor fallback, grasps, meshes and bad files."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
import trimesh
import yaml

from knowledge.errors import KnowledgeError, UnknownClass, UnknownEntity
from knowledge.prior import (
    DEFAULT_OBJECT_MODELS,
    NavNode,
    ObjectModelError,
    ObjectModelLibrary,
    Ontology,
    PriorKnowledge,
    load_object_models,
)

DINNER_HANDLED = (
    "cup",
    "plate",
    "bowl",
    "orange_juice_carton",
    "milk_carton",
    "can_of_corn",
    "cooking_oil_bottle",
    "sponge",
    "whisk",
    "chair",
)
#: handled classes the robot's hands have no grasp for (a flat 26 cm plate)
NO_GRASP = ("plate",)


@pytest.fixture(scope="module")
def library(ontology: Ontology) -> ObjectModelLibrary:
    return ObjectModelLibrary.load(DEFAULT_OBJECT_MODELS, ontology.ancestors, ontology.check_class)


def _write(tmp_path: Path, data: object) -> Path:
    path = tmp_path / "models.yaml"
    path.write_text(yaml.safe_dump(data), encoding="utf-8")
    return path


def _cup(**changes: object) -> dict[str, object]:
    model: dict[str, object] = {
        "shape": {"kind": "cylinder", "size": [0.04, 0.05]},
        "mass": 0.25,
        "grasps": [
            {
                "hand": "right",
                "approach": [1, 0, 0],
                "pregrasp_offset": 0.1,
                "opening": 0.1,
                "grasp_point": [0, 0, 0],
            }
        ],
    }
    model.update(changes)
    return {"models": {"cup": model}}


@pytest.mark.parametrize("cls", DINNER_HANDLED)
def test_every_dinner_object_has_a_full_model(library: ObjectModelLibrary, cls: str) -> None:
    model = library.get(cls)
    assert model.class_name == cls
    assert model.mass > 0
    assert all(e > 0 for e in model.size)
    assert {g.hand for g in model.grasps} == (set() if cls in NO_GRASP else {"left", "right"})
    for g in model.grasps:
        assert math.isclose(math.hypot(*g.approach), 1.0)
        assert g.opening > 0 and g.pregrasp_offset > 0
    assert math.isclose(math.hypot(*model.place_orientation), 1.0)
    assert model.motion_model == "static"


def test_sizes_follow_the_shape(library: ObjectModelLibrary) -> None:
    assert library.get("cup").size == pytest.approx((0.08, 0.08, 0.10))
    assert library.get("milk_carton").size == pytest.approx((0.07, 0.07, 0.20))
    # a cup fits into the hand that grasps it
    cup = library.get("cup")
    assert all(g.opening > cup.size[0] for g in cup.grasps if g.approach[2] == 0)


def test_fallback_to_the_nearest_modelled_ancestor(library: ObjectModelLibrary, ontology: Ontology) -> None:
    assert "cup" in ontology.ancestors("coffee_cup")
    model = library.get("coffee_cup")
    assert model.class_name == "coffee_cup"
    assert model.shape == library.get("cup").shape
    assert library.model_class("coffee_cup") == "cup"
    assert library.has("teacup")
    assert "coffee_cup" not in library.handleable_classes()


def test_no_model_is_unknown_entity(library: ObjectModelLibrary) -> None:
    with pytest.raises(UnknownEntity, match="object model"):
        library.get("electric_refrigerator")
    with pytest.raises(UnknownEntity, match="object model"):
        library.get("no_such_class")
    assert not library.has("electric_refrigerator")
    assert library.grasp("electric_refrigerator", "left") is None


def test_grasp_per_hand(library: ObjectModelLibrary) -> None:
    left = library.grasp("bowl", "left")
    right = library.grasp("bowl", "right_hand")
    assert left is not None and right is not None
    assert left.grasp_point[1] > 0 > right.grasp_point[1]
    assert right.pregrasp_point() == pytest.approx((0.0, -0.11, 0.05 + 0.08))
    with pytest.raises(KnowledgeError, match="middle"):
        library.grasp("bowl", "middle")


def test_a_plate_has_a_model_but_no_grasp(library: ObjectModelLibrary) -> None:
    """The simulator builds the plate from its model; no hand has a grasp for it."""
    plate = library.get("plate")
    assert plate.size == pytest.approx((0.26, 0.26, 0.024))
    assert plate.grasps == ()
    assert library.grasp("plate", "left") is None and library.grasp("plate", "right_hand") is None


def test_shipped_mesh_loads_with_trimesh_and_matches_its_size(library: ObjectModelLibrary) -> None:
    mug = library.get("mug")
    assert mug.shape.kind == "mesh" and mug.shape.mesh is not None
    mesh = trimesh.load(mug.shape.mesh, force="mesh")
    assert len(mesh.faces) > 0
    assert tuple(mesh.extents) == pytest.approx(mug.size, abs=1e-4)


def test_mesh_size_is_read_from_the_file_when_not_given(tmp_path: Path) -> None:
    trimesh.creation.box(extents=(0.1, 0.2, 0.3)).export(tmp_path / "box.stl")
    path = _write(tmp_path, _cup(shape={"kind": "mesh", "mesh": "box.stl"}))
    model = load_object_models(path)["cup"]
    assert model.size == pytest.approx((0.1, 0.2, 0.3))


def test_prior_knowledge_bundle(prior_store: Path) -> None:
    prior = PriorKnowledge.load(prior_store)
    try:
        assert prior.object_models.get("coffee_cup").shape == prior.object_models.get("cup").shape
        assert prior.navigation.nodes() == ()
        with pytest.raises(UnknownClass):
            prior.navigation.add_node(NavNode("kitchen", 0, 0, 0, "landmark", "kitchn"))
    finally:
        prior.ontology.close()


@pytest.mark.parametrize(
    ("data", "field"),
    [
        (_cup(mass=-1), "models.cup.mass"),
        (_cup(mass="heavy"), "models.cup.mass"),
        (_cup(shape={"kind": "cone", "size": [1]}), "models.cup.shape.kind"),
        (_cup(shape={"kind": "box", "size": [0.1, 0.1]}), "models.cup.shape.size"),
        (_cup(shape={"kind": "box", "size": [0.1, 0.1, float("nan")]}), "models.cup.shape.size[2]"),
        (_cup(shape={"kind": "mesh", "mesh": "missing.obj"}), "models.cup.shape.mesh"),
        (_cup(colour="red"), "models.cup.colour"),
        (_cup(place_orientation=[1, 1, 0, 0]), "models.cup.place_orientation"),
        (_cup(motion_model="flying"), "models.cup.motion_model"),
        (_cup(grasps=[{"hand": "right"}]), "models.cup.grasps[0].approach"),
        (
            _cup(
                grasps=[
                    {
                        "hand": "third",
                        "approach": [1, 0, 0],
                        "pregrasp_offset": 0.1,
                        "opening": 0.1,
                        "grasp_point": [0, 0, 0],
                    }
                ]
            ),
            "models.cup.grasps[0].hand",
        ),
        (
            _cup(
                grasps=[
                    {
                        "hand": "left",
                        "approach": [2, 0, 0],
                        "pregrasp_offset": 0.1,
                        "opening": 0.1,
                        "grasp_point": [0, 0, 0],
                    }
                ]
            ),
            "models.cup.grasps[0].approach",
        ),
        (
            _cup(
                grasps=[
                    {
                        "hand": "left",
                        "approach": [1, 0, 0],
                        "pregrasp_offset": 0.1,
                        "opening": 2.0,
                        "grasp_point": [0, 0, 0],
                    }
                ]
            ),
            "models.cup.grasps[0].opening",
        ),
        ({"models": {}}, "models"),
        ({"modles": {}}, "(top).modles"),
        ([1, 2], "(top)"),
    ],
)
def test_bad_files_name_file_and_field(tmp_path: Path, data: object, field: str) -> None:
    path = _write(tmp_path, data)
    with pytest.raises(ObjectModelError) as info:
        load_object_models(path)
    assert info.value.field == field
    assert str(path) in str(info.value)


def test_unknown_class_in_file_is_rejected(tmp_path: Path, ontology: Ontology) -> None:
    path = _write(tmp_path, {"models": {"cupp": _cup()["models"]["cup"]}})  # type: ignore[index]
    with pytest.raises(ObjectModelError, match=r"models\.cupp.*did you mean 'cup'"):
        load_object_models(path, ontology.check_class)


def test_unreadable_yaml(tmp_path: Path) -> None:
    path = tmp_path / "models.yaml"
    path.write_text("models: [unclosed", encoding="utf-8")
    with pytest.raises(ObjectModelError, match="not valid YAML"):
        load_object_models(path)
    with pytest.raises(ObjectModelError, match="cannot read"):
        load_object_models(tmp_path / "absent.yaml")


def test_a_class_listed_twice_is_an_error(tmp_path: Path) -> None:
    text = DEFAULT_OBJECT_MODELS.read_text(encoding="utf-8")
    model = text[text.index("  cup:") : text.index("  mug:")]
    path = tmp_path / "models.yaml"
    path.write_text(text + model, encoding="utf-8")
    with pytest.raises(ObjectModelError, match=r"duplicate key 'cup' \(line \d+"):
        load_object_models(path)


def test_every_side_grasp_opens_wider_than_the_object_is_thin() -> None:
    """A hand pre-shaped to a grasp's ``opening`` must fit around the object: the whisk's
    4 cm opening (it is 6 cm thick) made the pre-shaped hand take it off-centre."""
    library = ObjectModelLibrary.load()
    for cls in library.handleable_classes():
        model = library.get(cls)
        w, x, y, z = model.place_orientation
        rot = [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        ]
        horizontal = [sum(abs(r[i]) * model.size[i] for i in range(3)) for r in rot]
        for grasp in model.grasps:
            if abs(grasp.approach[2]) < 0.5:  # from the side: the fingers close horizontally
                assert grasp.opening > min(horizontal), (cls, grasp.opening, horizontal)


def test_a_container_model_says_what_its_contents_weigh(tmp_path: Path) -> None:
    path = _write(tmp_path, _cup(contents={"empty_mass": 0.2, "portion_mass": 0.005}))
    model = load_object_models(path)["cup"]
    assert model.contents is not None
    assert (model.contents.empty_mass, model.contents.portion_mass) == (0.2, 0.005)
    assert load_object_models(_write(tmp_path, _cup()))["cup"].contents is None


@pytest.mark.parametrize(
    ("contents", "field"),
    [
        ({"empty_mass": 0.3, "portion_mass": 0.005}, "empty_mass"),  # heavier than the full cup
        ({"empty_mass": 0.2, "portion_mass": 0.2}, "portion_mass"),  # more than all the contents
        ({"empty_mass": 0.2}, "portion_mass"),
        ({"empty_mass": -0.1, "portion_mass": 0.005}, "empty_mass"),
        ({"empty_mass": 0.2, "portion_mass": 0.005, "colour": "red"}, "colour"),
    ],
)
def test_a_bad_contents_model_names_its_field(
    tmp_path: Path, contents: dict[str, object], field: str
) -> None:
    with pytest.raises(ObjectModelError, match=f"contents.{field}"):
        load_object_models(_write(tmp_path, _cup(contents=contents)))
