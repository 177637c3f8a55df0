"""HandOver's own states with the recording robot (no MuJoCo): where the object is held out,
and what counts as taken."""

from __future__ import annotations

import numpy as np

from knowledge.geometry import Pose
from knowledge.memory import RobotMemory
from skills.handover import HandoverPoint, VerifyHandover, surface_below
from skills.object_shape import lowest_point
from tests.skills.recording_robot import RecordingRobot, StateStub

TABLE_TOP = 0.75  # the dinner scenario's dining table
POINT = {"receiver": "human_hand", "reach": 0.95, "side": 0.15, "height": 1.0}


def _milk_held_by_its_top(memory: RobotMemory, robot: RecordingRobot) -> None:
    """The milk carton (20 cm tall) hanging under the left hand, its top in the fingers."""
    hand = (0.6, -0.5, 1.0)
    robot._hand_pos["left_hand"] = hand
    working = memory.working
    cls = working.object("milk").class_name
    working.remove_object("milk")
    working.add_object("milk", cls, Pose.make((hand[0], hand[1], hand[2] - 0.09)), np.eye(3) * 1e-4)
    working.attach("milk", "left_hand", working.time)


def test_a_tall_object_is_held_out_high_enough_for_a_palm_under_it(fresh_memory: RobotMemory) -> None:
    robot = RecordingRobot(fresh_memory)
    _milk_held_by_its_top(fresh_memory, robot)
    low = lowest_point(robot, "milk")
    assert low is not None and abs(low - (1.0 - 0.09 - 0.10)) < 1e-6
    plain = StateStub("Point", **POINT, hand="left_hand")
    assert HandoverPoint().act(plain, robot) == "Chosen"  # type: ignore[arg-type]
    x, y, z = plain.output["position"]  # type: ignore[misc]
    assert surface_below(robot, x, y, 1.0) == TABLE_TOP  # the offer point lies over the table
    assert z == 1.0  # nothing said of the object: the profile's height
    told = StateStub("Point", **POINT, hand="left_hand", object="milk", clearance=0.08)
    assert HandoverPoint().act(told, robot) == "Chosen"  # type: ignore[arg-type]
    drop = 1.0 - low
    assert np.isclose(told.output["position"][2], TABLE_TOP + drop + 0.08)  # type: ignore[index]


def test_an_object_standing_on_the_table_at_the_offer_point_is_not_taken(fresh_memory: RobotMemory) -> None:
    """Near the offer point and above the floor is not in the person's hand: a carton set
    down on the table beside the hand is there too, at the height the table gives it."""
    offer = (0.65, -0.9, 1.0)
    standing = (0.65, -0.91, TABLE_TOP + 0.10)
    robot = RecordingRobot(fresh_memory, visible=("milk",), positions={"milk": standing})
    robot._holding["left_hand"] = False
    state = StateStub(
        "Verify",
        hand="left_hand",
        object="milk",
        receiver="human_hand",
        position=list(offer),
        look_time=0.5,
        radius=0.15,
        min_height=0.8,
        lost_sigma=0.3,
        stand_margin=0.02,
    )
    assert VerifyHandover().act(state, robot) == "NotTaken"  # type: ignore[arg-type]
    assert "standing on the surface" in " ".join(state.notes)
    # held 5 cm higher, in the person's palm, it is taken
    robot.positions["milk"] = (standing[0], standing[1], standing[2] + 0.05)
    state.notes.clear()
    assert VerifyHandover().act(state, robot) == "Taken"  # type: ignore[arg-type]
    assert fresh_memory.working.object("milk").attached_to == "human_hand"
