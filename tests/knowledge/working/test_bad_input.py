"""Every bad input raises a specific error naming it, and the memory is unchanged afterwards."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest

from knowledge.errors import (
    DuplicateInstance,
    InvalidCovariance,
    InvalidPose,
    KnowledgeError,
    UnknownClass,
    UnknownEntity,
)
from knowledge.geometry import Pose
from knowledge.working import (
    InvalidAttachment,
    InvalidConfidence,
    InvalidConfig,
    InvalidValue,
    MemoryChange,
    TimeWentBackwards,
    WorkingMemory,
    WorkingMemoryConfig,
    WorkingMemorySnapshot,
)

NAN = float("nan")


def raw_pose(position: tuple[float, ...], orientation: tuple[float, ...] = (1.0, 0.0, 0.0, 0.0)) -> Pose:
    """A pose built without Pose.make's checks, as a careless caller could."""
    return Pose(np.array(position, dtype=float), np.array(orientation, dtype=float))


def _populate(memory: WorkingMemory) -> WorkingMemory:
    memory.add_agent("robot", "robot", Pose.make((0, 0, 0)), hands=("left_hand", "right_hand"))
    memory.add_object("cup1", "cup", Pose.make((1.0, 0.0, 0.8)))
    memory.add_object("tray1", "tray", Pose.make((1.0, 0.5, 0.8)))
    memory.add_object(
        "plate1", "plate", Pose.make((1.2, 0.0, 0.8)), motion_model="attached", attached_to="tray1"
    )
    memory.tell("open", ("fridge",), source="human", time=0.0)
    memory.advance(10.0)
    return memory


def _content(snap: WorkingMemorySnapshot) -> tuple[object, ...]:
    return (snap.time, snap.revision, dict(snap.objects), dict(snap.agents), snap.relations)


