"""Depth rays from the head camera: the one ray caster of the robot's depth looks.

A depth look aims rays at points (where memory or the map says something is), keeps those
inside the camera's view frustum and range, and casts them in one ``mj_multiRay`` batch
from the camera's pose; what comes back is, per ray, the first geom hit and its distance:
a depth image's pixels, not a body's pose.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import mujoco
import numpy as np
import numpy.typing as npt

from knowledge.geometry import FloatArray
from sim.errors import SimError
from sim.world import KitchenWorld

if TYPE_CHECKING:
    from sim.localization import MapFrame

__all__ = ["CameraLens", "CameraRays", "RayBatch"]


@dataclass(frozen=True)
class RayBatch:
    """One batch of rays: origin, unit directions, first geom hit (-1: none) and its distance."""

    origin: FloatArray
    directions: FloatArray  #: (n, 3) unit vectors
    geom: npt.NDArray[np.int32]
    distance: FloatArray
    aimed: npt.NDArray[np.bool_]  #: which of the aim points were in view (and so cast)


@dataclass(frozen=True)
class CameraLens:
    """Which camera of the model, the body it is fixed to, and how wide it sees (the tangents
    of its half angles across and up the 640x480 image it renders)."""

    camera_id: int
    body: int
    tan_x: float
    tan_y: float

    @classmethod
    def of(cls, model: mujoco.MjModel, camera: str) -> CameraLens:
        """The lens of ``camera``; SimError when the model has no camera of that name."""
        camera_id = int(mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, camera))
        if camera_id < 0:
            raise SimError(f"no camera named {camera!r} in the model")
        tan_y = math.tan(math.radians(float(model.cam_fovy[camera_id])) / 2)
        return cls(camera_id, int(model.cam_bodyid[camera_id]), tan_y * 4.0 / 3.0, tan_y)

    def field_of_view(self) -> tuple[float, float]:
        """Half angles across and up the image [rad]."""
        return math.atan(self.tan_x), math.atan(self.tan_y)


class CameraRays:
    """Casts rays from a camera of the world's model at aim points in its view."""

    def __init__(
        self,
        world: KitchenWorld,
        camera: str = "head_camera",
        max_range: float = 4.0,
        frame: Callable[[], MapFrame] | None = None,
    ) -> None:
        self.world = world
        self.max_range = max_range
        #: where the joints' frame lies on the robot's map now (None: the two are one): aim
        #: points come in the map's frame, and the batch's origin and directions go back in it
        self.frame = frame
        self.lens = CameraLens.of(world.model, camera)
        self.camera_id = self.lens.camera_id
        self._groups = np.array([1, 1, 0, 0, 0, 0], dtype=np.uint8)  # world and robot, not hidden shells

    def cast(self, points: FloatArray) -> RayBatch:
        """Rays from the camera toward each of ``points`` (n, 3, the map's frame) that lies in
        its view; the batch's origin and directions are in the map's frame too."""
        d = self.world.data
        cam = np.array(d.cam_xpos[self.camera_id])
        rot = np.array(d.cam_xmat[self.camera_id]).reshape(3, 3)
        points = np.asarray(points, dtype=float).reshape(-1, 3)
        frame = self.frame() if self.frame is not None else None
        if frame is not None:
            points = frame.to_joint(points)
        rel = (points - cam) @ rot
        depth = -rel[:, 2]
        aimed = (
            (depth > 0.05)
            & (np.linalg.norm(rel, axis=1) <= self.max_range)
            & (np.abs(rel[:, 0]) <= self.lens.tan_x * depth)
            & (np.abs(rel[:, 1]) <= self.lens.tan_y * depth)
        )
        vec = points[aimed] - cam
        vec /= np.maximum(np.linalg.norm(vec, axis=1), 1e-12)[:, None]
        n = len(vec)
        geom = np.full(n, -1, dtype=np.int32)
        dist = np.zeros(n)
        if n:
            mujoco.mj_multiRay(
                self.world.model,
                d,
                cam,
                vec.flatten(),
                self._groups,
                1,
                self.lens.body,
                geom,
                dist,
                None,
                n,
                self.max_range,
            )
        if frame is not None:
            return RayBatch(frame.to_map(cam), frame.turn_to_map(vec), geom, dist, aimed)
        return RayBatch(cam, vec, geom, dist, aimed)
