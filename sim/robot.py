"""The simulated mobile dual-arm robot, built from primitives into an :class:`mujoco.MjSpec`.

Built from boxes, capsules and spheres rather than loaded from a bundled model because
every part of it is then ours to name and tune: the base is holonomic (two slide joints
and a yaw hinge, position-controlled), the two 7-DOF arms are long enough to reach table
tops (0.75 m) and a fridge shelf (~1 m) from a standing distance of 0.3-0.45 m, the
parallel grippers are force-driven motors (a grasp holds by friction only), and the head
carries the camera the simulated perception looks through.

Frames: the base frame has x forward, y to the robot's left, z up, origin on the floor.
Each hand's grasp frame (site ``<hand>_grasp``) has x along the approach direction, y
along the fingers' closing axis and z up when the wrist is level.

Collision filtering: robot geoms have ``contype=2, conaffinity=1`` and the world has
``1, 1``, so the robot touches the world but physics ignores robot-robot contacts;
self-collision is instead kept out of arm motions by mink's collision-avoidance limit.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

import mujoco
import numpy as np

__all__ = [
    "ARM_JOINTS",
    "BASE_ENCODERS",
    "GEOMETRY",
    "HANDS",
    "READY_POSTURE",
    "REST_POSTURE",
    "ROBOT_GEOM_GROUP",
    "ROBOT_NAME",
    "RobotGeometry",
    "add_gripper",
    "add_robot",
    "arm_joint_names",
    "finger_joint_names",
    "grip_force_sensor_name",
    "joint_encoder_name",
    "pad_touch_name",
    "ready_posture",
    "rest_posture",
    "robot_only_spec",
    "wrist_sensor_names",
]

logger = logging.getLogger(__name__)

ROBOT_NAME = "robot"
HANDS: tuple[str, str] = ("left_hand", "right_hand")
#: Joint suffixes of one arm, shoulder to wrist.
ARM_JOINTS: tuple[str, ...] = (
    "shoulder_pan",
    "shoulder_lift",
    "upper_arm_roll",
    "elbow",
    "forearm_roll",
    "wrist_pitch",
    "wrist_roll",
)
#: The base's joint encoders: ``jointpos`` sensors on base_x, base_y, base_yaw, read by odometry
#: (sim.localization) from ``mjData.sensordata``.
BASE_ENCODERS: tuple[str, str, str] = ("base_x_encoder", "base_y_encoder", "base_yaw_encoder")
#: Geom group of the robot's own geoms (perception rays skip the head only, not the arms).
ROBOT_GEOM_GROUP = 1

#: A tucked arm posture (left arm; the right arm mirrors the roll/pan signs).
REST_POSTURE: dict[str, float] = {
    "shoulder_pan": 0.15,
    "shoulder_lift": 1.45,
    "upper_arm_roll": 0.0,
    "elbow": -2.85,
    "forearm_roll": 0.0,
    "wrist_pitch": 0.0,
    "wrist_roll": 0.0,
}

#: The posture arm IK is pulled toward (left arm): the elbow out to the side and above
#: the wrist, so that a forearm reaching over a table top stays clear of it.
READY_POSTURE: dict[str, float] = {
    "shoulder_pan": 0.0,
    "shoulder_lift": 0.3,
    "upper_arm_roll": 1.57,
    "elbow": -1.2,
    "forearm_roll": -1.57,
    "wrist_pitch": 0.0,
    "wrist_roll": 0.0,
}

ROBOT_CONTYPE = 2
ROBOT_CONAFFINITY = 1


@dataclass(frozen=True)
class RobotGeometry:
    """Dimensions of the robot [m], kept in one place so that controllers can reason about reach."""

    base_half: tuple[float, float, float] = (0.25, 0.25, 0.14)
    base_clearance: float = 0.03
    shoulder_x: float = 0.10
    shoulder_y: float = 0.25
    shoulder_z: float = 1.30
    upper_arm: float = 0.42
    forearm: float = 0.38
    wrist_to_grasp: float = 0.13
    head_z: float = 1.62
    finger_travel: float = 0.06  #: each finger's stroke; the hand opens to twice this
    base_mass: float = 60.0

    @property
    def reach(self) -> float:
        """Distance from the shoulder to the grasp point with the arm straight."""
        return self.upper_arm + self.forearm + self.wrist_to_grasp


GEOMETRY = RobotGeometry()


def arm_joint_names(hand: str) -> tuple[str, ...]:
    """Names of the 7 joints of the arm that carries ``hand``, shoulder first."""
    side = hand.removesuffix("_hand")
    return tuple(f"{side}_{j}" for j in ARM_JOINTS)


def finger_joint_names(hand: str) -> tuple[str, str]:
    """The two finger slide joints of a gripper."""
    return (f"{hand}_finger_a", f"{hand}_finger_b")


def _robot_geom(body: mujoco.MjsBody, **attributes: object) -> mujoco.MjsGeom:
    geom = body.add_geom(**attributes)
    geom.contype = ROBOT_CONTYPE
    geom.conaffinity = ROBOT_CONAFFINITY
    geom.group = ROBOT_GEOM_GROUP
    return geom


def _add_sensor(
    spec: mujoco.MjSpec, name: str, kind: mujoco.mjtSensor, objtype: mujoco.mjtObj, objname: str
) -> None:
    """Declare one MuJoCo sensor; its reading lands in ``mjData.sensordata`` (see :mod:`sim.sensors`)."""
    sensor = spec.add_sensor(name=name, type=kind, objtype=objtype, objname=objname)
    sensor.name = name


def joint_encoder_name(joint: str) -> str:
    """The name of the position sensor on ``joint`` (a joint encoder)."""
    return f"{joint}_encoder"


def pad_touch_name(finger: str) -> str:
    """The name of the touch sensor on a finger's pad."""
    return f"{finger}_touch"


