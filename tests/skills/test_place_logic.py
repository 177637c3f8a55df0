"""PlaceObject's choice of spot with the recording robot (no MuJoCo)."""

from __future__ import annotations

from typing import Any

import pytest

from knowledge.memory import RobotMemory
from skills import place
from skills.errors import NoPlacementRegion
from skills.library import run_skill
from tests.skills.recording_robot import RecordingRobot, StateStub


def _chosen_positions(monkeypatch: pytest.MonkeyPatch) -> list[Any]:
    """The spots ChoosePlacement chooses from now on, in order (None where it found none)."""
    chosen: list[Any] = []
    act = place.ChoosePlacement.act

    def spy(self: place.ChoosePlacement, ctx: Any, robot: Any) -> str:
        event = act(self, ctx, robot)
        chosen.append(ctx.output.get("position"))
        return event

    monkeypatch.setattr(place.ChoosePlacement, "act", spy)
    return chosen


@pytest.mark.parametrize("cup", ["red_cup", "green_cup"])
def test_place_on_the_table_keeps_off_the_place_settings(
    fresh_memory: RobotMemory, monkeypatch: pytest.MonkeyPatch, cup: str
) -> None:
    """Asked for the dining table, the spot must make memory say dining_table, not a setting."""
    chosen = _chosen_positions(monkeypatch)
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


@pytest.mark.parametrize("cup", ["red_cup", "green_cup"])
def test_place_on_the_table_keeps_a_gap_to_the_place_settings(
    fresh_memory: RobotMemory, monkeypatch: pytest.MonkeyPatch, cup: str
) -> None:
    """From the table's landmark, where the hand's work point lies beside a place setting, the
    spot keeps the profile's ``subregion_gap`` (6 cm) from both settings: set down 5 cm from
    one, the bowl ended 3 cm farther, inside it, and was never "on the dining table"."""
    chosen = _chosen_positions(monkeypatch)
    robot = RecordingRobot(fresh_memory, visible=(cup,))
    grasp = run_skill(robot, "GraspObject", {"object": cup})
    assert grasp.outcome == "Success"
    robot._base = (0.5, -0.15, -1.5708)  # the dining table's landmark
    run_skill(
        robot, "PlaceObject", {"object": cup, "location": "dining_table", "hand": grasp.outputs["hand"]}
    )
    assert chosen and chosen[0] is not None
    x, y, _ = chosen[0]
    nav = fresh_memory.prior.navigation
    for name in ("placesetting_1", "placesetting_2"):
        region = nav.node(name).region
        assert region is not None
        for dx, dy in ((0.059, 0.0), (-0.059, 0.0), (0.0, 0.059), (0.0, -0.059)):
            assert not region.contains((x + dx, y + dy, region.center[2])), (name, x, y)


BOWL = (-0.17, 1.93, 0.96)  #: the salad bowl at the sideboard's front edge


def _place_cup_in_front_of_the_bowl(memory: RobotMemory) -> None:
    """Grasp green_cup, stand straight in front of a bowl at the sideboard's front, place it there."""
    import numpy as np

    from knowledge.geometry import Pose

    memory.working.remove_object("salad_bowl")
    memory.working.add_object("salad_bowl", "bowl", Pose.make(BOWL), np.eye(3) * 1e-4, existence=1.0)
    robot = RecordingRobot(memory, visible=("green_cup",))
    grasp = run_skill(robot, "GraspObject", {"object": "green_cup"})
    assert grasp.outcome == "Success"
    robot._base = (BOWL[0], 1.3, 1.5708)
    run_skill(
        robot, "PlaceObject", {"object": "green_cup", "location": "sideboard", "hand": grasp.outputs["hand"]}
    )


