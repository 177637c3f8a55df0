"""The base's pose filter: an extended Kalman filter over (x, y, yaw) fed by odometry and pose fixes.

Why a module of its own: the estimator is pure maths on readings (odometry increments in
the base frame, pose measurements with covariances from the scan matcher) and never sees
the simulator, so it can be tested on its own and reused by any backend. The sim-specific
sensor reading lives in :mod:`sim.localization`.

The state is the base pose in the map frame, ``(x [m], y [m], yaw [rad])``, with a 3x3
covariance. :meth:`PoseEKF.predict` composes an odometry increment measured in the base
frame onto the mean and grows the covariance by the odometry's error model;
:meth:`PoseEKF.update` fuses a direct measurement of the pose (``H = I``) in Joseph form,
which keeps the covariance symmetric positive definite even when the gain is computed
from a badly conditioned innovation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from knowledge.geometry import FloatArray
from sim.errors import SimError

__all__ = [
    "OdometryNoise",
    "PoseEKF",
    "compose",
    "relative",
    "wrap_angle",
]


def wrap_angle(angle: float) -> float:
    """``angle`` [rad] brought into (-pi, pi]."""
    return math.atan2(math.sin(angle), math.cos(angle))


def compose(pose: FloatArray, delta: FloatArray) -> FloatArray:
    """``pose`` ⊕ ``delta``: the pose reached from ``pose`` by ``delta`` (given in ``pose``'s frame)."""
    c, s = math.cos(float(pose[2])), math.sin(float(pose[2]))
    return np.array(
        [
            float(pose[0]) + c * float(delta[0]) - s * float(delta[1]),
            float(pose[1]) + s * float(delta[0]) + c * float(delta[1]),
            wrap_angle(float(pose[2]) + float(delta[2])),
        ]
    )


def relative(pose: FloatArray, other: FloatArray) -> FloatArray:
    """``pose``⁻¹ ⊕ ``other``: ``other`` in ``pose``'s frame (``compose(pose, result) == other``)."""
    c, s = math.cos(float(pose[2])), math.sin(float(pose[2]))
    dx, dy = float(other[0]) - float(pose[0]), float(other[1]) - float(pose[1])
    return np.array([c * dx + s * dy, -s * dx + c * dy, wrap_angle(float(other[2]) - float(pose[2]))])


@dataclass(frozen=True)
class OdometryNoise:
    """How wrong a base's odometry is, as the robot's maker states it (and the simulation draws it).

    Two parts, both per metre travelled or radian turned, so that the error grows with
    the motion and not with time (a base standing still does not drift):

    * calibration (systematic, drawn once per run): each translational axis's scale is off
      by a factor with std ``scale_sigma``, the yaw's by ``yaw_scale_sigma``, and the base
      turns ``curvature_sigma`` [rad/m] while driving straight (wheels of unequal size);
    * random (white per increment): variance ``translation_sigma² · d`` per axis and
      ``rotation_sigma² · |dθ| + drive_yaw_sigma² · d`` for the yaw, over ``d`` metres driven
      and ``dθ`` radians turned.

    ``still_sigma`` [m/√s, rad/√s]: a small floor the filter adds per second, so that a
    base fused with many scans while it stands still does not become certain to the
    micrometre and then refuse every later fix.
    """

    scale_sigma: float = 0.02
    yaw_scale_sigma: float = 0.01
    curvature_sigma: float = 0.01  #: [rad/m]
    translation_sigma: float = 0.01  #: [m/√m]
    rotation_sigma: float = 0.01  #: [rad/√rad]
    drive_yaw_sigma: float = 0.005  #: [rad/√m]
    still_sigma: float = 0.0005

    def __post_init__(self) -> None:
        for name in (
            "scale_sigma",
            "yaw_scale_sigma",
            "curvature_sigma",
            "translation_sigma",
            "rotation_sigma",
            "drive_yaw_sigma",
            "still_sigma",
        ):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0.0):
                raise SimError(f"odometry noise {name} must be a finite number >= 0, got {value}")

    def covariance(self, delta: FloatArray, dt: float) -> FloatArray:
        """The filter's model of the error of one increment ``delta`` (base frame) over ``dt`` [s].

        The calibration part enters as if it were white per increment (its squared size for
        this increment): a filter cannot know the run's draw, and the scans correct it.
        """
        dx, dy, dth = (abs(float(v)) for v in delta)
        d = math.hypot(dx, dy)
        still = self.still_sigma**2 * max(dt, 0.0)
        var_x = (self.scale_sigma * dx) ** 2 + self.translation_sigma**2 * d + still
        var_y = (self.scale_sigma * dy) ** 2 + self.translation_sigma**2 * d + still
        var_th = (
            (self.yaw_scale_sigma * dth) ** 2
            + (self.curvature_sigma * d) ** 2
            + self.rotation_sigma**2 * dth
            + self.drive_yaw_sigma**2 * d
            + still
        )
        return np.diag([var_x, var_y, var_th])