def wrist_sensor_names(hand: str) -> tuple[str, str]:
    """The names of a wrist's force and torque sensors (one 6-axis force/torque sensor)."""
    return f"{hand}_wrist_force", f"{hand}_wrist_torque"


def grip_force_sensor_name(hand: str) -> str:
    """The name of the sensor of the force the gripper's motor exerts."""
    return f"{hand}_grip_force"


def _camera_quat_looking_along_x() -> np.ndarray:
    # MuJoCo cameras look along their -z axis with y up: map camera axes to body axes.
    mat = np.array([[0.0, 0.0, -1.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, mat.flatten())
    return quat


def add_gripper(
    spec: mujoco.MjSpec,
    parent: mujoco.MjsBody,
    hand: str,
    *,
    at: tuple[float, float, float],
    robot_part: bool = True,
    max_force: float = 40.0,
    rgba: tuple[float, float, float, float] = (0.25, 0.25, 0.3, 1.0),
) -> mujoco.MjsBody:
    """Add a parallel two-finger gripper named ``hand`` under ``parent``.

    The fingers slide symmetrically (a joint equality couples them) and are pushed by one
    force actuator ``<hand>_grip`` (control = force [N], positive opens); a grasp is held
    only by the friction of the finger pads. Returns the palm body.
    """
    palm = parent.add_body(name=hand, pos=list(at))
    palm.gravcomp = 1.0
    # the 6-axis force/torque sensor between wrist and hand: it measures what the wrist carries
    # of the hand and of whatever the hand holds or pushes (the hand's own weight included)
    palm.add_site(name=f"{hand}_ft", pos=[0.0, 0.0, 0.0], size=[0.01, 0.01, 0.01], group=4)
    geom_kw: dict[str, object] = {}
    palm_geom = palm.add_geom(
        name=f"{hand}_palm",
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[0.025, 0.075, 0.035],
        pos=[0.0, 0.0, 0.0],
        rgba=list(rgba),
        mass=0.4,
        **geom_kw,
    )
    if robot_part:
        palm_geom.contype, palm_geom.conaffinity, palm_geom.group = (
            ROBOT_CONTYPE,
            ROBOT_CONAFFINITY,
            ROBOT_GEOM_GROUP,
        )
    names = finger_joint_names(hand)
    for name, sign in zip(names, (1.0, -1.0), strict=True):
        finger = palm.add_body(name=name, pos=[0.065, 0.0, 0.0])
        finger.gravcomp = 1.0
        joint = finger.add_joint(
            name=name,
            type=mujoco.mjtJoint.mjJNT_SLIDE,
            axis=[0.0, sign, 0.0],
            range=[0.0, GEOMETRY.finger_travel],
            damping=[8.0, 0.0, 0.0],
            armature=0.02,
        )
        joint.limited = mujoco.mjtLimited.mjLIMITED_TRUE
        pad = finger.add_geom(
            name=f"{name}_pad",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[0.04, 0.008, 0.03],
            pos=[0.0, sign * 0.008, 0.0],
            rgba=[0.15, 0.15, 0.15, 1.0],
            mass=0.05,
            friction=[1.6, 0.02, 0.002],
            condim=4,
            # Stiffer than MuJoCo's default (0.9, 0.95): a soft contact lets a held object creep,
            # and the fewer contacts a grip has the more each creeps. A can held by the two line
            # contacts of its grip shell (sim.objects) slid 1.7 mm and turned 0.7 degrees in 2 s of
            # a pour at the default, half of that at this, about what the twelve wall boxes crept.
            solimp=[0.95, 0.99, 0.001, 0.5, 2.0],
        )
        pad.priority = 1
        if robot_part:
            pad.contype, pad.conaffinity, pad.group = ROBOT_CONTYPE, ROBOT_CONAFFINITY, ROBOT_GEOM_GROUP
        # the pad's touch sensor: the normal force of every contact inside this slightly larger
        # box, whatever touches the pad (the object, the table, the other pad)
        finger.add_site(
            name=f"{name}_pad_zone",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[0.042, 0.010, 0.032],
            pos=[0.0, sign * 0.008, 0.0],
            group=4,
        )
        _add_sensor(
            spec,
            pad_touch_name(name),
            mujoco.mjtSensor.mjSENS_TOUCH,
            mujoco.mjtObj.mjOBJ_SITE,
            f"{name}_pad_zone",
        )
        _add_sensor(
            spec, joint_encoder_name(name), mujoco.mjtSensor.mjSENS_JOINTPOS, mujoco.mjtObj.mjOBJ_JOINT, name
        )
    palm.add_site(name=f"{hand}_grasp", pos=[0.07, 0.0, 0.0], size=[0.01, 0.01, 0.01], rgba=[1, 0, 0, 0.3])
    eq = spec.add_equality(type=mujoco.mjtEq.mjEQ_JOINT, name1=names[1], name2=names[0])
    eq.name = f"{hand}_finger_coupling"
    eq.data[:5] = [0.0, 1.0, 0.0, 0.0, 0.0]
    act = spec.add_actuator(name=f"{hand}_grip", target=names[0], trntype=mujoco.mjtTrn.mjTRN_JOINT)
    act.set_to_motor()
    act.ctrlrange = [-max_force, max_force]
    act.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
    _add_sensor(
        spec,
        grip_force_sensor_name(hand),
        mujoco.mjtSensor.mjSENS_ACTUATORFRC,
        mujoco.mjtObj.mjOBJ_ACTUATOR,
        f"{hand}_grip",
    )
    force, torque = wrist_sensor_names(hand)
    _add_sensor(spec, force, mujoco.mjtSensor.mjSENS_FORCE, mujoco.mjtObj.mjOBJ_SITE, f"{hand}_ft")
    _add_sensor(spec, torque, mujoco.mjtSensor.mjSENS_TORQUE, mujoco.mjtObj.mjOBJ_SITE, f"{hand}_ft")
    return palm


def _add_arm(spec: mujoco.MjSpec, torso: mujoco.MjsBody, hand: str) -> None:
    g = GEOMETRY
    sign = 1.0 if hand == "left_hand" else -1.0
    limits = {
        "shoulder_pan": (-1.7, 1.7),
        "shoulder_lift": (-1.7, 2.0),
        "upper_arm_roll": (-2.6, 2.6),
        "elbow": (-2.95, 0.05),
        "forearm_roll": (-2.8, 2.8),
        "wrist_pitch": (-1.9, 1.9),
        "wrist_roll": (-2.9, 2.9),
    }
    gains = {
        "shoulder_pan": 600.0,
        "shoulder_lift": 800.0,
        "upper_arm_roll": 400.0,
        "elbow": 500.0,
        "forearm_roll": 150.0,
        "wrist_pitch": 150.0,
        "wrist_roll": 100.0,
    }

    def joint(body: mujoco.MjsBody, suffix: str, axis: tuple[float, float, float]) -> None:
        name = f"{hand.removesuffix('_hand')}_{suffix}"
        lo, hi = limits[suffix]
        if sign < 0 and suffix in ("shoulder_pan", "upper_arm_roll", "forearm_roll", "wrist_roll"):
            lo, hi = -hi, -lo
        j = body.add_joint(name=name, type=mujoco.mjtJoint.mjJNT_HINGE, axis=list(axis), range=[lo, hi])
        j.limited = mujoco.mjtLimited.mjLIMITED_TRUE
        j.damping = [5.0, 0.0, 0.0]
        j.armature = 0.05
        act = spec.add_actuator(name=name, target=name, trntype=mujoco.mjtTrn.mjTRN_JOINT)
        act.set_to_position(kp=gains[suffix], dampratio=1.0)
        act.ctrlrange = [lo, hi]
        act.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
        act.forcerange = [-250.0, 250.0]
        act.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
        _add_sensor(
            spec, joint_encoder_name(name), mujoco.mjtSensor.mjSENS_JOINTPOS, mujoco.mjtObj.mjOBJ_JOINT, name
        )

    rgba = [0.85, 0.85, 0.9, 1.0]
    shoulder = torso.add_body(name=f"{hand}_shoulder", pos=[g.shoulder_x, sign * g.shoulder_y, g.shoulder_z])
    shoulder.gravcomp = 1.0
    joint(shoulder, "shoulder_pan", (0.0, 0.0, 1.0))
    joint(shoulder, "shoulder_lift", (0.0, 1.0, 0.0))
    joint(shoulder, "upper_arm_roll", (1.0, 0.0, 0.0))
    _robot_geom(shoulder, type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.06, 0, 0], rgba=rgba, mass=1.5)
    _robot_geom(
        shoulder,
        name=f"{hand}_upper_arm",
        type=mujoco.mjtGeom.mjGEOM_CAPSULE,
        fromto=[0.05, 0, 0, g.upper_arm - 0.05, 0, 0],
        size=[0.045, 0, 0],
        rgba=rgba,
        mass=2.0,
    )
    elbow = shoulder.add_body(name=f"{hand}_forearm", pos=[g.upper_arm, 0.0, 0.0])
    elbow.gravcomp = 1.0
    joint(elbow, "elbow", (0.0, 1.0, 0.0))
    joint(elbow, "forearm_roll", (1.0, 0.0, 0.0))
    _robot_geom(
        elbow,
        name=f"{hand}_forearm_geom",
        type=mujoco.mjtGeom.mjGEOM_CAPSULE,
        fromto=[0.04, 0, 0, g.forearm - 0.05, 0, 0],
        size=[0.04, 0, 0],
        rgba=rgba,
        mass=1.5,
    )
    wrist = elbow.add_body(name=f"{hand}_wrist", pos=[g.forearm, 0.0, 0.0])
    wrist.gravcomp = 1.0
    joint(wrist, "wrist_pitch", (0.0, 1.0, 0.0))
    joint(wrist, "wrist_roll", (1.0, 0.0, 0.0))
    _robot_geom(wrist, type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.035, 0, 0], rgba=rgba, mass=0.3)
    add_gripper(spec, wrist, hand, at=(g.wrist_to_grasp - 0.07, 0.0, 0.0))


