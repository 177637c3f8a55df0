"""Data association: gated nearest neighbour on the Mahalanobis distance, class- and colour-
compatible; new detections become tentative instances named by class, confirmed k of n."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from knowledge.geometry import Pose
from knowledge.working import InvalidValue, WorkingMemory, WorkingMemoryConfig
from knowledge.working.association import (
    Candidate,
    Sighting,
    associate,
    colour_of_name,
    compatible,
    instance_name,
)
from knowledge.working.fusion import sym_isotropic
from knowledge.working.instances import Track

#: cup is a kind of container; plate and bowl are siblings (both dishes)
PARENTS = {"cup": "container", "bowl": "dish", "plate": "dish", "container": "thing", "dish": "thing"}


def is_a(name: str, ancestor: str) -> bool:
    while True:
        if name == ancestor:
            return True
        if name not in PARENTS:
            return False
        name = PARENTS[name]


def sighting(
    cls: str, xyz: tuple[float, float, float], colour: str | None = None, std: float = 0.01
) -> Sighting:
    return Sighting(cls, Pose.make(xyz), np.eye(3) * std**2, 0.9, colour)


def candidate(name: str, cls: str, xyz: tuple[float, float, float], colour: str | None = None) -> Candidate:
    return Candidate(name, cls, colour, xyz, sym_isotropic(0.01**2))


CLASSES = ("cup", "plate", "bowl")
GATE, MOVE = 16.0, 0.05**2

# well-separated objects: on a 1 m grid, each seen within 3 cm of where it is believed
cells = st.lists(st.tuples(st.integers(0, 5), st.integers(0, 5)), min_size=1, max_size=8, unique=True)


@st.composite
def scenes(draw: st.DrawFn) -> tuple[list[Candidate], list[Sighting], list[int]]:
    spots = draw(cells)
    cands, sights, truth = [], [], []
    for k, (i, j) in enumerate(spots):
        cls = draw(st.sampled_from(CLASSES))
        colour = draw(st.sampled_from((None, "red", "green")))
        cands.append(candidate(f"o{k}", cls, (float(i), float(j), 0.8), colour))
        dx, dy, dz = (draw(st.floats(-0.03, 0.03)) for _ in range(3))
        sights.append(sighting(cls, (i + dx, j + dy, 0.8 + dz), colour))
        truth.append(k)
    return cands, sights, truth


@settings(max_examples=60, deadline=None)
@given(scenes(), st.randoms(use_true_random=False))
def test_association_is_invariant_to_detection_order_for_well_separated_objects(scene, rnd) -> None:  # type: ignore[no-untyped-def]
    cands, sights, truth = scene
    order = list(range(len(sights)))
    rnd.shuffle(order)
    straight = associate(sights, cands, gate=GATE, move_variance=MOVE, is_a=is_a)
    shuffled = associate([sights[k] for k in order], cands, gate=GATE, move_variance=MOVE, is_a=is_a)
    assert straight == truth
    assert [shuffled[order.index(k)] for k in range(len(sights))] == straight


@settings(max_examples=60, deadline=None)
@given(
    st.sampled_from(CLASSES),
    st.floats(-0.1, 0.1),
    st.floats(-0.1, 0.1),
    st.lists(st.sampled_from(CLASSES), max_size=4),
)
def test_a_detection_inside_the_gate_of_exactly_one_compatible_instance_goes_to_it(  # type: ignore[no-untyped-def]
    cls, dx, dy, others
) -> None:
    """Incompatible instances right next to it, and compatible ones far off, do not matter."""
    cands = [candidate("target", cls, (1.0, 1.0, 0.8))]
    for k, other in enumerate(others):
        if compatible(cls, None, other, None, is_a):
            cands.append(candidate(f"far{k}", other, (5.0 + k, 1.0, 0.8)))  # out of the gate
        else:
            cands.append(candidate(f"near{k}", other, (1.0 + dx / 2, 1.0, 0.8)))
    s = sighting(cls, (1.0 + dx, 1.0 + dy, 0.8))
    for rotation in range(len(cands)):  # wherever it sits in the list
        rotated = cands[rotation:] + cands[:rotation]
        j = associate([s], rotated, gate=GATE, move_variance=MOVE, is_a=is_a)[0]
        assert j is not None and rotated[j].name == "target"


@settings(max_examples=80, deadline=None)
@given(
    st.sampled_from((*CLASSES, "container", "dish")),
    st.sampled_from((*CLASSES, "container", "dish")),
    st.sampled_from((None, "red", "green")),
    st.sampled_from((None, "red", "green")),
)
def test_incompatible_classes_or_colours_never_associate(a, b, colour_a, colour_b) -> None:  # type: ignore[no-untyped-def]
    s = sighting(a, (1.0, 1.0, 0.8), colour_a)
    got = associate(
        [s], [candidate("x", b, (1.0, 1.0, 0.8), colour_b)], gate=GATE, move_variance=MOVE, is_a=is_a
    )
    chain = is_a(a, b) or is_a(b, a)
    colours_agree = colour_a is None or colour_b is None or colour_a == colour_b
    assert (got[0] == 0) == (chain and colours_agree)


def test_compatibility_follows_the_is_a_chain_both_ways_but_not_siblings() -> None:
    assert compatible("cup", None, "container", None, is_a)  # the recognizer is more specific
    assert compatible("container", None, "cup", None, is_a)  # ... or less
    assert not compatible("plate", None, "bowl", None, is_a)  # siblings: a bowl is no plate
    assert not compatible("cup", "red", "cup", "green", is_a)
    assert compatible("cup", "red", "cup", None, is_a)


def test_each_instance_takes_at_most_one_detection_of_a_look() -> None:
    cands = [candidate("plate_1", "plate", (0.0, 0.0, 0.8))]
    near, nearer = sighting("plate", (0.06, 0.0, 0.8)), sighting("plate", (0.02, 0.0, 0.8))
    assert associate([near, nearer], cands, gate=GATE, move_variance=MOVE, is_a=is_a) == [None, 0]


def test_the_gate_admits_a_10_cm_move_and_rejects_half_a_metre() -> None:
    cands = [candidate("cup_1", "cup", (0.0, 0.0, 0.8))]
    assert associate([sighting("cup", (0.1, 0.0, 0.8))], cands, gate=GATE, move_variance=MOVE, is_a=is_a) == [
        0
    ]
    assert associate([sighting("cup", (0.5, 0.0, 0.8))], cands, gate=GATE, move_variance=MOVE, is_a=is_a) == [
        None
    ]


def test_names_come_from_class_and_colour() -> None:
    taken = {"plate_1", "plate_2", "red_cup_1"}
    assert instance_name("plate", None, taken.__contains__) == "plate_3"
    assert instance_name("cup", "red", taken.__contains__) == "red_cup_2"
    assert instance_name("can_of_corn", None, taken.__contains__) == "can_of_corn_1"
    assert colour_of_name("green_cup") == "green"
    assert colour_of_name("plate_1") is None
    assert colour_of_name("red") is None


def test_bad_sightings_are_rejected_by_name() -> None:
    with pytest.raises(InvalidValue, match="colour 'mauve'"):
        Sighting("cup", Pose.make((0, 0, 0)), np.eye(3) * 1e-4, 0.9, "mauve")
    with pytest.raises(InvalidValue, match="not one of"):
        WorkingMemory(lambda c: c).add_object("c", "cup", Pose.make((0, 0, 0)), track="maybe")
    memory = WorkingMemory(lambda c: c)
    with pytest.raises(InvalidValue, match="is no knowledge"):
        memory.observe([("cup", (0, 0, 0))], 1.0)  # type: ignore[list-item]


# -- through the working memory ------------------------------------------------------------


def _memory(**config: float) -> WorkingMemory:
    return WorkingMemory(lambda c: c, WorkingMemoryConfig(**config), is_a=is_a)  # type: ignore[arg-type]


def test_two_identical_plates_stay_two_instances_and_keep_their_names() -> None:
    memory = _memory()
    memory.add_object("plate_1", "plate", Pose.make((0.0, 0.0, 0.76)), np.eye(3) * 0.02**2, time=0.0)
    memory.add_object("plate_2", "plate", Pose.make((0.35, 0.0, 0.76)), np.eye(3) * 0.02**2, time=0.0)
    for k in range(10):
        t = 0.1 * (k + 1)
        got = memory.observe(
            [sighting("plate", (0.36, 0.01, 0.76)), sighting("plate", (0.01, -0.01, 0.76))], t
        )
        assert got == ("plate_2", "plate_1")
    assert {o.name for o in memory.objects()} == {"plate_1", "plate_2"}
    assert np.allclose(memory.object("plate_2").pose.position, (0.36, 0.01, 0.76), atol=0.005)


def test_a_new_object_enters_plans_only_after_k_of_n_looks() -> None:
    memory = _memory(confirm_hits=2, confirm_looks=3)
    (name,) = memory.observe([sighting("cup", (1.0, 0.0, 0.8), "red")], 1.0)
    assert name == "red_cup_1"
    new = memory.object(name)
    assert new.track is Track.TENTATIVE and not new.plannable and new.colour == "red"
    memory.observe([sighting("cup", (1.005, 0.0, 0.8), "red")], 1.1)
    assert memory.object(name).track is Track.CONFIRMED and memory.object(name).plannable


def test_a_ghost_seen_once_never_enters_plans_and_is_dropped() -> None:
    memory = _memory(confirm_hits=2, confirm_looks=3)
    (ghost,) = memory.observe([sighting("bowl", (2.0, 0.0, 0.8))], 1.0)
    assert not memory.object(ghost).plannable
    assert memory.not_seen(ghost, 1.1) is not None  # one miss: 1 hit + 1 look left can still make 2
    assert not memory.object(ghost).plannable
    assert memory.not_seen(ghost, 1.2) is None  # no longer reachable: dropped
    assert not memory.has_object(ghost)


def test_a_tentative_instance_the_camera_turned_away_from_times_out() -> None:
    memory = _memory(tentative_timeout=2.0)
    (ghost,) = memory.observe([sighting("bowl", (2.0, 0.0, 0.8))], 1.0)
    memory.observe([], 2.5)
    assert memory.has_object(ghost)
    memory.observe([], 3.5)
    assert not memory.has_object(ghost)


def test_a_lost_instance_is_found_again_by_a_sighting() -> None:
    memory = _memory(existence_decay=0.9)
    memory.add_object(
        "green_cup", "cup", Pose.make((0.0, 0.0, 0.8)), np.eye(3) * 0.02**2, existence=0.5, time=0.0
    )
    assert memory.object("green_cup").colour == "green"  # from its name
    lost = memory.not_seen("green_cup", 1.0)
    assert lost is not None and lost.track is Track.LOST
    assert memory.observe([sighting("cup", (0.03, 0.0, 0.8), "green")], 2.0) == ("green_cup",)
    assert memory.object("green_cup").plannable
    # a red cup at the same spot is another object
    assert memory.observe([sighting("cup", (0.0, 0.0, 0.8), "red")], 2.1) == ("red_cup_1",)


def test_a_cup_moved_while_unseen_is_reidentified_only_where_the_camera_looks() -> None:
    """Out of the gate (carried 60 cm while the robot looked away): the same cup if memory's
    spot for it is in the image and a cup of its colour is seen, else something new."""
    for in_view, expected in ((("red_cup",), "red_cup"), ((), "red_cup_1")):
        memory = _memory()
        memory.add_object("red_cup", "cup", Pose.make((0.0, 0.0, 0.8)), np.eye(3) * 0.01**2, time=0.0)
        memory.localize("red_cup", Pose.make((0.0, 0.0, 0.8)), 0.9, 0.1)
        moved = sighting("cup", (0.6, 0.0, 0.8), "red")
        assert memory.observe([moved], 2.0, in_view=in_view) == (expected,)
    memory = _memory()  # seen a moment ago: not moved far unseen, so a cup there is another
    memory.add_object("red_cup", "cup", Pose.make((0.0, 0.0, 0.8)), np.eye(3) * 0.01**2, time=0.0)
    memory.localize("red_cup", Pose.make((0.0, 0.0, 0.8)), 0.9, 1.9)
    assert memory.observe([sighting("cup", (0.6, 0.0, 0.8), "red")], 2.0, in_view=("red_cup",)) == (
        "red_cup_1",
    )
    memory = _memory()
    memory.add_object("red_cup", "cup", Pose.make((0.0, 0.0, 0.8)), np.eye(3) * 0.01**2, time=0.0)
    green = sighting("cup", (0.6, 0.0, 0.8), "green")  # another colour: another cup
    far = sighting("cup", (1.6, 0.0, 0.8), "red")  # beyond reidentify_distance
    assert memory.observe([green, far], 2.0, in_view=("red_cup",)) == ("green_cup_1", "red_cup_1")


@settings(max_examples=40, deadline=None)
@given(scenes(), st.randoms(use_true_random=False))
def test_reidentification_never_takes_an_instance_a_gate_took(scene, rnd) -> None:  # type: ignore[no-untyped-def]
    from knowledge.working.association import reidentify

    cands, sights, truth = scene
    extra = sighting("cup", (9.0, 9.0, 0.8))  # far from everything: no gate takes it
    first = associate([*sights, extra], cands, gate=GATE, move_variance=MOVE, is_a=is_a)
    names = [c.name for c in cands]
    second = reidentify([*sights, extra], cands, first, names, max_distance=100.0, is_a=is_a)
    assert second[: len(sights)] == first[: len(sights)] == truth  # kept as the gate made them
    assert second[-1] is None  # every instance is taken already


def test_a_doubtful_detection_gets_no_allowance_for_moves_while_unseen() -> None:
    """A whisk seen well, then unseen for 20 s: a confident whisk 40 cm off is taken as it,
    moved; a ghost there (confidence 0.35) is not, and starts nothing either."""
    for confidence, expected in ((0.9, "whisk"), (0.35, None)):
        memory = _memory()
        memory.add_object("whisk", "cup", Pose.make((2.55, 2.05, 0.93)), np.eye(3) * 0.01**2, time=0.0)
        memory.localize("whisk", Pose.make((2.55, 2.05, 0.93)), 0.9, 0.1)
        seen = Sighting("cup", Pose.make((2.15, 2.05, 0.93)), np.eye(3) * 1e-4, confidence)
        assert memory.observe([seen], 20.1) == (expected,)
        assert {o.name for o in memory.objects()} == {"whisk"}
    memory = _memory()  # a doubtful sighting where the belief is still confirms it
    memory.add_object("whisk", "cup", Pose.make((2.55, 2.05, 0.93)), np.eye(3) * 0.01**2, time=0.0)
    near = Sighting("cup", Pose.make((2.56, 2.05, 0.93)), np.eye(3) * 1e-4, 0.35)
    assert memory.observe([near], 20.1) == ("whisk",)
    # and so does a glimpse 9 cm off (the bowl half hidden by the whisk stirring in it)
    memory = _memory()
    memory.add_object("bowl", "cup", Pose.make((0.0, 2.0, 0.96)), np.eye(3) * 0.01**2, time=0.0)
    glimpse = Sighting("cup", Pose.make((0.0, 2.09, 0.96)), np.eye(3) * 1e-4, 0.35)
    assert memory.observe([glimpse], 0.5) == ("bowl",)


def test_a_confusion_where_an_instance_stands_starts_nothing() -> None:
    """The bowl seen as a plate at half confidence, where the bowl stands and was not seen
    this look: counted as a sighting of the bowl, no plate made; seen far from anything, left out."""
    memory = _memory()
    memory.add_object("bowl", "bowl", Pose.make((0.0, 2.0, 0.96)), np.eye(3) * 0.01**2, time=0.0)
    confused = Sighting("plate", Pose.make((0.005, 2.0, 0.955)), np.eye(3) * 1e-4, 0.4)
    assert memory.observe([confused], 0.5) == ("bowl",)
    far = Sighting("plate", Pose.make((1.0, 0.0, 0.9)), np.eye(3) * 1e-4, 0.4)
    assert memory.observe([far], 0.6) == (None,)
    assert {o.name for o in memory.objects()} == {"bowl"}
    # a confident plate there is a plate (put into the bowl): a new instance
    sure = Sighting("plate", Pose.make((0.005, 2.0, 0.955)), np.eye(3) * 1e-4, 0.9)
    (made,) = memory.observe([sure], 0.7)
    assert made is not None and made.startswith("plate_")


def test_a_tentative_instance_where_a_known_one_stands_is_merged() -> None:
    """A cup sighting outside the gate of its belief (still where the hand was) makes a
    tentative cup; once the belief is seen there too, the two coincide and one remains."""
    memory = _memory()
    memory.add_object("cup", "cup", Pose.make((0.0, 0.0, 0.8)), np.eye(3) * 0.005**2, time=0.0)
    (first,) = memory.observe([sighting("cup", (0.5, 0.0, 0.8))], 0.1)
    assert first != "cup" and memory.object(first).track is Track.TENTATIVE
    memory.localize("cup", Pose.make((0.5, 0.0, 0.8)), 0.9, 0.2, variance=1e-4)
    memory.observe([], 0.3)
    assert not memory.has_object(first) and memory.has_object("cup")
