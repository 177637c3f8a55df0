"""Data association: which believed instance a recognizer's detection is a sighting of.

A recognizer reports what it sees as a class (with a colour where the class comes in
colours), a position with its covariance and a confidence, never *which* object it is:
two identical plates look the same to any camera. Working memory therefore decides the
identity itself, by gated nearest neighbour on the Mahalanobis distance (§6.2 of the
seed fuses localizations the same way, per instance):

* A detection may go to an instance only if the two are *compatible*: their classes lie on
  one is-a chain of the ontology (the detection's class is the instance's, a subclass or a
  superclass of it), and where both carry a colour, the colours agree. The chain in both
  directions, because a recognizer may be more specific than the belief (a hypothesis of
  ``vegetable can`` seen as ``can_of_corn``) or less (a ``mug`` belief seen as a ``cup``:
  the recognizer confuses the two); siblings never match (a bowl is no plate).
* The distance is ``y^T S^-1 y`` with ``y`` the difference of the positions and
  ``S = P + R + q I``: the belief's covariance ``P``, the detection's ``R``, and ``q`` for
  what may have happened since the instance was last seen (a person moves things in a
  kitchen; a static belief's own process noise is far too small for a cup carried 10 cm
  between two looks, or for two cups swapped while the robot looked away). ``q`` is the
  candidate's :attr:`Candidate.allowance` plus the caller's ``move_variance``.
* Pairs beyond the gate (a chi-square quantile, 3 degrees of freedom) are never made.
  Within it, the closest pair over the whole look is taken first, then the next closest
  among the remaining detections and instances, and so on: each instance takes at most one
  detection of a look and each detection at most one instance. Taking pairs in order of
  distance rather than detections in the order the recognizer listed them makes the result
  independent of that order.
* A second pass (:func:`reidentify`) matches what is left with instances the camera looks
  at but did not find near their belief: moved while the robot looked away.
* A detection that no instance takes is something new: the memory adds a *tentative*
  instance for it, named after its class (and colour), which enters plans only once it has
  been seen again (see :class:`~knowledge.working.instances.Track`).
"""

from __future__ import annotations

import re
from collections.abc import Callable, Collection, Sequence
from dataclasses import dataclass

import numpy as np

from knowledge.geometry import FloatArray, Pose, check_covariance
from knowledge.working.errors import InvalidConfidence, InvalidValue
from knowledge.working.fusion import Sym3, Vec3, mahalanobis2, sym_add, sym_from_matrix

__all__ = [
    "Candidate",
    "Sighting",
    "associate",
    "colour_of_name",
    "colours_agree",
    "compatible",
    "instance_name",
    "reidentify",
]

#: Colour words a recognizer reports and instance names carry (``red_cup``). Rules, not
#: data: the palette a colour classifier distinguishes under kitchen light.
COLOUR_WORDS: frozenset[str] = frozenset(
    {"red", "green", "blue", "yellow", "white", "black", "orange", "purple", "pink", "brown", "grey"}
)

IsA = Callable[[str, str], bool]


@dataclass(frozen=True, slots=True)
class Sighting:
    """What a recognizer hands to memory about one detected object: no identity.

    Attributes:
        class_name: the recognized class (may be a confusion with a similar class).
        pose: the measured 6D pose (world frame), noisy on every axis.
        covariance: 3x3 position covariance of the measurement [m^2].
        confidence: the recognizer's confidence in (0, 1].
        colour: the recognized colour where the class comes in colours, else None.
    """

    class_name: str
    pose: Pose
    covariance: FloatArray
    confidence: float
    colour: str | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.class_name, str) or not self.class_name:
            raise InvalidValue(f"sighting class {self.class_name!r}: must be a non-empty class name")
        if not isinstance(self.pose, Pose):
            raise InvalidValue(f"sighting of {self.class_name}: pose must be a knowledge.geometry.Pose")
        conf = self.confidence
        if not (isinstance(conf, int | float) and not isinstance(conf, bool) and 0.0 < conf <= 1.0):
            raise InvalidConfidence(f"sighting of {self.class_name}", conf)
        if self.colour is not None and self.colour not in COLOUR_WORDS:
            raise InvalidValue(
                f"sighting of {self.class_name}: colour {self.colour!r} is not one of "
                f"{', '.join(sorted(COLOUR_WORDS))} (or None)"
            )
        object.__setattr__(
            self,
            "covariance",
            check_covariance(self.covariance, f"covariance of a {self.class_name} sighting"),
        )

    @property
    def variance(self) -> float:
        """The mean per-axis variance [m^2] (the isotropic noise the Kalman update uses)."""
        return float(np.trace(self.covariance)) / 3.0