P = Pose.make((1.0, 0.0, 0.8))
CASES: list[tuple[str, Callable[[WorkingMemory], object], type[KnowledgeError], str]] = [
    ("unknown class", lambda m: m.add_object("cup2", "cupp", P), UnknownClass, "'cupp'.*did you mean 'cup'"),
    ("NaN position", lambda m: m.add_object("cup2", "cup", raw_pose((NAN, 0, 0))), InvalidPose, "cup2.*NaN"),
    (
        "NaN quaternion",
        lambda m: m.localize("cup1", raw_pose((1, 0, 0), (NAN, 0, 0, 1)), 0.9, 11.0),
        InvalidPose,
        "cup1.*NaN",
    ),
    (
        "non-unit quaternion",
        lambda m: m.localize("cup1", raw_pose((1, 0, 0), (1, 1, 0, 0)), 0.9, 11.0),
        InvalidPose,
        "cup1.*norm 1.41",
    ),
    (
        "not a pose",
        lambda m: m.localize("cup1", (1, 0, 0), 0.9, 11.0),  # type: ignore[arg-type]
        InvalidPose,
        "Pose",
    ),
    (
        "non-PD covariance",
        lambda m: m.add_object("cup2", "cup", P, np.diag([1.0, -1.0, 1.0])),
        InvalidCovariance,
        "cup2.*positive definite",
    ),
    (
        "asymmetric covariance",
        lambda m: m.add_object("cup2", "cup", P, [[1, 0.5, 0], [0, 1, 0], [0, 0, 1]]),
        InvalidCovariance,
        "cup2.*symmetric",
    ),
    (
        "duplicate object",
        lambda m: m.add_object("cup1", "cup", P),
        DuplicateInstance,
        "'cup1' already exists",
    ),
    (
        "object named like a hand",
        lambda m: m.add_object("left_hand", "cup", P),
        DuplicateInstance,
        "left_hand",
    ),
    ("duplicate agent", lambda m: m.add_agent("robot", "robot", P), DuplicateInstance, "'robot'"),
    (
        "hand named like an object",
        lambda m: m.add_agent("h", "human", P, hands=("cup1",)),
        DuplicateInstance,
        "cup1",
    ),
    (
        "unknown instance",
        lambda m: m.localize("cup_1", P, 0.9, 11.0),
        UnknownEntity,
        "'cup_1'.*did you mean 'cup1'",
    ),
    ("unknown in not_seen", lambda m: m.not_seen("cupX", 11.0), UnknownEntity, "cupX"),
    ("unknown in remove", lambda m: m.remove_object("plat1"), UnknownEntity, "did you mean 'plate1'"),
    ("unknown agent", lambda m: m.set_agent_pose("robto", P, 11.0), UnknownEntity, "did you mean 'robot'"),
    ("unknown hand", lambda m: m.set_hand_pose("robot", "left", P, 11.0), UnknownEntity, "'left'.*left_hand"),
    (
        "unknown holder",
        lambda m: m.attach("cup1", "left_hnd", 11.0),
        UnknownEntity,
        "did you mean 'left_hand'",
    ),
    (
        "confidence 0",
        lambda m: m.localize("cup1", P, 0.0, 11.0),
        InvalidConfidence,
        r"confidence 0.0.*\(0, 1\]",
    ),
    ("confidence > 1", lambda m: m.localize("cup1", P, 1.5, 11.0), InvalidConfidence, "1.5"),
    ("confidence NaN", lambda m: m.localize("cup1", P, NAN, 11.0), InvalidConfidence, "nan"),
    ("confidence bool", lambda m: m.localize("cup1", P, True, 11.0), InvalidConfidence, "True"),
    ("time backwards: localize", lambda m: m.localize("cup1", P, 0.9, 5.0), TimeWentBackwards, "5.0.*10.0"),
    ("time backwards: add", lambda m: m.add_object("cup2", "cup", P, time=1.0), TimeWentBackwards, "cup2"),
    ("time backwards: advance", lambda m: m.advance(9.0), TimeWentBackwards, "9.0"),
    ("time backwards: not_seen", lambda m: m.not_seen("cup1", 9.0), TimeWentBackwards, "cup1"),
    (
        "time backwards: tell",
        lambda m: m.tell("on", ("cup1", "t"), source="h", time=1.0),
        TimeWentBackwards,
        "on",
    ),
    ("time NaN", lambda m: m.advance(NAN), InvalidValue, "nan"),
    (
        "existence > 1",
        lambda m: m.add_object("cup2", "cup", P, existence=1.5),
        InvalidValue,
        "existence.*1.5",
    ),
    ("negative priority", lambda m: m.add_object("cup2", "cup", P, priority=-1.0), InvalidValue, "priority"),
    (
        "unknown motion model",
        lambda m: m.add_object("cup2", "cup", P, motion_model="flying"),
        InvalidValue,
        "flying",
    ),
    (
        "static with holder",
        lambda m: m.add_object("cup2", "cup", P, attached_to="left_hand"),
        InvalidAttachment,
        "static",
    ),
    (
        "attached without holder",
        lambda m: m.add_object("cup2", "cup", P, motion_model="attached"),
        InvalidAttachment,
        "holder",
    ),
    (
        "last_seen in the future",
        lambda m: m.add_object("cup2", "cup", P, last_seen=20.0),
        InvalidValue,
        "last_seen",
    ),
    ("attach to itself", lambda m: m.attach("cup1", "cup1", 11.0), InvalidAttachment, "itself"),
    (
        "attachment cycle",
        lambda m: m.attach("tray1", "plate1", 11.0),
        InvalidAttachment,
        "attached to 'tray1'",
    ),
    ("detach a static object", lambda m: m.detach("cup1", P, 11.0), InvalidAttachment, "not attached"),
    ("bad agent kind", lambda m: m.add_agent("dog", "dog", P), InvalidValue, "'dog'.*'robot', 'human'"),
    ("hands as a string", lambda m: m.add_agent("h", "human", P, hands="hand"), InvalidValue, "string"),
    ("NaN joint", lambda m: m.set_joint_state("robot", {"j1": NAN}, 11.0), InvalidValue, "j1"),
    ("args as a string", lambda m: m.tell("open", "fridge", source="h", time=11.0), InvalidValue, "'fridge'"),
    (
        "non-bool value",
        lambda m: m.tell("open", ("door",), "yes", source="h", time=11.0),  # type: ignore[arg-type]
        InvalidValue,
        "yes",
    ),
    ("empty source", lambda m: m.tell("open", ("door",), source="", time=11.0), InvalidValue, "source"),
    (
        "negative estimate",
        lambda m: m.tell("contains", ("bowl", "corn"), source="h", time=11.0, estimate=-1.0),
        InvalidValue,
        "estimate -1.0",
    ),
    (
        "confidence over 1",
        lambda m: m.tell("contains", ("bowl", "corn"), source="h", time=11.0, confidence=1.5),
        InvalidConfidence,
        "1.5",
    ),
    ("bad predicate", lambda m: m.tell("is open", ("door",), source="h", time=11.0), InvalidValue, "is open"),
    ("retract unknown", lambda m: m.retract("open", ("fridg",)), UnknownEntity, r"open\(fridge\)"),
    ("empty name", lambda m: m.add_object("", "cup", P), InvalidValue, "name"),
]


