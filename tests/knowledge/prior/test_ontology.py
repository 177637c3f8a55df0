"""The ontology: hierarchy queries, annotations, persistence, rebuilds and classification."""

from __future__ import annotations

import logging
import shutil
import types
from pathlib import Path

import owlready2
import pytest

from knowledge.errors import DuplicateInstance, StoreError, UnknownClass, UnknownEntity
from knowledge.prior import CAPABILITY_CLASSES, NAME_PATTERN, Ontology, PriorKnowledgeError
from knowledge.prior.naming import PDDL_RESERVED
from knowledge.prior.paths import PRIOR_STORE_NAME
from knowledge.prior.taxonomy_import import DEFAULT_TAXONOMY_CONFIG

#: The dinner scenario's objects and locations -> class, and what the class must be.
DINNER = {
    "red_cup": ("cup", ("graspable", "container", "pourable")),
    "plate_1": ("plate", ("graspable", "container")),
    "salad_bowl": ("bowl", ("graspable", "container", "pourable")),
    "juice": ("orange_juice_carton", ("graspable", "container", "pourable")),
    "milk": ("milk_carton", ("graspable", "container", "pourable")),
    "corn": ("can_of_corn", ("graspable", "container", "pourable")),
    "oil": ("cooking_oil_bottle", ("graspable", "container", "pourable")),
    "sponge": ("sponge", ("graspable",)),
    "whisk": ("whisk", ("graspable",)),
    "chair": ("chair", ("furniture",)),
    "fridge": ("electric_refrigerator", ("container", "furniture")),
    "fridge_door": ("door", ()),
    "fridge_shelf": ("fridge_interior", ("location",)),
    "dining_table": ("table", ("furniture", "location")),
    "sideboard": ("sideboard", ("furniture", "location")),
    "counter": ("counter", ("furniture", "location", "table")),
    "placesetting_1": ("placesetting", ("location",)),
    "robot": ("robot", ("agent",)),
    "human": ("human", ("agent",)),
    "left_hand": ("hand", ()),
}
CONTENTS = ("orange_juice", "milk", "corn", "cooking_oil")


@pytest.fixture
def own_ontology(memory_home: Path) -> Ontology:
    """A modifiable copy of the built ontology in a fresh directory."""
    onto = Ontology.open(memory_home)
    yield onto
    onto.close()


def test_has_at_least_2000_classes_and_every_capability(ontology: Ontology) -> None:
    names = ontology.class_names()
    assert len(names) >= 2000
    assert set(CAPABILITY_CLASSES) <= names
    assert set(CAPABILITY_CLASSES) <= ontology.capability_classes()
    assert {"sideboard", "counter", "fridge_interior"} <= ontology.capability_classes()  # the data's
    assert all(NAME_PATTERN.match(n) for n in names)
    assert not names & PDDL_RESERVED
    assert ontology.name_for_synset("object.n.01") == "physical_object"


@pytest.mark.parametrize("subtree", ["food", "beverage", "container", "furniture", "appliance", "tableware"])
def test_required_subtrees_are_imported(ontology: Ontology, subtree: str) -> None:
    assert len(ontology.descendants(subtree)) >= 10


@pytest.mark.parametrize("instance", sorted(DINNER))
def test_dinner_scenario_classes(ontology: Ontology, instance: str) -> None:
    cls, must_be = DINNER[instance]
    assert ontology.has_class(cls)
    for capability in must_be:
        assert ontology.is_a(cls, capability), f"{cls} should be a {capability}"


@pytest.mark.parametrize("content", CONTENTS)
def test_poured_contents_are_ingredients(ontology: Ontology, content: str) -> None:
    assert ontology.is_a(content, "ingredient")


def test_plates_and_chairs_are_not_pourable_or_graspable(ontology: Ontology) -> None:
    assert not ontology.is_a("plate", "pourable")
    assert not ontology.is_a("chair", "graspable")
    assert not ontology.is_a("table", "graspable")


def test_multiple_parents(ontology: Ontology) -> None:
    assert set(ontology.parents("electric_refrigerator")) == {"container", "furniture", "refrigerator"}
    assert set(ontology.parents("can_of_corn")) == {"grocery", "pourable"}
    assert sum(1 for n in ontology.class_names() if len(ontology.parents(n)) > 1) > 100
    # a cup is graspable and a container, by two different lines of ancestry
    assert ontology.is_a("cup", "graspable") and ontology.is_a("cup", "container")


