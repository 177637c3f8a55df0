"""Common places: where objects of a class usually are, learned from past observations.

The points where a class was seen are clustered into density distributions (dissertation
§6.3.2, figure 6.4); each cluster gets its expected value (centre), covariance, its share of
the observations (weight), and the symbolic location its centre falls in, so the common
places location strategy can hand the planner a label such as ``sideboard``.

Clustering is DBSCAN rather than a Gaussian mixture, because:

* the number of places is unknown and changes as the robot learns; DBSCAN finds it, where a
  mixture needs ``k`` chosen (BIC over several fits, each with random restarts);
* its radius ``eps`` is a physical length (two sightings closer than ~25 cm are the same
  place), easy to set and explain;
* it is deterministic for a given point order (no random initialisation to seed), and
* with ``min_samples > 1`` isolated false positives become noise instead of a place.

DBSCAN's weak spot, many thousands of sightings piled up at one place (its neighbourhood
lists grow quadratically), is handled by binning sightings into small voxels first and
clustering the voxel means weighted by their counts (:data:`VOXELS_PER_EPS`).

The default ``min_samples=1`` keeps a place seen once, since a robot with a short history
(the dinner scenario's few past sightings) still needs hypotheses; noise points, when there
are any, count in the denominator of the weights, so weights sum to at most 1.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from knowledge.errors import KnowledgeError
from knowledge.geometry import FloatArray
from knowledge.longterm.observations import Observation

__all__ = ["CommonPlace", "PlaceClustering", "PlacementLookup", "cluster_places"]

logger = logging.getLogger(__name__)

#: Sightings are binned into voxels of ``eps / VOXELS_PER_EPS`` before clustering.
VOXELS_PER_EPS = 5.0


class _Named(Protocol):
    @property
    def name(self) -> str: ...


class PlacementLookup(Protocol):
    """What common places need from the navigation graph: the placement holding a point."""

    def placement_containing(self, point: Any) -> _Named | None: ...


@dataclass(frozen=True)
class PlaceClustering:
    """Parameters of the clustering.

    Attributes:
        eps: DBSCAN neighbourhood radius [m].
        min_samples: sightings (the point included) within ``eps`` that make a core point.
        min_std: standard deviation [m] added on each axis of a cluster's covariance, so that
            a place seen once or always at the same spot still has a positive-definite
            covariance (perception is never exact).
    """

    eps: float = 0.25
    min_samples: int = 1
    min_std: float = 0.03

    def __post_init__(self) -> None:
        if not (math.isfinite(self.eps) and self.eps > 0):
            raise KnowledgeError(f"PlaceClustering.eps must be a positive length [m], got {self.eps!r}")
        if self.min_samples < 1:
            raise KnowledgeError(f"PlaceClustering.min_samples must be >= 1, got {self.min_samples!r}")
        if not (math.isfinite(self.min_std) and self.min_std > 0):
            raise KnowledgeError(
                f"PlaceClustering.min_std must be a positive length [m], got {self.min_std!r}"
            )


@dataclass(frozen=True, eq=False)
class CommonPlace:
    """One place where objects of ``class_name`` have been seen.

    Attributes:
        class_name: the class asked for (observations of its descendants included if asked).
        center: mean position of the cluster's sightings [m].
        covariance: 3x3 position covariance [m²] (sample covariance plus ``min_std``²·I), read-only.
        weight: the cluster's share of all sightings considered, in (0, 1].
        count: number of sightings in the cluster.
        location: name of the placement location containing ``center``, or None.
        last_seen: time of the cluster's latest sighting [s].
    """

    class_name: str
    center: tuple[float, float, float]
    covariance: FloatArray
    weight: float
    count: int
    location: str | None
    last_seen: float | None = None

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, CommonPlace):
            return NotImplemented
        return (
            self.class_name == other.class_name
            and self.center == other.center
            and bool(np.array_equal(self.covariance, other.covariance))
            and self.weight == other.weight
            and self.count == other.count
            and self.location == other.location
            and self.last_seen == other.last_seen
        )

    __hash__ = None  # type: ignore[assignment]


def cluster_places(
    class_name: str,
    observations: Sequence[Observation],
    navigation: PlacementLookup | None = None,
    clustering: PlaceClustering | None = None,
) -> list[CommonPlace]:
    """Cluster ``observations`` into common places, most frequent place first.

    Args:
        class_name: the label the places carry.
        observations: the sightings to cluster (all of one class, or of a class and its
            descendants); their order only breaks ties.
        navigation: an object with ``placement_containing(point)`` (the navigation graph);
            without it every place has ``location=None``.
        clustering: DBSCAN parameters; the defaults of :class:`PlaceClustering` otherwise.

    Returns:
        Places sorted by weight (then latest sighting, then centre), an empty list without
        observations.
    """
    params = clustering or PlaceClustering()
    if not observations:
        return []
    from sklearn.cluster import DBSCAN  # imported here: sklearn costs ~1 s to import

    points = np.array([o.position for o in observations], dtype=np.float64)
    times = np.array([o.time for o in observations], dtype=np.float64)
    # DBSCAN's neighbourhood queries cost O(n^2) when thousands of sightings pile up at one
    # place. Sightings are first binned into voxels of eps/VOXELS_PER_EPS; the voxel means
    # are clustered, weighted by how many sightings each holds, and every sighting takes the
    # label of its voxel. Neighbourhoods shift by at most a voxel diagonal; the statistics
    # below are computed from the original points.
    voxel = params.eps / VOXELS_PER_EPS
    keys = np.floor(points / voxel).astype(np.int64)
    _, inverse, counts = np.unique(keys, axis=0, return_inverse=True, return_counts=True)
    inverse = inverse.reshape(-1)
    sums = np.zeros((len(counts), 3))
    np.add.at(sums, inverse, points)
    means = sums / counts[:, None]
    voxel_labels = DBSCAN(eps=params.eps, min_samples=params.min_samples).fit_predict(
        means, sample_weight=counts
    )
    labels = voxel_labels[inverse]
    total = len(observations)
    floor = params.min_std**2 * np.eye(3)
    places: list[CommonPlace] = []
    for label in sorted(set(int(v) for v in labels) - {-1}):
        members = points[labels == label]
        center_arr = members.mean(axis=0)
        spread = np.cov(members.T, bias=True) if len(members) > 1 else np.zeros((3, 3))
        covariance = np.asarray(spread, dtype=np.float64).reshape(3, 3) + floor
        covariance = (covariance + covariance.T) / 2.0
        covariance.setflags(write=False)
        center = (float(center_arr[0]), float(center_arr[1]), float(center_arr[2]))
        location = None
        if navigation is not None:
            node = navigation.placement_containing(center)
            location = None if node is None else str(node.name)
        places.append(
            CommonPlace(
                class_name=class_name,
                center=center,
                covariance=covariance,
                weight=len(members) / total,
                count=len(members),
                location=location,
                last_seen=float(times[labels == label].max()),
            )
        )
    noise = int(np.sum(labels == -1))
    if noise:
        logger.debug("common places of %s: %d of %d sightings are noise", class_name, noise, total)
    places.sort(key=lambda p: (-p.count, -(p.last_seen or 0.0), p.center))
    return places