@pytest.mark.parametrize(("case", "call", "error", "message"), CASES, ids=[c[0] for c in CASES])
def test_bad_input_is_rejected_and_memory_unchanged(
    memory: WorkingMemory,
    case: str,
    call: Callable[[WorkingMemory], object],
    error: type[KnowledgeError],
    message: str,
) -> None:
    _populate(memory)
    changes: list[MemoryChange] = []
    memory.subscribe(changes.append)
    before = memory.snapshot()
    content = _content(before)
    with pytest.raises(error, match=message):
        call(memory)
    after = memory.snapshot()
    assert _content(after) == content
    assert after.time == memory.time == 10.0
    assert changes == []
    assert memory.attached_to("tray1") == ("plate1",)


def test_every_error_is_a_knowledge_error() -> None:
    for _case, _call, error, _message in CASES:
        assert issubclass(error, KnowledgeError)


@pytest.mark.parametrize(
    "kwargs",
    [
        {"static_process_noise": -1.0},
        {"measurement_std": 0.0},
        {"initial_position_std": float("nan")},
        {"existence_decay": 0.0},
        {"existence_gain": 1.5},
        {"lost_threshold": 1.0},
        {"association_gate": 0.0},
        {"association_move_std": -0.01},
        {"confirm_hits": 4, "confirm_looks": 3},
        {"confirm_hits": 0},
        {"new_existence": 0.0},
        {"max_position_variance": float("inf")},
        {"late_tolerance": -0.1},
    ],
)
def test_bad_configuration_is_rejected(kwargs: dict[str, float]) -> None:
    name = next(iter(kwargs))
    with pytest.raises(InvalidConfig, match=name):
        WorkingMemoryConfig(**kwargs)


def test_memory_still_works_after_rejections(memory: WorkingMemory) -> None:
    _populate(memory)
    for _case, call, error, _message in CASES:
        with pytest.raises(error):
            call(memory)
    obj = memory.localize("cup1", Pose.make((1.01, 0.0, 0.8)), 0.9, 11.0)
    assert obj.last_seen == 11.0


def test_late_tolerance_accepts_slightly_late_updates(check_class) -> None:
    memory = WorkingMemory(check_class, WorkingMemoryConfig(late_tolerance=0.5))
    memory.add_object("cup1", "cup", P)
    memory.advance(10.0)
    late = memory.localize("cup1", Pose.make((1.01, 0.0, 0.8)), 0.9, 9.7)
    assert late.last_seen == 10.0 and memory.time == 10.0
    before = _content(memory.snapshot())
    with pytest.raises(TimeWentBackwards, match=r"9\.4"):
        memory.localize("cup1", P, 0.9, 9.4)
    assert _content(memory.snapshot()) == before
