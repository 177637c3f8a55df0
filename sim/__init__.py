"""The simulated kitchen: MuJoCo world, mobile dual-arm robot, perception, human, faults, rendering.

Importing ``sim`` selects MuJoCo's headless EGL rendering backend unless ``MUJOCO_GL`` is
already set, because MuJoCo picks its OpenGL backend once, when it is first imported, and
these machines have no display; ``MUJOCO_GL=osmesa`` (Debian ``libosmesa6``) works too.
"""

import os

os.environ.setdefault("MUJOCO_GL", "egl")

from sim.arm_ik import hand_orientation
from sim.control import GripperState, MotionResult, RobotControl
from sim.errors import ControlError, FaultError, RenderError, SceneError, SimError, UnknownSimEntity
from sim.faults import FAULTS, FaultInjector, FaultSpec, parse_fault
from sim.ground_truth import GroundTruth, ground_truth, particles_inside
from sim.human import RESPONDERS, KnowsResponder, PromptResponder, ScriptedResponder, SimHuman
from sim.motions import Manipulation
from sim.observations import Detection, GripperObservation, PerceptionConfig
from sim.perception import Perception
from sim.render import SceneRenderer, VideoRecorder, render_views
from sim.scene import build_world, load_world
from sim.session import Simulation
from sim.world import KitchenWorld

__all__ = [
    "FAULTS",
    "RESPONDERS",
    "ControlError",
    "Detection",
    "FaultError",
    "FaultInjector",
    "FaultSpec",
    "GripperObservation",
    "GripperState",
    "GroundTruth",
    "KitchenWorld",
    "KnowsResponder",
    "Manipulation",
    "MotionResult",
    "Perception",
    "PerceptionConfig",
    "PromptResponder",
    "RenderError",
    "RobotControl",
    "SceneError",
    "SceneRenderer",
    "ScriptedResponder",
    "SimError",
    "SimHuman",
    "Simulation",
    "UnknownSimEntity",
    "VideoRecorder",
    "build_world",
    "ground_truth",
    "hand_orientation",
    "load_world",
    "parse_fault",
    "particles_inside",
    "render_views",
]
