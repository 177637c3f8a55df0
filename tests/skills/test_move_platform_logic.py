"""MovePlatformToLandmark's arrival check weighs the base's pose by its uncertainty."""

from __future__ import annotations

from knowledge.memory import RobotMemory
from skills.move_platform import CheckArrival, position_sigma
from tests.skills.recording_robot import RecordingRobot, StateStub

CHECK = {"target": "sideboard", "position_tolerance": 0.05, "yaw_tolerance": 0.087, "settle": 0.2}


class _Relocalizing(RecordingRobot):
    """A robot whose pose is uncertain until it has stood still ``needs`` seconds (scans fix it)."""

    def __init__(self, memory: RobotMemory, needs: float) -> None:
        super().__init__(memory, base=(0.0, 1.3, 1.5708))
        self.needs = needs
        self.base_sigma = (0.04, 0.01, 0.01)

    def wait(self, seconds: float) -> None:
        super().wait(seconds)
        if self.time >= self.needs:
            self.base_sigma = (0.005, 0.005, 0.005)


def test_a_sure_arrival_is_confirmed(fresh_memory: RobotMemory) -> None:
    robot = RecordingRobot(fresh_memory, base=(0.0, 1.3, 1.5708))
    ctx = StateStub("Check", **CHECK, relocalize=2.0)
    assert CheckArrival().act(ctx, robot) == "Arrived"  # type: ignore[arg-type]
    assert robot.names() == ["wait"]  # no relocalizing needed


def test_an_uncertain_pose_is_relocalized_first_then_confirmed(fresh_memory: RobotMemory) -> None:
    robot = _Relocalizing(fresh_memory, needs=1.0)
    assert position_sigma(robot) == 0.04
    ctx = StateStub("Check", **CHECK, relocalize=2.0)
    assert CheckArrival().act(ctx, robot) == "Arrived"  # type: ignore[arg-type]
    assert 1.0 <= robot.time <= 1.5


def test_a_pose_that_stays_uncertain_is_off_target_with_the_reason(fresh_memory: RobotMemory) -> None:
    robot = _Relocalizing(fresh_memory, needs=10.0)
    ctx = StateStub("Check", **CHECK, relocalize=1.0)
    # the estimate stands on the landmark, but 2 sigma is 8 cm against a 5 cm tolerance
    assert CheckArrival().act(ctx, robot) == "OffTarget"  # type: ignore[arg-type]
    assert "does not know where it stands" in ctx.notes[0] and "0.080" in ctx.notes[0]
    assert robot.time <= 1.2 + 1e-9