def test_place_keeps_the_arm_off_a_taller_neighbour_and_lifts_over_it(
    fresh_memory: RobotMemory, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A bowl at the sideboard's front: no spot right behind it (the palm and forearm would
    come down on its rim), and the held cup is carried in at least the profile's height."""
    chosen: list[dict[str, Any]] = []
    act = place.ChoosePlacement.act

    def spy(self: place.ChoosePlacement, ctx: Any, robot: Any) -> str:
        event = act(self, ctx, robot)
        chosen.append(dict(ctx.output))
        return event

    monkeypatch.setattr(place.ChoosePlacement, "act", spy)
    _place_cup_in_front_of_the_bowl(fresh_memory)
    assert chosen and chosen[0].get("position") is not None
    x, y, _ = chosen[0]["position"]
    behind_bowl = 0.0 < y - BOWL[1] < 0.3 + 0.12 and abs(x - BOWL[0]) < 0.08 + 0.12
    assert not behind_bowl, (x, y)
    assert chosen[0]["up"] >= 0.1
    assert chosen[0]["lift"] >= 0.0


def test_the_arm_corridor_decides_the_spot(
    fresh_memory: RobotMemory, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Without the corridor the nearest spot is right behind the bowl (so the test above
    discriminates): the same request with the corridor switched off chooses it."""
    chosen: list[Any] = []
    act = place.ChoosePlacement.act

    class NoCorridor:
        """The state's context with the corridor switched off (arm_reach < 0)."""

        def __init__(self, ctx: Any) -> None:
            self._ctx = ctx
            self.input = {**ctx.input, "arm_reach": -1.0}

        def __getattr__(self, name: str) -> Any:
            return getattr(self._ctx, name)

    def spy(self: place.ChoosePlacement, ctx: Any, robot: Any) -> str:
        event = act(self, NoCorridor(ctx), robot)
        chosen.append(ctx.output.get("position"))
        return event

    monkeypatch.setattr(place.ChoosePlacement, "act", spy)
    _place_cup_in_front_of_the_bowl(fresh_memory)
    x, y, _ = chosen[0]
    assert 0.0 < y - BOWL[1] < 0.42 and abs(x - BOWL[0]) < 0.2, (x, y)


WHISK_BOWL = (2.12, 2.1, 0.96)  #: the salad bowl 20 cm beyond the right hand's work point


def _whisk_spots(memory: RobotMemory, monkeypatch: pytest.MonkeyPatch, lengthwise: bool) -> list[Any]:
    """Grasp the lying whisk, stand at the counter facing it, place it; the chosen spots."""
    import numpy as np

    from knowledge.geometry import Pose

    chosen = _chosen_positions(monkeypatch)
    if not lengthwise:
        monkeypatch.setattr(place, "footprint", lambda robot, name: None)
    memory.working.remove_object("salad_bowl")
    memory.working.add_object("salad_bowl", "bowl", Pose.make(WHISK_BOWL), np.eye(3) * 1e-4, existence=1.0)
    robot = RecordingRobot(memory, visible=("whisk",), base=(2.4, 1.4, 1.5708))
    grasp = run_skill(robot, "GraspObject", {"object": "whisk"})
    assert grasp.outcome == "Success"
    robot._base = (2.0, 1.3, 1.5708)  # at the counter, facing it (+y)
    run_skill(robot, "PlaceObject", {"object": "whisk", "location": "counter", "hand": grasp.outputs["hand"]})
    return chosen


def test_a_lying_whisk_is_set_down_with_its_whole_length_clear_of_the_bowl(
    fresh_memory: RobotMemory, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Its 28 cm run along the robot's heading: the spot keeps the far end off the bowl's
    rim and the near end on the counter (after stirring, a whisk set down by the rule on
    its centre alone lay on the rim, past the counter's edge)."""
    import math

    chosen = _whisk_spots(fresh_memory, monkeypatch, lengthwise=True)
    assert chosen and chosen[0] is not None
    x, y, _ = chosen[0]
    counter = fresh_memory.prior.navigation.node("counter").region
    assert counter is not None
    assert y - 0.14 >= counter.center[1] - counter.half_extents[1]  # the near end on the counter
    # the spine (the axis 11 cm each way) 3 cm + 12 cm (the bowl's half-width) from the bowl
    nearest_y = min(max(WHISK_BOWL[1], y - 0.11), y + 0.11)
    assert math.hypot(WHISK_BOWL[0] - x, WHISK_BOWL[1] - nearest_y) >= 0.03 + 0.12


def test_without_the_lengthwise_rule_the_nearest_spot_puts_the_whisk_on_the_rim(
    fresh_memory: RobotMemory, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The set-up above discriminates: by the centre rule alone the spot is one whose far end
    reaches over the bowl's rim."""
    import math

    chosen = _whisk_spots(fresh_memory, monkeypatch, lengthwise=False)
    x, y, _ = chosen[0]
    nearest_y = min(max(WHISK_BOWL[1], y - 0.11), y + 0.11)
    assert math.hypot(WHISK_BOWL[0] - x, WHISK_BOWL[1] - nearest_y) < 0.03 + 0.12


def test_spots_the_base_cannot_step_near_enough_to_come_after_those_it_can(
    fresh_memory: RobotMemory, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A piece of furniture 5 cm ahead of the base (the map says so) leaves no step forward:
    the free spots behind a row of cups on the sideboard are then out of reach, and the
    bowl goes to a spot in the front row beside the cups, farther from the hand but one the
    base can shift sideways to. Without the rule the nearest, deep spot is chosen."""
    import numpy as np

    from knowledge.geometry import Pose
    from skills.states import motion

    working = fresh_memory.working
    for o in list(working.objects()):
        if o.name != "salad_bowl" and o.attached_to is None and abs(o.pose.position[1] - 2.1) < 0.4:
            working.remove_object(o.name)  # a bare sideboard but for the row below
    for i, x in enumerate(np.arange(-0.3, 0.31, 0.1)):
        working.add_object(f"row_cup_{i}", "cup", Pose.make((float(x), 2.0, 0.95)), np.eye(3) * 1e-4)
    robot = RecordingRobot(fresh_memory)  # at the sideboard, facing it
    robot._hand_quat["left_hand"] = (0.7071068, 0.0, 0.7071068, 0.0)  # pointing down: held by the rim
    wall = [((0.0, 1.3 + 0.25 + 0.05 + 0.1), 0.0, (2.0, 0.1))]  # its near face 5 cm ahead of the base
    monkeypatch.setattr(motion, "map_footprints", lambda robot: wall)
    spots = []
    for rule in (True, False):
        if not rule:
            monkeypatch.setattr(place, "base_can_reach", lambda robot, inputs, advance, shift: True)
        chosen = _chosen_positions(monkeypatch)
        if working.object("salad_bowl").attached_to != "left_hand":
            working.attach("salad_bowl", "left_hand", working.time)
        robot.hold("left_hand")
        robot._base = (0.0, 1.3, 1.5708)
        res = run_skill(
            robot, "PlaceObject", {"object": "salad_bowl", "location": "sideboard", "hand": "left_hand"}
        )
        assert chosen and chosen[0] is not None, (res.outcome, res.reason, res.error)
        spots.append(chosen[0])
        monkeypatch.setattr(place.ChoosePlacement, "act", place.ChoosePlacement.__dict__["act"])
    (x_rule, y_rule, _), (x_nearest, y_nearest, _) = spots
    assert abs(x_nearest) < 0.2 and y_nearest > 2.15  # behind the row: a step forward needed
    assert abs(x_rule) > 0.4 and y_rule < 2.0  # in the front row, beside the cups


def test_a_location_without_a_placement_region_is_named_with_the_places_that_have_one(
    fresh_memory: RobotMemory,
) -> None:
    ctx = StateStub("Choose", object="green_cup", location="fridge", hand="left_hand")
    with pytest.raises(NoPlacementRegion, match=r"'fridge' has no placement region; it is a landmark.*shelf"):
        place.ChoosePlacement().act(ctx, RecordingRobot(fresh_memory))  # type: ignore[arg-type]