def test_ancestors_nearest_first_without_duplicates(ontology: Ontology) -> None:
    for name in ("cup", "water_glass", "can_of_corn", "electric_refrigerator", "countertop"):
        anc = ontology.ancestors(name)
        parents = ontology.parents(name)
        assert set(anc[: len(parents)]) == set(parents)
        assert len(anc) == len(set(anc))
        assert name not in anc
        assert "entity" in anc
        # every ancestor's own ancestors are ancestors too (closure)
        for a in anc:
            assert set(ontology.ancestors(a)) <= set(anc)


def test_descendants_and_is_a_agree(ontology: Ontology) -> None:
    for d in ontology.descendants("container"):
        assert ontology.is_a(d, "container")
        assert "container" in ontology.ancestors(d)
    assert ontology.is_a("cup", "cup")  # reflexive
    assert not ontology.is_a("container", "cup")


def test_leaves_under(ontology: Ontology) -> None:
    assert ontology.leaves_under("cup") == ("beaker", "coffee_cup", "dixie_cup", "teacup")
    assert ontology.leaves_under("water_glass") == ("water_glass",)
    for leaf in ontology.leaves_under("beverage"):
        assert ontology.children(leaf) == ()
        assert ontology.is_a(leaf, "beverage")


def test_unknown_class_names_close_matches(ontology: Ontology) -> None:
    with pytest.raises(UnknownClass, match=r"'cupp'.*'cup'"):
        ontology.check_class("cupp")
    with pytest.raises(UnknownClass):
        ontology.ancestors("no_such_class")
    with pytest.raises(UnknownClass):
        ontology.is_a("cup", "no_such_class")
    assert not ontology.has_class("no_such_class")


def test_synsets_labels_synonyms_properties(ontology: Ontology) -> None:
    assert ontology.synset("water_glass") == "water_glass.n.02"
    assert ontology.name_for_synset("water_glass.n.02") == "water_glass"
    assert ontology.name_for_synset("plate.n.04") == "plate"
    assert ontology.name_for_synset("plate.n.02") == "plate_n2"
    assert ontology.synset("sideboard") is None
    assert ontology.labels("water_glass") == ("water glass",)
    assert ontology.labels("orange_juice_carton") == ("orange juice carton",)
    assert "fridge" in ontology.synonyms("electric_refrigerator")
    assert "fillable" in ontology.properties("cup")
    assert "openable" in ontology.properties("electric_refrigerator")
    assert "liquid" in ontology.properties("milk")
    assert "sliceable" in ontology.properties("sweet_corn")
    with pytest.raises(UnknownEntity, match="synset"):
        ontology.name_for_synset("cupp.n.01")


def test_every_synset_round_trips(ontology: Ontology) -> None:
    with_synset = [n for n in ontology.class_names() if ontology.synset(n) is not None]
    assert len(with_synset) >= 2000
    for name in with_synset:
        assert ontology.name_for_synset(ontology.synset(name) or "") == name


def test_classes_for_word(ontology: Ontology) -> None:
    assert "electric_refrigerator" in ontology.classes_for_word("fridge")
    assert ontology.classes_for_word("cups") == ("cup",)
    assert ontology.classes_for_word("Water Glass") == ("water_glass",)
    assert "orange_juice_carton" in ontology.classes_for_word("juice")
    assert ontology.classes_for_word("xyzzy") == ()


def test_index_agrees_with_owlready2(ontology: Ontology) -> None:
    """The SQL-read index must say what owlready2 itself says (guards the quadstore layout)."""
    sample = [
        *sorted(ontology.class_names())[::97],
        "cup",
        "can_of_corn",
        "electric_refrigerator",
        "graspable",
    ]
    for name in sample:
        cls = ontology.owl[name]
        assert cls is not None, name
        owl_parents = {
            p.name for p in cls.is_a if isinstance(p, owlready2.ThingClass) and p is not owlready2.Thing
        }
        assert owl_parents == set(ontology.parents(name)), name
        assert sorted(str(x) for x in cls.label) == sorted(ontology.labels(name))


def test_class_added_through_owlready2_survives_reopening(own_ontology: Ontology) -> None:
    path = own_ontology.store_path.parent
    onto = own_ontology.owl
    with onto:
        types.new_class("teapot_for_two", (onto["container"],))
    own_ontology.world.save()
    own_ontology.close()
    reopened = Ontology.open(path)
    try:
        assert reopened.has_class("teapot_for_two")
        assert reopened.parents("teapot_for_two") == ("container",)
    finally:
        reopened.close()


