"""Small reusable states that several skills are built from.

Each is a leaf state template in ``skills/charts/robot/common_states.yaml`` whose
behaviour lives here: moving joints, moving a hand to a pose, shaping a gripper, visual
servoing, stopping the robot, waiting for a condition, localizing an object and stepping
the base to a work pose. Skills compose them in their charts instead of copying code.
"""

from __future__ import annotations

from skills.states.base import ROBOT_SERVICE, RobotAction, robot_of, vector
from skills.states.gripper import ShapeGripper
from skills.states.motion import (
    BackOffHand,
    MoveHandTo,
    MoveJoints,
    RepositionBase,
    StopRobot,
    StowArms,
    Withdraw,
)
from skills.states.perception import LocalizeObject
from skills.states.servo import VisualServo
from skills.states.wait import WAIT_CONDITIONS, WaitFor

__all__ = [
    "COMMON_BEHAVIOURS",
    "ROBOT_SERVICE",
    "WAIT_CONDITIONS",
    "BackOffHand",
    "LocalizeObject",
    "MoveHandTo",
    "MoveJoints",
    "RepositionBase",
    "RobotAction",
    "ShapeGripper",
    "StopRobot",
    "StowArms",
    "VisualServo",
    "WaitFor",
    "Withdraw",
    "robot_of",
    "vector",
]

#: behaviour name (as charts write it) -> class
COMMON_BEHAVIOURS = {
    "BackOffHand": BackOffHand,
    "ShapeGripper": ShapeGripper,
    "MoveHandTo": MoveHandTo,
    "MoveJoints": MoveJoints,
    "RepositionBase": RepositionBase,
    "StopRobot": StopRobot,
    "StowArms": StowArms,
    "Withdraw": Withdraw,
    "LocalizeObject": LocalizeObject,
    "VisualServo": VisualServo,
    "WaitFor": WaitFor,
}
