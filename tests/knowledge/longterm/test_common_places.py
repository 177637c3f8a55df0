"""Common places: DBSCAN clusters of past sightings, weighted and named by location."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from knowledge.errors import KnowledgeError
from knowledge.geometry import check_covariance
from knowledge.longterm import LongTermMemory, Observation, PlaceClustering, cluster_places


@dataclass(frozen=True)
class Node:
    name: str


@dataclass(frozen=True)
class Box:
    name: str
    low: tuple[float, float, float]
    high: tuple[float, float, float]


class TinyNavigation:
    """Stands in for NavigationGraph: the smallest box containing a point."""

    def __init__(self, boxes: list[Box]) -> None:
        self.boxes = boxes
        self.asked: list[tuple[float, ...]] = []

    def placement_containing(self, point: object) -> Node | None:
        p = np.asarray(point, dtype=float)
        self.asked.append(tuple(p))
        inside = [b for b in self.boxes if np.all(p >= b.low) and np.all(p <= b.high)]
        if not inside:
            return None
        best = min(inside, key=lambda b: float(np.prod(np.subtract(b.high, b.low))))
        return Node(best.name)


NAV = TinyNavigation(
    [
        Box("sideboard", (0.0, 0.0, 0.5), (2.0, 1.0, 1.5)),
        Box("placesetting_1", (4.0, 0.0, 0.5), (4.5, 0.5, 1.5)),
        Box("dining_table", (3.5, -0.5, 0.5), (5.5, 1.5, 1.5)),
    ]
)


def _sightings(
    rng: np.random.Generator, center: tuple[float, float, float], n: int, sigma: float
) -> np.ndarray:
    return rng.normal(center, sigma, size=(n, 3))


@pytest.fixture
def memory(tmp_path: Path) -> Iterator[LongTermMemory]:
    with LongTermMemory(tmp_path / "longterm.sqlite3") as m:
        yield m


def test_two_places_with_weights_centres_covariances_and_locations(memory: LongTermMemory) -> None:
    rng = np.random.default_rng(2026)
    a = _sightings(rng, (1.0, 0.5, 0.9), 30, 0.03)
    b = _sightings(rng, (4.2, 0.2, 0.8), 10, 0.03)
    memory.record_observations(
        ("cup", f"cup_{i}", tuple(p), float(i)) for i, p in enumerate(np.vstack([a, b]))
    )
    places = memory.common_places("cup", NAV)
    assert [(p.location, p.count) for p in places] == [("sideboard", 30), ("placesetting_1", 10)]
    assert [p.weight for p in places] == pytest.approx([0.75, 0.25])
    np.testing.assert_allclose(places[0].center, a.mean(axis=0))
    np.testing.assert_allclose(places[1].center, b.mean(axis=0))
    floor = PlaceClustering().min_std ** 2 * np.eye(3)
    np.testing.assert_allclose(places[0].covariance, np.cov(a.T, bias=True) + floor, atol=1e-12)
    assert places[1].last_seen == 39.0
    for p in places:
        check_covariance(p.covariance)
        assert not p.covariance.flags.writeable


def test_place_outside_every_region_has_no_location(memory: LongTermMemory) -> None:
    memory.record_observation("cup", "c", (9.0, 9.0, 0.8), 0.0)
    (place,) = memory.common_places("cup", NAV)
    assert place.location is None
    assert memory.common_places("cup")[0].location is None  # no navigation graph at all


def test_single_sighting_gives_a_place_with_positive_definite_covariance(memory: LongTermMemory) -> None:
    memory.record_observation("juice", "juice", (1.0, 0.5, 0.9), 5.0)
    (place,) = memory.common_places("juice", NAV)
    assert (place.count, place.weight, place.center) == (1, 1.0, (1.0, 0.5, 0.9))
    np.testing.assert_allclose(place.covariance, PlaceClustering().min_std ** 2 * np.eye(3))


def test_isolated_false_positive_is_noise_when_min_samples_asks_for_support(memory: LongTermMemory) -> None:
    rng = np.random.default_rng(7)
    points = [*map(tuple, _sightings(rng, (1.0, 0.5, 0.9), 9, 0.02)), (4.2, 0.2, 0.8)]
    memory.record_observations(("cup", "red_cup", p, float(i)) for i, p in enumerate(points))
    places = memory.common_places("cup", NAV, clustering=PlaceClustering(min_samples=3))
    assert [(p.location, p.count, p.weight) for p in places] == [("sideboard", 9, 0.9)]
    assert len(memory.common_places("cup", NAV)) == 2  # default keeps a place seen once


def test_descendants_are_clustered_with_the_class(memory: LongTermMemory) -> None:
    memory.record_observations(
        [
            ("cup", "red_cup", (1.0, 0.5, 0.9), 0.0),
            ("coffee_mug", "mug", (4.2, 0.2, 0.8), 1.0),
            ("coffee_mug", "mug", (4.21, 0.2, 0.8), 2.0),
            ("plate", "plate_1", (1.0, 0.5, 0.9), 3.0),
        ]
    )
    children = {"cup": ["coffee_mug", "water_glass"]}
    own = memory.common_places("cup", NAV)
    family = memory.common_places("cup", NAV, descendants=lambda c: children[c])
    assert [p.count for p in own] == [1]
    assert [(p.location, p.count, p.class_name) for p in family] == [
        ("placesetting_1", 2, "cup"),
        ("sideboard", 1, "cup"),
    ]


def test_thousands_of_sightings_at_two_places_stay_two_places(memory: LongTermMemory) -> None:
    rng = np.random.default_rng(11)
    a = _sightings(rng, (1.0, 0.5, 0.9), 4000, 0.04)
    b = _sightings(rng, (4.2, 0.2, 0.8), 1000, 0.04)
    memory.record_observations(
        ("cup", "red_cup", tuple(p), float(i)) for i, p in enumerate(np.vstack([a, b]))
    )
    places = memory.common_places("cup", NAV)
    assert [(p.location, p.count) for p in places] == [("sideboard", 4000), ("placesetting_1", 1000)]
    np.testing.assert_allclose(places[1].center, b.mean(axis=0))


def test_unknown_class_has_no_places(memory: LongTermMemory) -> None:
    assert memory.common_places("unicorn", NAV) == []


def test_places_are_recomputed_from_the_stored_points_after_restart(tmp_path: Path) -> None:
    path = tmp_path / "longterm.sqlite3"
    with LongTermMemory(path) as m:
        m.record_observations(("cup", "c", (1.0 + 0.01 * i, 0.5, 0.9), float(i)) for i in range(5))
        before = m.common_places("cup", NAV)
    with LongTermMemory(path) as m:
        assert m.common_places("cup", NAV) == before


@pytest.mark.parametrize(
    "kwargs", [{"eps": 0.0}, {"eps": float("nan")}, {"min_samples": 0}, {"min_std": -0.1}]
)
def test_bad_clustering_parameters_are_rejected(kwargs: dict[str, float]) -> None:
    with pytest.raises(KnowledgeError, match=next(iter(kwargs))):
        PlaceClustering(**kwargs)  # type: ignore[arg-type]


coords = st.floats(min_value=-5.0, max_value=5.0, allow_nan=False)


@settings(max_examples=40, deadline=None)
@given(
    points=st.lists(st.tuples(coords, coords, coords), min_size=1, max_size=40),
    min_samples=st.integers(min_value=1, max_value=4),
)
def test_places_are_well_formed_for_any_points(
    points: list[tuple[float, float, float]], min_samples: int
) -> None:
    obs = [Observation("cup", "c", p, float(i)) for i, p in enumerate(points)]
    places = cluster_places("cup", obs, NAV, PlaceClustering(min_samples=min_samples))
    assert sum(p.count for p in places) <= len(points)
    assert sum(p.weight for p in places) == pytest.approx(sum(p.count for p in places) / len(points))
    if min_samples == 1:
        assert sum(p.count for p in places) == len(points)
    arr = np.array(points)
    for p in places:
        check_covariance(p.covariance)
        assert np.all(np.asarray(p.center) >= arr.min(axis=0) - 1e-9)
        assert np.all(np.asarray(p.center) <= arr.max(axis=0) + 1e-9)
    assert [p.count for p in places] == sorted((p.count for p in places), reverse=True)