def test_add_class_persists_and_is_found(own_ontology: Ontology) -> None:
    own_ontology.add_class(
        "red_cup", ["cup"], labels=["red cup"], synonyms=["crimson_cup"], properties=["fillable"]
    )
    assert own_ontology.is_a("red_cup", "graspable")
    assert "red_cup" in own_ontology.leaves_under("cup")
    path = own_ontology.store_path.parent
    own_ontology.close()
    reopened = Ontology.open(path)
    try:
        assert reopened.parents("red_cup") == ("cup",)
        assert reopened.labels("red_cup") == ("red cup",)
        assert reopened.classes_for_word("crimson cup") == ("red_cup",)
        assert reopened.properties("red_cup") == frozenset({"fillable"})
    finally:
        reopened.close()


def test_add_class_rejects_bad_input_and_changes_nothing(own_ontology: Ontology) -> None:
    before = own_ontology.class_names()
    with pytest.raises(DuplicateInstance):
        own_ontology.add_class("cup", ["container"])
    with pytest.raises(UnknownClass):
        own_ontology.add_class("blue_mug", ["cupp"])
    with pytest.raises(PriorKnowledgeError):
        own_ontology.add_class("Blue Mug", ["cup"])
    with pytest.raises(PriorKnowledgeError):
        own_ontology.add_class("blue_mug", [])
    assert own_ontology.class_names() == before
    own_ontology.reload()
    assert own_ontology.class_names() == before


def test_open_builds_when_absent_and_loads_when_present(tmp_path: Path) -> None:
    home = tmp_path / "home"
    first = Ontology.open(home)  # absent: built
    first.add_class("marker_class", ["entity"])
    first.close()
    second = Ontology.open(home)  # present and current: loaded, not rebuilt
    try:
        assert second.has_class("marker_class")
        assert len(second.class_names()) >= 2000
    finally:
        second.close()
    assert not list(home.glob("*.tmp"))
    second.close()  # closing twice is harmless
    assert second.is_a("cup", "graspable")  # lookups outlive the store connection


def test_stale_store_is_rebuilt(tmp_path: Path, memory_home: Path) -> None:
    config = tmp_path / "taxonomy.yaml"
    config.write_text(DEFAULT_TAXONOMY_CONFIG.read_text(encoding="utf-8") + "\n# changed\n", encoding="utf-8")
    onto = Ontology.open(memory_home)
    onto.add_class("marker_class", ["entity"])
    onto.close()
    rebuilt = Ontology.open(memory_home, config_path=config)
    try:
        assert not rebuilt.has_class("marker_class")
        assert rebuilt.has_class("cup")
    finally:
        rebuilt.close()


def test_damaged_store_raises_store_error(tmp_path: Path) -> None:
    (tmp_path / PRIOR_STORE_NAME).write_bytes(b"this is not an sqlite database" * 100)
    with pytest.raises(StoreError, match=PRIOR_STORE_NAME):
        Ontology.open(tmp_path)


def test_classify_without_java_warns_once_and_keeps_hierarchy(
    own_ontology: Ontology, tmp_path: Path, caplog: pytest.LogCaptureFixture
) -> None:
    missing = tmp_path / "no-jre" / "java"
    before = {n: own_ontology.parents(n) for n in ("cup", "can_of_corn", "table")}
    with caplog.at_level(logging.WARNING, logger="knowledge.prior.ontology"):
        assert own_ontology.classify(java=missing) is False
        assert own_ontology.classify(java=missing) is False
    warnings = [r for r in caplog.records if "Java not found" in r.getMessage()]
    assert len(warnings) == 1
    assert str(missing) in warnings[0].getMessage()
    assert {n: own_ontology.parents(n) for n in before} == before


@pytest.mark.slow
@pytest.mark.skipif(shutil.which(str(owlready2.JAVA_EXE)) is None, reason="needs Java for HermiT")
def test_classify_with_java_adopts_inferred_superclasses(own_ontology: Ontology) -> None:
    onto = own_ontology.owl
    with onto:
        defined = types.new_class("graspable_container", (owlready2.Thing,))
        defined.equivalent_to = [onto["graspable"] & onto["container"]]
    own_ontology.world.save()
    own_ontology.reload()
    assert "graspable_container" not in own_ontology.ancestors("cup")
    assert own_ontology.classify() is True
    assert "graspable_container" in own_ontology.ancestors("cup")
    assert "graspable_container" not in own_ontology.ancestors("chair")
