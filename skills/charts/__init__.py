"""The statecharts taskexec ships, as YAML files in this folder.

``CHART_FILES`` is the catalogue: chart name -> file name. Add a chart by adding its file
here (a test checks that every YAML file directly in this folder is listed, and that
each listed file exists and declares the name it is listed under). Files may live in
subfolders (``"robot/grasp_object.yaml"``).
"""

from __future__ import annotations

from pathlib import Path

from skills.statechart.registry import ChartRegistry

__all__ = ["CHARTS_DIR", "CHART_FILES", "default_registry"]

CHARTS_DIR = Path(__file__).resolve().parent

#: chart name -> file in this folder
CHART_FILES: dict[str, str] = {
    "DemoLoop": "demo_loop.yaml",
    "BringObjectSkeleton": "bring_object_skeleton.yaml",
    "SkillSkeletons": "skill_skeletons.yaml",
}


def default_registry() -> ChartRegistry:
    """A registry of every chart in ``CHART_FILES``."""
    reg = ChartRegistry()
    for name, file in CHART_FILES.items():
        reg.register(name, CHARTS_DIR / file)
    return reg
