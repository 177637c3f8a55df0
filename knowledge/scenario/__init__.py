"""Scenario files: the world for the simulator and, apart from it, the robot's initial beliefs."""

from knowledge.scenario.loader import load_scenario, load_scenario_text, scenario_path, shipped_scenarios
from knowledge.scenario.model import (
    AgentSpec,
    BeliefObject,
    BeliefSpec,
    DoorSpec,
    FurnitureSpec,
    LocationSpec,
    ObjectSpec,
    ObservationSpec,
    RelationSpec,
    Scenario,
    Source,
    SurfaceSpec,
    WorldSpec,
)

__all__ = [
    "AgentSpec",
    "BeliefObject",
    "BeliefSpec",
    "DoorSpec",
    "FurnitureSpec",
    "LocationSpec",
    "ObjectSpec",
    "ObservationSpec",
    "RelationSpec",
    "Scenario",
    "Source",
    "SurfaceSpec",
    "WorldSpec",
    "load_scenario",
    "load_scenario_text",
    "scenario_path",
    "shipped_scenarios",
]