def add_robot(spec: mujoco.MjSpec, pose: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> mujoco.MjsBody:
    """Add the robot standing at ``pose`` (x, y, yaw) to ``spec``; returns its base body.

    Actuators are named like their joints (``base_x``, ``left_shoulder_pan``, ...) plus
    ``<hand>_grip``; the initial pose is written into the joints' reference (``qpos0``)
    through a keyframe by the world builder, here only through ``ref``-free defaults.
    """
    g = GEOMETRY
    base = spec.worldbody.add_body(name=ROBOT_NAME, pos=[0.0, 0.0, 0.0])
    for name, jtype, axis in (
        ("base_x", mujoco.mjtJoint.mjJNT_SLIDE, (1.0, 0.0, 0.0)),
        ("base_y", mujoco.mjtJoint.mjJNT_SLIDE, (0.0, 1.0, 0.0)),
        ("base_yaw", mujoco.mjtJoint.mjJNT_HINGE, (0.0, 0.0, 1.0)),
    ):
        j = base.add_joint(name=name, type=jtype, axis=list(axis))
        j.damping = [50.0 if jtype == mujoco.mjtJoint.mjJNT_SLIDE else 20.0, 0.0, 0.0]
        j.armature = 1.0
        act = spec.add_actuator(name=name, target=name, trntype=mujoco.mjtTrn.mjTRN_JOINT)
        kp = 20000.0 if jtype == mujoco.mjtJoint.mjJNT_SLIDE else 3000.0
        act.set_to_position(kp=kp, dampratio=1.0)
        spec.add_sensor(
            name=f"{name}_encoder",
            type=mujoco.mjtSensor.mjSENS_JOINTPOS,
            objtype=mujoco.mjtObj.mjOBJ_JOINT,
            objname=name,
        )
    hx, hy, hz = g.base_half
    _robot_geom(
        base,
        name="robot_base",
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[hx, hy, hz],
        pos=[0.0, 0.0, g.base_clearance + hz],
        rgba=[0.3, 0.35, 0.45, 1.0],
        mass=g.base_mass,
    )
    torso = base.add_body(name="robot_torso", pos=[0.0, 0.0, 0.0])
    _robot_geom(
        torso,
        name="robot_torso_geom",
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[0.12, 0.17, 0.52],
        pos=[-0.06, 0.0, 0.84],
        rgba=[0.9, 0.9, 0.92, 1.0],
        mass=15.0,
    )
    head = torso.add_body(name="robot_head", pos=[0.0, 0.0, g.head_z])
    head.gravcomp = 1.0
    for name, axis, rng in (
        ("head_pan", (0.0, 0.0, 1.0), (-2.0, 2.0)),
        ("head_tilt", (0.0, 1.0, 0.0), (-0.8, 1.2)),
    ):
        j = head.add_joint(name=name, type=mujoco.mjtJoint.mjJNT_HINGE, axis=list(axis), range=list(rng))
        j.limited = mujoco.mjtLimited.mjLIMITED_TRUE
        j.damping = [2.0, 0.0, 0.0]
        j.armature = 0.02
        act = spec.add_actuator(name=name, target=name, trntype=mujoco.mjtTrn.mjTRN_JOINT)
        act.set_to_position(kp=80.0, dampratio=1.0)
        act.ctrlrange = list(rng)
        act.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
        _add_sensor(
            spec, joint_encoder_name(name), mujoco.mjtSensor.mjSENS_JOINTPOS, mujoco.mjtObj.mjOBJ_JOINT, name
        )
    _robot_geom(
        head,
        name="robot_head_geom",
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[0.07, 0.1, 0.06],
        rgba=[0.2, 0.2, 0.25, 1.0],
        mass=1.0,
    )
    cam = head.add_camera(name="head_camera", pos=[0.08, 0.0, 0.02], fovy=60.0)
    cam.quat = _camera_quat_looking_along_x()
    for hand in HANDS:
        _add_arm(spec, torso, hand)
    logger.debug("robot added at %s", pose)
    return base


def robot_only_spec() -> mujoco.MjSpec:
    """A model holding only the robot: the kinematic model mink solves arm IK on.

    Solving IK on a robot-only model keeps the objects' free joints out of the problem;
    joint names are the same as in the world, so configurations copy across by name.
    """
    spec = mujoco.MjSpec()
    spec.modelname = "robot_ik"
    spec.compiler.degree = False
    add_robot(spec)
    return spec


def rest_posture(hand: str) -> dict[str, float]:
    """The tucked posture of one arm, by full joint name."""
    return _mirrored(hand, REST_POSTURE)


def ready_posture(hand: str) -> dict[str, float]:
    """The reaching posture of one arm (the IK's preferred posture), by full joint name."""
    return _mirrored(hand, READY_POSTURE)


def _mirrored(hand: str, posture: dict[str, float]) -> dict[str, float]:
    sign = 1.0 if hand == "left_hand" else -1.0
    side = hand.removesuffix("_hand")
    out = {}
    for suffix, value in posture.items():
        flip = suffix in ("shoulder_pan", "upper_arm_roll", "forearm_roll", "wrist_roll")
        out[f"{side}_{suffix}"] = sign * value if flip else value
    return out
