"""Existence certainty: rise when seen, decay when expected but missing, removal below a threshold."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from knowledge.errors import UnknownEntity
from knowledge.geometry import Pose
from knowledge.working import MemoryChange, WorkingMemory, WorkingMemoryConfig
from knowledge.working.existence import after_missed, after_seen, should_remove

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
    assert should_remove(0.09, 0.1)
    assert not should_remove(0.1, 0.1)


def test_not_seen_decays_step_by_step_then_removes(memory: WorkingMemory) -> None:
    memory.add_object("cup1", "cup", Pose.make((1.0, 0.0, 0.8)))
    changes: list[MemoryChange] = []
    memory.subscribe(changes.append)
    cfg = memory.config
    expected = 1.0
    misses = 0
    t = 0.0
    while True:
        t += 1.0
        misses += 1
        result = memory.not_seen("cup1", t)
        expected *= 1.0 - cfg.existence_decay
        if result is None:
            break
        assert math.isclose(result.existence, expected)
        assert memory.object("cup1").existence == result.existence
    assert expected < cfg.removal_threshold
    # removed at the first miss that takes the certainty below the threshold
    assert misses == math.floor(math.log(cfg.removal_threshold) / math.log(1 - cfg.existence_decay)) + 1
    with pytest.raises(UnknownEntity):
        memory.object("cup1")
    assert [c.kind for c in changes][-1] == "object_removed"
    assert sum(c.kind == "object_updated" for c in changes) == misses - 1


def test_thresholds_are_configuration(check_class) -> None:
    config = WorkingMemoryConfig(existence_decay=0.5, removal_threshold=0.5)
    memory = WorkingMemory(check_class, config)
    memory.add_object("cup1", "cup", Pose.make((1.0, 0.0, 0.8)))
    assert memory.not_seen("cup1", 1.0) is not None  # 0.5 is not below 0.5
    assert memory.not_seen("cup1", 2.0) is None
    assert not memory.has_object("cup1")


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


def test_removing_a_holder_by_decay_detaches_what_it_carries(memory: WorkingMemory) -> None:
    memory.add_object("tray1", "tray", Pose.make((1.0, 0.0, 0.8)))
    memory.add_object("cup1", "cup", Pose.make((1.0, 0.1, 0.85)))
    memory.attach("cup1", "tray1", 0.0)
    for t in range(1, 20):
        if memory.not_seen("tray1", float(t)) is None:
            break
    cup = memory.object("cup1")
    assert cup.attached_to is None
    assert cup.motion_model.value == "static"
    assert memory.attached_to("tray1") == ()
