"""The statecharts taskexec ships, as YAML files in this folder.

``CHART_FILES`` is the catalogue: chart name -> file name. Add a chart by adding its file
here (a test checks that every YAML file directly in this folder is listed, and that
each listed file exists and declares the name it is listed under). Files may live in
subfolders (``"robot/grasp_object.yaml"``).
"""

from __future__ import annotations

from pathlib import Path

from skills.statechart.registry import ChartRegistry

__all__ = ["CHARTS_DIR", "CHART_FILES", "ROBOT_SKILL_PREFIX", "default_registry"]

CHARTS_DIR = Path(__file__).resolve().parent

#: chart name -> file in this folder
CHART_FILES: dict[str, str] = {
    "DemoLoop": "demo_loop.yaml",
    "BringObjectSkeleton": "bring_object_skeleton.yaml",
    "SkillSkeletons": "skill_skeletons.yaml",
    # the robot skills (skills/library.py runs them)
    "CommonStates": "robot/common_states.yaml",
    "MovePlatformToLandmark": "robot/move_platform.yaml",
    "ScanForObject": "robot/scan_for_object.yaml",
    "GraspObject": "robot/grasp_object.yaml",
    "PlaceObject": "robot/place_object.yaml",
    "OpenDoor": "robot/open_door.yaml",
    "CloseDoor": "robot/close_door.yaml",
    "Pour": "robot/pour.yaml",
    "Stir": "robot/stir.yaml",
    "HandOver": "robot/hand_over.yaml",
    "Wipe": "robot/wipe.yaml",
    "OACExecutor": "robot/oac_executor.yaml",
}

#: the robot-skill part of the catalogue
ROBOT_SKILL_PREFIX = "robot/"


def default_registry() -> ChartRegistry:
    """A registry of every chart in ``CHART_FILES``."""
    reg = ChartRegistry()
    for name, file in CHART_FILES.items():
        reg.register(name, CHARTS_DIR / file)
    return reg
