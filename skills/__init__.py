"""The robot skills of taskexec: statechart engine (``skills.statechart``), the robot interface
(``skills.interface``), the skills (``skills.library``) and the OAC executor (``skills.oac``).

Only the light robot-interface types are re-exported here, so that importing a
sub-package (``sim`` imports ``skills.interface``) pulls in nothing else.
"""

from skills.interface import DoorReading, GripperReading, MotionOutcome, RobotInterface

__all__: list[str] = ["DoorReading", "GripperReading", "MotionOutcome", "RobotInterface"]