class PoseEKF:
    """Extended Kalman filter over the base pose (x, y, yaw) in the map frame.

    Args:
        mean: the initial pose.
        covariance: its 3x3 covariance (symmetric positive definite).

    Raises:
        SimError: a mean that is not three finite numbers, or a covariance that is not a
            symmetric positive definite 3x3 matrix.
    """

    def __init__(self, mean: FloatArray, covariance: FloatArray) -> None:
        self.mean = _check_pose(mean, "initial pose")
        self.covariance = _check_covariance(covariance, "initial covariance")

    def predict(self, delta: FloatArray, noise: FloatArray) -> None:
        """Move by the odometry increment ``delta`` (base frame) whose error has covariance ``noise``."""
        delta = _check_pose(delta, "odometry increment")
        noise = _check_covariance(noise, "odometry noise", strict=False)
        th = float(self.mean[2])
        c, s = math.cos(th), math.sin(th)
        dx, dy = float(delta[0]), float(delta[1])
        # Jacobians of compose(mean, delta) by the mean (F) and by the increment (G)
        f = np.array([[1.0, 0.0, -s * dx - c * dy], [0.0, 1.0, c * dx - s * dy], [0.0, 0.0, 1.0]])
        g = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
        self.mean = compose(self.mean, delta)
        self.covariance = _symmetric(f @ self.covariance @ f.T + g @ noise @ g.T)

    def innovation(self, measured: FloatArray) -> FloatArray:
        """``measured`` - mean, the yaw difference wrapped."""
        z = _check_pose(measured, "pose measurement")
        nu = z - self.mean
        nu[2] = wrap_angle(float(nu[2]))
        return nu

    def mahalanobis2(self, measured: FloatArray, noise: FloatArray) -> float:
        """Squared Mahalanobis distance of a pose measurement from the prediction (chi² with 3 dof)."""
        nu = self.innovation(measured)
        s = self.covariance + _check_covariance(noise, "measurement noise")
        return float(nu @ np.linalg.solve(s, nu))

    def update(self, measured: FloatArray, noise: FloatArray) -> FloatArray:
        """Fuse a measurement of the pose itself with covariance ``noise``; returns the innovation.

        Joseph form ``(I - K) P (I - K)ᵀ + K R Kᵀ``: symmetric positive definite by
        construction, where the short form ``(I - K) P`` loses symmetry to rounding.
        """
        r = _check_covariance(noise, "measurement noise")
        nu = self.innovation(measured)
        s = self.covariance + r
        k = np.linalg.solve(s.T, self.covariance.T).T  # P S⁻¹ (S symmetric)
        self.mean = self.mean + k @ nu
        self.mean[2] = wrap_angle(float(self.mean[2]))
        i_k = np.eye(3) - k
        self.covariance = _symmetric(i_k @ self.covariance @ i_k.T + k @ r @ k.T)
        return nu


def _check_pose(value: FloatArray, what: str) -> FloatArray:
    arr = np.asarray(value, dtype=float).reshape(-1)
    if arr.shape != (3,) or not np.all(np.isfinite(arr)):
        raise SimError(f"{what} must be three finite numbers (x, y, yaw), got {np.asarray(value).tolist()}")
    return arr.copy()


def _check_covariance(value: FloatArray, what: str, *, strict: bool = True) -> FloatArray:
    """A 3x3 symmetric matrix, positive definite (``strict``) or semi-definite, else SimError.

    A Cholesky factorization decides definiteness (an eigen-decomposition costs five times
    as much, and the filter checks every odometry increment's noise).
    """
    arr = np.asarray(value, dtype=float)
    if arr.shape != (3, 3) or not np.all(np.isfinite(arr)):
        raise SimError(f"{what} must be a finite 3x3 matrix, got shape {arr.shape}")
    scale = float(np.max(np.abs(arr))) if arr.size else 0.0
    if float(np.max(np.abs(arr - arr.T))) > 1e-9 * max(scale, 1e-300):
        raise SimError(f"{what} must be symmetric, got {arr.tolist()}")
    probe = arr if strict else arr + np.eye(3) * (1e-12 + 1e-12 * scale)
    try:
        np.linalg.cholesky(probe)
    except np.linalg.LinAlgError:
        kind = "positive definite" if strict else "positive semi-definite"
        low = float(np.linalg.eigvalsh(arr)[0])
        raise SimError(f"{what} must be {kind}; its smallest eigenvalue is {low:.3g}") from None
    return arr.copy()


def _symmetric(m: FloatArray) -> FloatArray:
    return 0.5 * (m + m.T)