@dataclass(frozen=True, slots=True)
class Candidate:
    """A believed instance as association sees it."""

    name: str
    class_name: str
    colour: str | None
    position: Vec3
    covariance: Sym3
    allowance: float = 0.0  #: [m^2] per axis: how far it may have been moved since last seen
    #: held in a hand: the allowance is for the arm's motion, which a doubtful sighting
    #: (the held object half hidden by the fingers) is as likely to show as a clear one
    held: bool = False


def colours_agree(a: str | None, b: str | None) -> bool:
    """Whether two colours may be one object's: equal, or one of them unknown (a red cup
    seen is not the green cup believed; a cup of no known colour may be either)."""
    return a is None or b is None or a == b


def compatible(
    detected_class: str, detected_colour: str | None, class_name: str, colour: str | None, is_a: IsA
) -> bool:
    """Whether a detection of ``detected_class`` (``detected_colour``) may be a sighting of an
    instance of ``class_name`` (``colour``): one is-a chain, and no disagreeing colours."""
    if not colours_agree(detected_colour, colour):
        return False
    return (
        detected_class == class_name or is_a(detected_class, class_name) or is_a(class_name, detected_class)
    )


def associate(
    sightings: Sequence[Sighting],
    candidates: Sequence[Candidate],
    *,
    gate: float,
    is_a: IsA,
    move_variance: float = 0.0,
    doubtful: float = 0.0,
    doubtful_allowance: float = 0.0,
    doubtful_distance: float = float("inf"),
) -> list[int | None]:
    """For each sighting, the index of the candidate it is a sighting of, or None (new).

    Gated nearest neighbour over the whole look (see the module docstring): pairs are
    taken in order of their squared Mahalanobis distance, ties broken by the candidate's
    name and then the sighting's own values, never by list positions. A *doubtful*
    sighting (confidence below ``doubtful``: a ghost, a confusion, a glimpse) is gated
    with at most ``doubtful_allowance`` [m^2] for moves, not the allowance that grows while
    an instance is unseen: a ghost must not drag the belief of an object unseen for a
    while far away (where it would then be missed and searched for), but a glimpse of a
    half-hidden object a few centimetres from its belief is that object. Nor may it lie
    farther than ``doubtful_distance`` [m] from the candidate, however vague the belief: a
    confused detection far from where a dropped object was guessed is no sighting of it. A
    held candidate keeps its whole allowance (it is for the arm's motion).
    """
    if gate <= 0 or move_variance < 0:
        raise InvalidValue(f"associate: gate {gate!r} must be > 0 and move_variance {move_variance!r} >= 0")
    pairs: list[tuple[float, str, tuple[float, ...], int, int]] = []
    for i, s in enumerate(sightings):
        z_list = s.pose.position.tolist()
        z = (float(z_list[0]), float(z_list[1]), float(z_list[2]))
        r = sym_from_matrix(s.covariance)
        key = (*z, s.confidence)
        for j, c in enumerate(candidates):
            if not compatible(s.class_name, s.colour, c.class_name, c.colour, is_a):
                continue
            # a doubtful sighting gets no allowance for moves: it may confirm a belief where
            # it is, not stand for an object that went somewhere while unseen
            if c.held:
                q = c.allowance
            elif s.confidence < doubtful:
                if float(np.linalg.norm(np.subtract(c.position, z))) > doubtful_distance:
                    continue
                q = min(c.allowance, doubtful_allowance)
            else:
                q = move_variance + c.allowance
            d2 = mahalanobis2(c.position, sym_add(c.covariance, r), z, q)
            if d2 <= gate:
                pairs.append((d2, c.name, key, i, j))
    pairs.sort(key=lambda p: (p[0], p[1], p[2]))
    out: list[int | None] = [None] * len(sightings)
    taken: set[int] = set()
    for _d2, _name, _key, i, j in pairs:
        if out[i] is None and j not in taken:
            out[i] = j
            taken.add(j)
    return out


