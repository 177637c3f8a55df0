"""The navigation graph: landmarks, placements, paths, regions and bad input."""

from __future__ import annotations

import math

import networkx as nx
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from knowledge.errors import DuplicateInstance, InvalidPose, UnknownClass, UnknownEntity
from knowledge.prior import NavigationError, NavigationGraph, NavNode, Ontology, Region


def dinner_graph(classes: object = None) -> NavigationGraph:
    """The dinner scenario's locations (as in docs/architecture.md), with plausible coordinates."""
    data = {
        "nodes": [
            {
                "name": "fridge",
                "x": 0.0,
                "y": 0.0,
                "yaw": 0.0,
                "node_type": "landmark",
                "location_class": "electric_refrigerator",
            },
            {
                "name": "counter",
                "x": 2.0,
                "y": 0.0,
                "yaw": 0.0,
                "node_type": "landmark",
                "location_class": "counter",
            },
            {
                "name": "sideboard",
                "x": 2.0,
                "y": 3.0,
                "yaw": 1.57,
                "node_type": "landmark",
                "location_class": "sideboard",
            },
            {
                "name": "dining_table",
                "x": 5.0,
                "y": 1.5,
                "yaw": 3.14,
                "node_type": "landmark",
                "location_class": "table",
            },
            {
                "name": "placesetting_1",
                "x": 5.6,
                "y": 1.2,
                "yaw": 0.0,
                "node_type": "placement",
                "location_class": "placesetting",
                "landmark": "dining_table",
                "parent_location": "table_top",
                "region": {"center": [5.6, 1.2, 0.75], "half_extents": [0.2, 0.15, 0.05]},
            },
            {
                "name": "table_top",
                "x": 5.8,
                "y": 1.5,
                "yaw": 0.0,
                "node_type": "placement",
                "location_class": "table",
                "landmark": "dining_table",
                "region": {"center": [5.8, 1.5, 0.75], "half_extents": [0.5, 0.8, 0.05]},
            },
            {
                "name": "fridge_shelf",
                "x": 0.4,
                "y": 0.0,
                "yaw": 0.0,
                "node_type": "placement",
                "location_class": "fridge_interior",
                "landmark": "fridge",
                "region": {"center": [0.4, 0.0, 0.9], "half_extents": [0.25, 0.3, 0.1]},
            },
        ],
        "edges": [
            ["fridge", "counter"],
            ["counter", "sideboard"],
            ["counter", "dining_table"],
            ["sideboard", "dining_table", 10.0],
        ],
    }
    return NavigationGraph.from_dict(data, classes)  # type: ignore[arg-type]


def test_nodes_by_type_and_lookup() -> None:
    g = dinner_graph()
    assert [n.name for n in g.landmarks()] == ["fridge", "counter", "sideboard", "dining_table"]
    assert {n.name for n in g.placements()} == {"placesetting_1", "table_top", "fridge_shelf"}
    shelf = g.node("fridge_shelf")
    assert shelf.landmark == "fridge" and shelf.location_class == "fridge_interior"
    assert g.node("placesetting_1").parent_location == "table_top"


def test_default_weight_is_euclidean_and_paths_are_shortest() -> None:
    g = dinner_graph()
    weights = {(a, b): w for a, b, w in g.edges()}
    assert weights[("counter", "fridge")] == pytest.approx(2.0)
    assert weights[("dining_table", "sideboard")] == 10.0  # explicit weight
    assert g.shortest_path("sideboard", "dining_table") == ["sideboard", "counter", "dining_table"]
    assert g.path_length("sideboard", "dining_table") == pytest.approx(3.0 + math.hypot(3.0, 1.5))
    # a placement stands for the landmark it is reached from
    assert g.shortest_path("fridge_shelf", "placesetting_1") == ["fridge", "counter", "dining_table"]
    assert g.landmark_for("placesetting_1") == "dining_table"


def test_no_path_is_an_error() -> None:
    g = dinner_graph()
    g.add_node(NavNode("garden", 20.0, 0.0, 0.0, "landmark", "location"))
    with pytest.raises(NavigationError, match="no path"):
        g.shortest_path("fridge", "garden")


def test_placement_containing_picks_the_most_specific_region() -> None:
    g = dinner_graph()
    on_setting = g.placement_containing((5.6, 1.2, 0.76))
    assert on_setting is not None and on_setting.name == "placesetting_1"
    on_table = g.placement_containing((6.1, 2.0, 0.76))
    assert on_table is not None and on_table.name == "table_top"
    assert g.placement_containing((3.0, 3.0, 0.0)) is None
    assert g.placement_containing((0.4, 0.1)) is not None  # (x, y) ignores height


def test_a_landmark_with_a_region_is_a_placement_location_and_a_parent() -> None:
    g = dinner_graph()
    g.add_node(
        NavNode("bar", 8.0, 0.0, 0.0, "landmark", "counter", region=Region((8.0, 1.0, 0.9), (1.0, 0.3, 0.05)))
    )
    g.add_node(
        NavNode(
            "bar_tray", 8.0, 0.0, 0.0, "placement", "location", landmark="bar", parent_location="bar",
            region=Region((8.5, 1.0, 0.9), (0.2, 0.2, 0.05)),
        )
    )  # fmt: skip
    on_bar = g.placement_containing((7.5, 1.0, 0.9))
    assert on_bar is not None and on_bar.name == "bar"
    on_tray = g.placement_containing((8.5, 1.0, 0.9))
    assert on_tray is not None and on_tray.name == "bar_tray"


