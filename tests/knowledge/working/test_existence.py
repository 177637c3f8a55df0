"""Existence certainty: rise when seen, decay when expected but missing, lost (kept) below a threshold."""

from __future__ import annotations

import math

from hypothesis import given
from hypothesis import strategies as st

from knowledge.geometry import Pose
from knowledge.working import MemoryChange, WorkingMemory, WorkingMemoryConfig
from knowledge.working.existence import after_missed, after_seen, is_lost
from knowledge.working.instances import Track

unit = st.floats(0.0, 1.0)
positive_unit = st.floats(1e-6, 1.0)


@given(unit, positive_unit, positive_unit)
def test_sighting_raises_certainty_within_bounds(e, c, gain) -> None:
    new = after_seen(e, c, gain)
    assert e <= new <= 1.0
    # strictly higher whenever the increment is representable next to e (a rise of 1e-17
    # on 0.99999 is below the float spacing there and rounds away)
    if gain * c * (1.0 - e) > 2 * math.ulp(e):
        assert new > e


@given(unit, positive_unit)
def test_miss_lowers_certainty_within_bounds(e, decay) -> None:
    new = after_missed(e, decay)
    assert 0.0 <= new <= e
    assert math.isclose(new, e * (1 - decay))


def test_threshold() -> None:
    assert is_lost(0.09, 0.1)
    assert not is_lost(0.1, 0.1)


def test_not_seen_decays_step_by_step_then_marks_lost_and_keeps_it(memory: WorkingMemory) -> None:
    memory.add_object("cup1", "cup", Pose.make((1.0, 0.0, 0.8)))
    changes: list[MemoryChange] = []
    memory.subscribe(changes.append)
    cfg = memory.config
    expected = 1.0
    misses = 0
    t = 0.0
    while misses < 100:  # bounded: a memory that never marks it lost fails, not hangs
        t += 1.0
        misses += 1
        result = memory.not_seen("cup1", t)
        expected *= 1.0 - cfg.existence_decay
        assert result is not None  # never removed by perception: the search decides that
        assert math.isclose(result.existence, expected)
        assert memory.object("cup1").existence == result.existence
        if result.track is Track.LOST:
            break
        assert result.plannable
    assert expected < cfg.lost_threshold
    # lost at the first miss that takes the certainty below the threshold
    assert misses == math.floor(math.log(cfg.lost_threshold) / math.log(1 - cfg.existence_decay)) + 1
    lost = memory.object("cup1")
    assert not lost.plannable
    assert lost.pose.position.tolist() == [1.0, 0.0, 0.8]  # kept where it was believed, for a search
    assert "object_removed" not in [c.kind for c in changes]
    assert sum(c.kind == "object_updated" for c in changes) == misses
    # seen again: found, plannable again
    found = memory.localize("cup1", Pose.make((1.02, 0.0, 0.8)), 0.9, t + 1.0)
    assert found.track is Track.CONFIRMED and found.plannable


def test_thresholds_are_configuration(check_class) -> None:
    config = WorkingMemoryConfig(existence_decay=0.5, lost_threshold=0.5)
    memory = WorkingMemory(check_class, config)
    memory.add_object("cup1", "cup", Pose.make((1.0, 0.0, 0.8)))
    first = memory.not_seen("cup1", 1.0)
    assert first is not None and first.plannable  # 0.5 is not below 0.5
    second = memory.not_seen("cup1", 2.0)
    assert second is not None and second.track is Track.LOST
    assert memory.has_object("cup1")


def test_sighting_restores_certainty(memory: WorkingMemory) -> None:
    memory.add_object("cup1", "cup", Pose.make((1.0, 0.0, 0.8)), existence=0.3)
    obj = memory.localize("cup1", Pose.make((1.0, 0.0, 0.8)), 0.8, 1.0)
    cfg = memory.config
    assert math.isclose(obj.existence, 0.3 + cfg.existence_gain * 0.8 * 0.7)
    missed = memory.not_seen("cup1", 2.0)
    assert missed is not None and missed.existence < obj.existence


def test_localized_hypothesis_counts_as_seen(memory: WorkingMemory) -> None:
    hyp = memory.add_object(
        "corn1", "bowl", Pose.make((3.0, 1.0, 0.9)), existence=0.2, hypothesis_source="common_places"
    )
    assert hyp.is_hypothesis and hyp.last_seen is None
    seen = memory.localize("corn1", Pose.make((3.05, 1.0, 0.9)), 0.9, 4.0)
    assert not seen.is_hypothesis
    assert seen.hypothesis_source is None
    assert seen.last_seen == 4.0


def test_a_lost_holder_keeps_what_it_carries(memory: WorkingMemory) -> None:
    memory.add_object("tray1", "tray", Pose.make((1.0, 0.0, 0.8)))
    memory.add_object("cup1", "cup", Pose.make((1.0, 0.1, 0.85)))
    memory.attach("cup1", "tray1", 0.0)
    for t in range(1, 20):
        tray = memory.not_seen("tray1", float(t))
        assert tray is not None
        if tray.track is Track.LOST:
            break
    assert memory.object("tray1").track is Track.LOST
    assert memory.attached_to("tray1") == ("cup1",)


def test_a_deliberate_look_that_finds_nothing_marks_the_object_lost() -> None:
    """lose(): lost at once (kept, out of plans), found again by the next sighting; a
    tentative instance is dropped instead."""
    from knowledge.geometry import Pose
    from knowledge.working import WorkingMemory
    from knowledge.working.instances import Track

    memory = WorkingMemory(lambda c: c)
    memory.add_object("bowl", "bowl", Pose.make((0.5, 2.1, 0.96)), time=0.0)
    lost = memory.lose("bowl", 1.0)
    assert lost is not None and lost.track is Track.LOST and not lost.plannable
    assert memory.object("bowl").pose.position.tolist() == [0.5, 2.1, 0.96]  # kept where it was
    memory.localize("bowl", Pose.make((0.5, 2.1, 0.96)), 0.9, 2.0)
    assert memory.object("bowl").track is Track.CONFIRMED
    memory.add_object("cup_1", "cup", Pose.make((0.0, 0.0, 0.9)), time=2.0, track=Track.TENTATIVE)
    assert memory.lose("cup_1", 3.0) is None and not memory.has_object("cup_1")
