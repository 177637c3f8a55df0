"""PlaceObject's choice of spot with the recording robot (no MuJoCo)."""

from __future__ import annotations

from typing import Any

import pytest

from knowledge.memory import RobotMemory
from skills import place
from skills.library import run_skill
from tests.skills.recording_robot import RecordingRobot


@pytest.mark.parametrize("cup", ["red_cup", "green_cup"])
def test_place_on_the_table_keeps_off_the_place_settings(
    fresh_memory: RobotMemory, monkeypatch: pytest.MonkeyPatch, cup: str
) -> None:
    """Asked for the dining table, the spot must make memory say dining_table, not a setting."""
    chosen: list[Any] = []
    act = place.ChoosePlacement.act

    def spy(self: place.ChoosePlacement, ctx: Any, robot: Any) -> str:
        event = act(self, ctx, robot)
        chosen.append(ctx.output.get("position"))
        return event

    monkeypatch.setattr(place.ChoosePlacement, "act", spy)
    robot = RecordingRobot(fresh_memory, visible=(cup,))
    grasp = run_skill(robot, "GraspObject", {"object": cup})
    assert grasp.outcome == "Success"
    robot._base = (0.8, -0.3, -1.5708)  # in front of placesetting_2, facing the table
    run_skill(
        robot, "PlaceObject", {"object": cup, "location": "dining_table", "hand": grasp.outputs["hand"]}
    )
    assert chosen and chosen[0] is not None
    x, y, _ = chosen[0]
    found = fresh_memory.prior.navigation.placement_containing((x, y))
    assert found is not None and found.name == "dining_table", (x, y, found)