def reidentify(
    sightings: Sequence[Sighting],
    candidates: Sequence[Candidate],
    taken: Sequence[int | None],
    in_view: Collection[str],
    *,
    max_distance: float,
    is_a: IsA,
    min_confidence: float = 0.0,
) -> list[int | None]:
    """The second pass: sightings no gate took, matched with instances that the camera
    looks at yet saw nowhere near where memory has them.

    Why: the gate is for what moves between two looks. While the robot looked away, a
    person may have carried a cup anywhere; when it looks back, the cup's old spot is in
    the image without the cup, and a cup of its colour stands elsewhere in the image. Both
    facts together say it moved. Pairs (compatible, instance believed in view, taken by no
    detection this look, at most ``max_distance`` apart) are taken closest first, like
    :func:`associate`'s; a sighting below ``min_confidence`` (a doubtful one: a ghost, a
    confusion) takes part in none. ``taken`` is :func:`associate`'s result; returns it
    completed. The caller leaves out of ``in_view`` what it saw a moment ago: that did not
    move far unseen.
    """
    out = list(taken)
    used = {j for j in out if j is not None}
    pairs: list[tuple[float, str, int, int]] = []
    for i, s in enumerate(sightings):
        if out[i] is not None or s.confidence < min_confidence:
            continue
        z = s.pose.position.tolist()
        for j, c in enumerate(candidates):
            if j in used or c.name not in in_view:
                continue
            if not compatible(s.class_name, s.colour, c.class_name, c.colour, is_a):
                continue
            d = float(np.linalg.norm(np.subtract(c.position, z)))
            if d <= max_distance:
                pairs.append((d, c.name, i, j))
    pairs.sort(key=lambda p: (p[0], p[1]))
    for _d, _name, i, j in pairs:
        if out[i] is None and j not in used:
            out[i] = j
            used.add(j)
    return out


_NAME_CHARS = re.compile(r"[^a-z0-9_]+")


def instance_name(class_name: str, colour: str | None, taken: Callable[[str], bool]) -> str:
    """A name for a new instance, from what was seen: ``<colour>_<class>_<k>`` with the
    smallest ``k >= 1`` that ``taken`` does not report (``plate_3`` next to ``plate_1`` and
    ``plate_2``; ``red_cup_1``). Never from the simulator: the robot names what it meets."""
    base = _NAME_CHARS.sub("_", class_name.lower()).strip("_") or "object"
    if colour is not None:
        base = f"{colour}_{base}"
    k = 1
    while taken(f"{base}_{k}"):
        k += 1
    return f"{base}_{k}"


def colour_of_name(name: str) -> str | None:
    """The colour word an instance's name starts with (``red_cup`` -> ``red``), else None.

    The names a person gave the robot's instances (a scenario's beliefs) carry their
    colour as the language does (``green`` of ``green_cup``); memory reads it from there
    when the instance is created with no colour of its own.
    """
    head = name.split("_", 1)[0].lower()
    return head if head in COLOUR_WORDS and "_" in name else None