def test_round_trip_through_dict() -> None:
    g = dinner_graph()
    again = NavigationGraph.from_dict(g.to_dict())
    assert set(again.nodes()) == set(g.nodes())
    assert again.edges() == g.edges()


def test_location_classes_are_checked_against_the_ontology(ontology: Ontology) -> None:
    dinner_graph(ontology.check_class)  # every class exists
    g = NavigationGraph(ontology.check_class)
    with pytest.raises(UnknownClass, match="'tabel'"):
        g.add_node(NavNode("kitchen_table", 0, 0, 0, "landmark", "tabel"))
    assert g.nodes() == ()


def test_unknown_node_names_give_close_matches() -> None:
    g = dinner_graph()
    with pytest.raises(UnknownEntity, match=r"'fridg'.*'fridge'"):
        g.node("fridg")
    with pytest.raises(UnknownEntity):
        g.shortest_path("fridge", "sidebord")
    with pytest.raises(UnknownEntity):
        g.add_edge("fridge", "sidebord")
    with pytest.raises(UnknownEntity, match="location"):
        g.add_node(NavNode("shelf_2", 0, 0, 0, "placement", "location", landmark="fridj"))


def test_duplicates_and_bad_references_leave_the_graph_unchanged() -> None:
    g = dinner_graph()
    before = (g.nodes(), g.edges())
    with pytest.raises(DuplicateInstance, match="fridge"):
        g.add_node(NavNode("fridge", 1, 1, 0, "landmark", "location"))
    with pytest.raises(NavigationError, match="placement"):
        g.add_node(NavNode("shelf_2", 0, 0, 0, "placement", "location", landmark="fridge_shelf"))
    with pytest.raises(NavigationError, match="no placement region"):
        g.add_node(NavNode("shelf_3", 0, 0, 0, "placement", "location", parent_location="fridge"))
    with pytest.raises(NavigationError, match="placement"):
        g.add_edge("fridge", "fridge_shelf")
    with pytest.raises(NavigationError, match="weight"):
        g.add_edge("fridge", "sideboard", -1.0)
    with pytest.raises(NavigationError, match="weight"):
        g.add_edge("fridge", "sideboard", float("nan"))
    assert (g.nodes(), g.edges()) == before
    with pytest.raises(DuplicateInstance):
        NavigationGraph.from_dict({"nodes": [g.node("fridge").to_dict(), g.node("fridge").to_dict()]})


@pytest.mark.parametrize("bad", [float("nan"), float("inf"), "north"])
def test_bad_poses(bad: object) -> None:
    with pytest.raises(InvalidPose, match="fridge"):
        NavNode("fridge", bad, 0.0, 0.0, "landmark", "location")  # type: ignore[arg-type]
    with pytest.raises(InvalidPose):
        NavNode("fridge", 0.0, 0.0, bad, "landmark", "location")  # type: ignore[arg-type]
    with pytest.raises(InvalidPose):
        Region((0.0, bad, 0.0), (1.0, 1.0, 1.0))  # type: ignore[arg-type]


def test_bad_nodes() -> None:
    with pytest.raises(NavigationError, match="node type"):
        NavNode("fridge", 0, 0, 0, "door", "location")  # type: ignore[arg-type]
    with pytest.raises(NavigationError, match="must match"):
        NavNode("Fridge Door", 0, 0, 0, "landmark", "location")
    with pytest.raises(NavigationError, match="landmark it is reached from"):
        NavNode("shelf", 0, 0, 0, "placement", "location")
    with pytest.raises(InvalidPose, match="negative"):
        Region((0, 0, 0), (1, -1, 1))
    with pytest.raises(NavigationError, match="unknown field"):
        NavigationGraph.from_dict(
            {"nodes": [{"name": "a", "x": 0, "y": 0, "node_type": "landmark", "location_class": "x", "z": 1}]}
        )
    with pytest.raises(NavigationError, match="missing field"):
        NavigationGraph.from_dict(
            {"nodes": [{"name": "a", "x": 0, "node_type": "landmark", "location_class": "x"}]}
        )


coords = st.floats(min_value=-10, max_value=10, allow_nan=False)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(coords, coords), min_size=2, max_size=8, unique=True), st.data())
def test_shortest_path_matches_networkx_reference(
    points: list[tuple[float, float]], data: st.DataObject
) -> None:
    g = NavigationGraph()
    ref: nx.Graph = nx.Graph()
    for i, (x, y) in enumerate(points):
        g.add_node(NavNode(f"l{i}", x, y, 0.0, "landmark", "location"))
    n = len(points)
    pairs = data.draw(st.lists(st.tuples(st.integers(0, n - 1), st.integers(0, n - 1)), max_size=3 * n))
    for i in range(n - 1):  # a chain keeps the graph connected
        pairs.append((i, i + 1))
    for i, j in pairs:
        if i != j:
            g.add_edge(f"l{i}", f"l{j}")
            ref.add_edge(f"l{i}", f"l{j}", weight=math.dist(points[i], points[j]))
    expected = nx.shortest_path_length(ref, "l0", f"l{n - 1}", weight="weight")
    assert g.path_length("l0", f"l{n - 1}") == pytest.approx(expected)
    path = g.shortest_path("l0", f"l{n - 1}")
    assert path[0] == "l0" and path[-1] == f"l{n - 1}"
