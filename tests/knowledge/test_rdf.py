"""RDF export and import of the whole memory, and SPARQL over it.

Uses the real working memory (knowledge.working) and the real SQLite long-term memory; the
prior part is a list of (name, parents, labels), as the ontology would give it.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
import pytest

from knowledge.errors import KnowledgeError, UnknownClass
from knowledge.geometry import Pose, yaw_quaternion
from knowledge.longterm import Experiment, LongTermMemory, load_operator_file
from knowledge.rdf import (
    MemoryContents,
    RdfError,
    contents_from_parts,
    export_turtle,
    graph_from_memory,
    import_turtle,
    load_turtle,
    prior_classes_of,
    query,
)
from knowledge.working import MotionModel, WorkingMemory

KITCHEN = Path(__file__).parents[2] / "knowledge" / "data" / "kitchen_operators.yaml"

PRIOR = [
    ("object", [], []),
    ("graspable", ["object"], ["graspable object"]),
    ("container", ["object"], []),
    ("cup", ["container", "graspable"], ["cup", "drinking vessel"]),
    ("water_glass", ["cup"], ["water glass"]),
    ("plate", ["graspable"], ["plate"]),
    ("table", ["object"], ["table"]),
]


class Ontology:
    """The part of the Ontology API that RDF export uses."""

    def __init__(self, rows: list[tuple[str, list[str], list[str]]]) -> None:
        self.rows = {name: (parents, labels) for name, parents, labels in rows}

    def class_names(self) -> frozenset[str]:
        return frozenset(self.rows)

    def parents(self, name: str) -> tuple[str, ...]:
        return tuple(self.rows[name][0])

    def labels(self, name: str) -> tuple[str, ...]:
        return tuple(self.rows[name][1])

    def check_class(self, name: str) -> str:
        if name not in self.rows:
            raise UnknownClass(name, self.rows)
        return name


@dataclass
class Prior:
    ontology: Ontology


@dataclass
class Memory:
    prior: Prior
    working: WorkingMemory
    longterm: LongTermMemory


def _new_memory(path: Path, classes: list[tuple[str, list[str], list[str]]] = PRIOR) -> Memory:
    ontology = Ontology(classes)
    return Memory(Prior(ontology), WorkingMemory(ontology.check_class), LongTermMemory(path))


@pytest.fixture
def memory(tmp_path: Path) -> Iterator[Memory]:
    m = _new_memory(tmp_path / "source.sqlite3")
    w = m.working
    w.add_agent(
        "robot",
        "robot",
        Pose.from_xyz_yaw(0.5, -1.0, 0.0, 0.3),
        ("left_hand", "right_hand"),
        {"torso": 0.1, "head_pitch": -1 / 3},
        time=0.0,
    )
    w.add_agent("human", "human", Pose.from_xyz_yaw(4.0, 0.5, 0.0, 3.0), ("human_hand",), time=0.0)
    w.add_object(
        "red_cup",
        "cup",
        Pose.make((1.0, 0.1 + 0.2, 0.9), yaw_quaternion(0.7)),
        np.array([[0.01, 0.001, 0.0], [0.001, 0.02, 1e-5], [0.0, 1e-5, 1 / 30]]),
        existence=0.8,
        time=1.0,
        last_seen=0.5,
    )
    w.add_object("plate_1", "plate", Pose.make((1.2, 0.3, 0.85)), time=1.0, priority=2.5)
    w.add_object(
        "glass",
        "water_glass",
        Pose.make((4.2, 0.2, 0.8)),
        np.eye(3) * 0.25,
        existence=0.3,
        time=1.5,
        hypothesis_source="common_places",
    )
    w.attach("plate_1", "left_hand", time=2.0)
    w.tell("open", ("fridge_door",), True, source="human", time=2.5)
    w.tell("mixed", ("salad_bowl",), False, source="effect of stir", time=3.0)
    w.tell(
        "contains",
        ("salad_bowl", "corn"),
        source="perception (weight)",
        time=3.2,
        estimate=9.0,
        confidence=0.96,
    )
    w.advance(4.0)
    lt = m.longterm
    lt.put_operators(load_operator_file(KITCHEN))
    for success in (True, False, True):
        lt.record_trial("grasp", success)
    lt.record_observations(
        [("cup", "red_cup", (1.0, 0.3, 0.9), 0.5), ("plate", "plate_1", (1.2, 0.3, 0.85), 0.25)]
    )
    lt.record_experiment(
        Experiment(
            "grasp",
            ("robot", "left_hand", "plate_1", "sideboard"),
            ("(robotAt robot sideboard)",),
            ("(inHand plate_1 left_hand)",),
            ("(inHand plate_1 left_hand)",),
            "success",
            2.0,
        )
    )
    yield m
    m.longterm.close()


def _contents(m: Memory) -> MemoryContents:
    return contents_from_parts(prior_classes_of(m.prior.ontology), m.working.snapshot(), m.longterm)


def test_export_then_parse_gives_the_same_contents(memory: Memory) -> None:
    expected = _contents(memory)
    text = export_turtle(memory)
    back = load_turtle(text)
    assert back == expected
    # and the contents are really there, exactly (floats bit for bit, counts, flags)
    assert expected.working is not None
    cup = next(o for o in back.working.objects if o.name == "red_cup")  # type: ignore[union-attr]
    assert cup.pose.position[1] == 0.1 + 0.2
    assert cup.covariance[2][2] == memory.working.object("red_cup").covariance[2, 2]
    assert (cup.existence, cup.last_seen) == (0.8, 0.5)
    plate = next(o for o in back.working.objects if o.name == "plate_1")  # type: ignore[union-attr]
    assert (plate.motion_model, plate.attached_to, plate.priority) == ("attached", "left_hand", 2.5)
    robot = next(a for a in back.working.agents if a.name == "robot")  # type: ignore[union-attr]
    assert robot.joint_state == {"torso": 0.1, "head_pitch": -1 / 3}
    assert set(robot.hand_poses) == {"left_hand", "right_hand"}
    assert [(r.predicate, r.args, r.value) for r in back.working.relations] == [  # type: ignore[union-attr]
        ("open", ("fridge_door",), True),
        ("mixed", ("salad_bowl",), False),
        ("contains", ("salad_bowl", "corn"), True),
    ]
    assert [(r.estimate, r.confidence) for r in back.working.relations][-1] == (9.0, 0.96)  # type: ignore[union-attr]
    grasp = next(op for op in back.operators if op.name == "grasp")
    assert (grasp.trials, grasp.successes) == (3, 2)
    assert grasp.input_map == {"?h": "hand", "?o": "object", "?l": "location"}
    assert [e.observable for e in next(op for op in back.operators if op.name == "stir").effects] == [False]
    assert [o.instance for o in back.observations] == ["red_cup", "plate_1"]
    assert back.experiments == tuple(memory.longterm.experiments())
    cup_class = next(c for c in back.classes if c.name == "cup")
    assert (cup_class.parents, cup_class.labels) == (("container", "graspable"), ("cup", "drinking vessel"))


def test_turtle_is_ordinary_rdf_that_rdflib_reads(memory: Memory) -> None:
    import rdflib

    g = rdflib.Graph().parse(data=export_turtle(memory), format="turtle")
    assert len(g) == len(
        graph_from_memory(prior_classes_of(memory.prior.ontology), memory.working.snapshot(), memory.longterm)
    )


def test_import_into_a_fresh_memory_restores_it(memory: Memory, tmp_path: Path) -> None:
    text = export_turtle(memory)
    target = _new_memory(tmp_path / "target.sqlite3")
    imported = import_turtle(text, target)
    original, restored = _contents(memory), _contents(target)
    assert restored.observations == original.observations
    assert restored.operators == original.operators
    assert restored.experiments == original.experiments
    assert restored.working is not None and original.working is not None
    assert restored.working.time == original.working.time
    assert restored.working.objects == original.working.objects
    assert restored.working.agents == original.working.agents
    assert sorted(restored.working.relations, key=str) == sorted(original.working.relations, key=str)
    told = target.working.snapshot().relation_index[("contains", ("salad_bowl", "corn"))]
    assert (told.estimate, told.confidence) == (9.0, 0.96)  # a measured fact keeps its estimate
    assert imported == load_turtle(text)
    assert target.working.object("plate_1").motion_model is MotionModel.ATTACHED
    target.longterm.close()


def test_failed_import_leaves_the_target_unchanged(memory: Memory, tmp_path: Path) -> None:
    text = export_turtle(memory)
    without_glass = [row for row in PRIOR if row[0] != "water_glass"]
    target = _new_memory(tmp_path / "target.sqlite3", without_glass)
    target.working.add_agent("someone", "human", Pose.make((0, 0, 0)), ("their_hand",), time=0.0)
    before_working = target.working.snapshot()
    with pytest.raises(UnknownClass, match="water_glass"):
        import_turtle(text, target)
    after = target.working.snapshot()
    assert set(after.objects) == set(before_working.objects) == set()
    assert set(after.agents) == {"someone"}
    assert after.relations == ()
    assert target.longterm.observations() == [] and target.longterm.operators() == ()
    target.longterm.close()


def test_import_refuses_names_already_in_working_memory(memory: Memory, tmp_path: Path) -> None:
    target = _new_memory(tmp_path / "target.sqlite3")
    target.working.add_object("red_cup", "cup", Pose.make((0, 0, 0)), time=0.0)
    with pytest.raises(RdfError, match="objects red_cup"):
        import_turtle(export_turtle(memory), target)
    assert [o.name for o in target.working.objects()] == ["red_cup"]
    other = _new_memory(tmp_path / "other.sqlite3")
    other.working.add_agent("human", "human", Pose.make((0, 0, 0)), ("hand_x",), time=0.0)
    with pytest.raises(RdfError, match="agents human"):
        import_turtle(export_turtle(memory), other)
    assert [a.name for a in other.working.agents()] == ["human"] and other.working.objects() == ()
    target.longterm.close()
    other.longterm.close()


def test_failure_after_working_memory_changes_is_undone(memory: Memory, tmp_path: Path) -> None:
    target = _new_memory(tmp_path / "target.sqlite3")
    target.working.tell("open", ("fridge_door",), False, source="scenario belief", time=0.0)
    target.longterm.close()  # the long-term write, the last step, fails
    with pytest.raises(KnowledgeError, match="closed"):
        import_turtle(export_turtle(memory), target)
    snap = target.working.snapshot()
    assert set(snap.objects) == set()
    assert [(r.predicate, r.args, r.value, r.source) for r in snap.relations] == [
        ("open", ("fridge_door",), False, "scenario belief")
    ]


def test_sparql_select_over_the_class_hierarchy(memory: Memory) -> None:
    rows = query(
        graph_from_memory(PRIOR, memory.working.snapshot(), memory.longterm),
        "SELECT ?name ?existence WHERE { ?o a/rdfs:subClassOf* cls:cup ; mem:name ?name ;"
        " mem:existence ?existence } ORDER BY ?name",
    )
    assert rows == [{"name": "glass", "existence": "0.3"}, {"name": "red_cup", "existence": "0.8"}]


def test_sparql_on_the_memory_facade_with_optional_and_ask(memory: Memory) -> None:
    rows = query(
        memory,
        "SELECT ?name ?source WHERE { ?o a mem:ObjectInstance ; mem:name ?name . "
        "OPTIONAL { ?o mem:hypothesisSource ?source } } ORDER BY ?name",
    )
    assert rows == [{"name": "glass", "source": "common_places"}, {"name": "plate_1"}, {"name": "red_cup"}]
    assert query(memory, "ASK { operator:grasp mem:trials 3 ; mem:successes 2 }") == [{"ask": "true"}]
    assert query(memory, "ASK { operator:wipe mem:trials 1 }") == [{"ask": "false"}]


def test_sparql_construct_gives_triples(memory: Memory) -> None:
    rows = query(memory, "CONSTRUCT { ?o mem:seenAt ?x } WHERE { ?o a mem:Observation ; mem:x ?x }")
    assert sorted(r["object"] for r in rows) == ["1.0", "1.2"]


@pytest.mark.parametrize(
    "bad", ["SELECT WHERE {", "SELEKT ?x WHERE { ?x ?y ?z }", "SELECT ?x WHERE { ?x nope:y ?z }"]
)
def test_bad_sparql_is_an_rdf_error(memory: Memory, bad: str) -> None:
    with pytest.raises(RdfError, match="SPARQL query failed"):
        query(memory, bad)


def test_malformed_turtle_is_an_rdf_error() -> None:
    with pytest.raises(RdfError, match="not valid Turtle"):
        load_turtle("@prefix mem: <https://taskexec.dev/memory#> .\n<a> mem:x ")


def test_export_missing_a_field_is_an_rdf_error(memory: Memory) -> None:
    text = export_turtle(memory)
    lines = [line for line in text.splitlines() if "mem:existence" not in line]
    with pytest.raises(RdfError, match="existence"):
        load_turtle("\n".join(lines))


def test_a_record_breaking_its_rules_is_rejected_on_load(memory: Memory) -> None:
    contents = _contents(memory)
    assert contents.working is not None
    cup = contents.working.objects[1]
    bad_pose = Pose(np.array(cup.pose.position), np.array([2.0, 0.0, 0.0, 0.0]))  # not a unit quaternion
    broken = replace(contents, working=replace(contents.working, objects=(replace(cup, pose=bad_pose),)))
    with pytest.raises(KnowledgeError, match="unit quaternion"):
        load_turtle(export_turtle(broken))


def test_parts_can_be_left_out() -> None:
    assert load_turtle(export_turtle(contents_from_parts(PRIOR))) == contents_from_parts(PRIOR)
    only_classes = load_turtle(export_turtle(graph_from_memory(PRIOR)))
    assert only_classes.working is None and only_classes.operators == ()
    assert len(only_classes.classes) == len(PRIOR)
