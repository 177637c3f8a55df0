"""Inverse kinematics of the robot's arms, with mink on a robot-only copy of the model.

A hand's target pose is solved as a sequence of small QPs (daqp) with the joint limits, a
joint velocity limit and collision-avoidance limits between the two arms and between
each arm and the torso, the base and the furniture's static geoms, while every degree of
freedom but the chosen arm's is frozen. :class:`sim.control.RobotControl` plays the
solutions on the arm's actuators.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Sequence
from dataclasses import dataclass

import mink
import mujoco
import numpy as np

from knowledge.geometry import FloatArray
from sim.errors import ControlError
from sim.robot import (
    GEOMETRY,
    HANDS,
    arm_joint_names,
    finger_joint_names,
    ready_posture,
    robot_only_spec,
)
from sim.world import KitchenWorld

__all__ = ["ArmIK", "StaticGeom", "hand_orientation", "site_pose", "slerp", "static_geoms"]

logger = logging.getLogger(__name__)

IK_ORIENTATION_TOLERANCE = 0.02  #: [rad] an IK solution this near the target orientation is done
# An IK that cannot meet its tolerance (the target is off the arm's reach, or the posture task
# or a collision limit holds it back) settles on a fixed point, most within 10-30 iterations,
# and then repeats steps of 1e-15 rad up to its iteration budget: 150 for a motion's last
# waypoint. Once a step moves no joint by more than this, the rest of the budget cannot change
# the solution by more than about ten times as much, and the solve ends.
IK_FIXED_POINT = 1e-9  #: [rad]


def hand_orientation(approach: Sequence[float], up: Sequence[float] = (0.0, 0.0, 1.0)) -> FloatArray:
    """Quaternion (w, x, y, z) of a grasp frame: x along ``approach``, z as close to ``up`` as can be."""
    x = np.asarray(approach, dtype=float)
    x = x / np.linalg.norm(x)
    z = np.asarray(up, dtype=float)
    z = z - np.dot(z, x) * x
    if np.linalg.norm(z) < 1e-6:
        raise ControlError(
            f"approach {list(approach)} is parallel to up {list(up)}; choose another up vector"
        )
    z /= np.linalg.norm(z)
    y = np.cross(z, x)
    mat = np.column_stack([x, y, z])
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, mat.flatten())
    return quat


@dataclass(frozen=True)
class StaticGeom:
    """A fixed piece of the world (furniture) the arms must keep clear of."""

    type: int
    size: tuple[float, float, float]
    pos: tuple[float, float, float]
    quat: tuple[float, float, float, float]


def static_geoms(world: KitchenWorld) -> list[StaticGeom]:
    """The furniture geoms that never move (no joint above them), in world coordinates."""
    m, d = world.model, world.data
    out = []
    for g in range(m.ngeom):
        body = int(m.geom_bodyid[g])
        if m.geom_type[g] == mujoco.mjtGeom.mjGEOM_PLANE or m.geom_contype[g] == 0:
            continue
        if g not in world.furniture_geoms or int(m.body_weldid[body]) != 0:
            continue
        quat = np.zeros(4)
        mujoco.mju_mat2Quat(quat, d.geom_xmat[g])
        size, pos = m.geom_size[g], d.geom_xpos[g]
        out.append(
            StaticGeom(
                int(m.geom_type[g]),
                (float(size[0]), float(size[1]), float(size[2])),
                (float(pos[0]), float(pos[1]), float(pos[2])),
                (float(quat[0]), float(quat[1]), float(quat[2]), float(quat[3])),
            )
        )
    return out


class ArmIK:
    """Arm inverse kinematics with mink on a robot-only model (joint names match the world).

    ``obstacles``: fixed furniture copied into the IK model, so that the collision-
    avoidance limit keeps the forearm and upper arm off table tops and shelves.
    """

    def __init__(self, obstacles: Sequence[StaticGeom] = ()) -> None:
        spec = robot_only_spec()
        for geom in spec.geoms:  # mink's collision limit honours contype/conaffinity: let arm pairs count
            geom.contype = 1
            geom.conaffinity = 1
        for i, ob in enumerate(obstacles):
            spec.worldbody.add_geom(
                name=f"obstacle_{i}",
                type=mujoco.mjtGeom(ob.type),
                size=list(ob.size),
                pos=list(ob.pos),
                quat=list(ob.quat),
            )
        self.model = spec.compile()
        self.configuration = mink.Configuration(self.model)
        self._tasks: dict[str, mink.FrameTask] = {
            hand: mink.FrameTask(
                f"{hand}_grasp", "site", position_cost=1.0, orientation_cost=0.6, lm_damping=1e-3
            )
            for hand in HANDS
        }
        self._posture = mink.PostureTask(self.model, cost=1e-2)
        self._frozen: dict[str, mink.DofFreezingTask] = {}
        for hand in HANDS:
            arm = set(arm_joint_names(hand))
            dofs = [
                int(self.model.jnt_dofadr[j])
                for j in range(self.model.njnt)
                if mujoco.mj_id2name(self.model, mujoco.mjtObj.mjOBJ_JOINT, j) not in arm
            ]
            self._frozen[hand] = mink.DofFreezingTask(self.model, dof_indices=dofs)

        def geoms_of(prefix: str) -> list[int]:
            # The shoulder sphere never moves relative to the torso: leave it out of the pairs.
            return [
                g
                for g in range(self.model.ngeom)
                if self._root_arm(int(self.model.geom_bodyid[g])) == prefix
                and not self.model.body(int(self.model.geom_bodyid[g])).name.endswith("_shoulder")
            ]

        body = [
            int(mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_GEOM, n))
            for n in ("robot_base", "robot_torso_geom", "robot_head_geom")
        ]
        env = [
            int(mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_GEOM, f"obstacle_{i}"))
            for i in range(len(obstacles))
        ]

        def links(geoms: list[int]) -> list[int]:  # the hand itself must get close to surfaces
            return [
                g
                for g in geoms
                if "finger" not in self.model.body(int(self.model.geom_bodyid[g])).name
                and not self.model.body(int(self.model.geom_bodyid[g])).name.endswith("_hand")
            ]

        # Per moving arm, only the pairs that arm can change: against the other arm, the torso and
        # base, and the furniture (the frozen arm's pairs cannot move, so they are left out).
        arms = {hand: geoms_of(hand) for hand in HANDS}
        config_limit = mink.ConfigurationLimit(self.model, min_distance_from_limits=0.0)
        self._limits: dict[str, list[mink.Limit]] = {}
        for hand, mine in arms.items():
            others = [g for other, geoms in arms.items() if other != hand for g in geoms]
            pairs: list[tuple[list[int], list[int]]] = [(mine, others), (mine, body)]
            if env:
                pairs.append((links(mine), env))
            self._limits[hand] = [
                config_limit,
                mink.CollisionAvoidanceLimit(
                    self.model,
                    geom_pairs=pairs,
                    minimum_distance_from_collisions=0.02,
                    collision_detection_distance=0.1,
                ),
            ]
        self._qadr = {
            mujoco.mj_id2name(self.model, mujoco.mjtObj.mjOBJ_JOINT, j): int(self.model.jnt_qposadr[j])
            for j in range(self.model.njnt)
        }
        q = self.configuration.q.copy()
        for hand in HANDS:  # fingers mid-stroke: a frozen joint must sit inside its limits
            for name in finger_joint_names(hand):
                q[self._qadr[name]] = 0.5 * GEOMETRY.finger_travel
        self.configuration.update(q)
        posture = self.configuration.q.copy()
        for hand in HANDS:
            for name, value in ready_posture(hand).items():
                posture[self._qadr[name]] = value
        self._posture.set_target(posture)

    def _root_arm(self, body: int) -> str:
        while body != 0:
            name = mujoco.mj_id2name(self.model, mujoco.mjtObj.mjOBJ_BODY, body) or ""
            for hand in HANDS:
                if name == f"{hand}_shoulder":
                    return hand
            body = int(self.model.body_parentid[body])
        return ""

    def set_joints(self, values: dict[str, float]) -> None:
        """Set the IK model's configuration by joint name (copied from the world's state)."""
        q = self.configuration.q.copy()
        for name, value in values.items():
            q[self._qadr[name]] = value
        self.configuration.update(q)

    def joint(self, name: str) -> float:
        """Current IK configuration value of a joint."""
        return float(self.configuration.q[self._qadr[name]])

    def shoulder_position(self, hand: str) -> FloatArray:
        """World position of the shoulder of ``hand``'s arm in the IK configuration."""
        bid = int(mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, f"{hand}_shoulder"))
        return np.array(self.configuration.data.xpos[bid])

    def site_pose(self, hand: str) -> tuple[FloatArray, FloatArray]:
        """Position and quaternion of a hand's grasp site in the IK configuration."""
        pose = self.configuration.get_transform_frame_to_world(f"{hand}_grasp", "site")
        wxyz = pose.rotation().wxyz
        return np.array(pose.translation()), np.array(wxyz)

    def solve(
        self,
        hand: str,
        position: FloatArray,
        quat: FloatArray,
        *,
        iterations: int = 60,
        tolerance: float = 0.002,
        posture: bool = True,
    ) -> float:
        """Move the IK configuration toward the target; returns the remaining position error [m].

        ``posture``: pull the redundant freedom toward the ready posture (off: only the hand
        task, the configuration stays as near its start as the task allows).
        """
        task = self._tasks[hand]
        tasks = [task, self._posture] if posture else [task]
        task.set_target(
            mink.SE3.from_rotation_and_translation(mink.SO3(np.asarray(quat)), np.asarray(position))
        )
        dt = 0.05
        err = float("inf")
        for _ in range(iterations):
            vel = mink.solve_ik(
                self.configuration,
                tasks,
                dt,
                "daqp",
                damping=1e-3,
                limits=self._limits[hand],
                constraints=[self._frozen[hand]],
            )
            self.configuration.integrate_inplace(vel, dt)
            e = task.compute_error(self.configuration)
            err = float(np.linalg.norm(e[:3]))
            turn = float(np.linalg.norm(e[3:]))
            if err < tolerance and turn < IK_ORIENTATION_TOLERANCE:
                break
            if float(np.max(np.abs(vel))) * dt < IK_FIXED_POINT:
                break
        return err


def slerp(q0: FloatArray, q1: FloatArray, s: float) -> FloatArray:
    q0 = np.asarray(q0, dtype=float)
    q1 = np.asarray(q1, dtype=float)
    dot = float(np.dot(q0, q1))
    if dot < 0:
        q1, dot = -q1, -dot
    if dot > 0.9995:
        q = q0 + s * (q1 - q0)
        return q / np.linalg.norm(q)
    theta = math.acos(dot)
    return (math.sin((1 - s) * theta) * q0 + math.sin(s * theta) * q1) / math.sin(theta)


def site_pose(world: KitchenWorld, site: int) -> tuple[FloatArray, FloatArray]:
    """Position and unit quaternion (w, x, y, z) of site ``site``: the forward kinematics of
    the joints that carry it (a hand's grasp site)."""
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, world.data.site_xmat[site])
    return np.array(world.data.site_xpos[site]), quat
