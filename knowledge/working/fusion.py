"""Kalman fusion and static-model prediction of an object's position, in plain floats.

The working memory fuses every localization into the object's belief (position mean and
3x3 covariance), so this runs tens of thousands of times per second. A 3x3 numpy call
costs microseconds of overhead each, more than the arithmetic; the closed forms below work
on plain Python floats and keep a covariance as its six upper-triangle entries
``(xx, xy, xz, yy, yz, zz)``, which makes symmetry hold by construction.

Model. State: the position ``x`` with covariance ``P``. Measurement: ``z = x + v`` with
isotropic noise ``v ~ N(0, r I)``. With ``S = P + r I``::

    K  = P S^-1 = I - r S^-1
    x' = x + K (z - x) = z - r S^-1 (z - x)
    P' = (I - K) P = r S^-1 P

``S^-1`` and ``P`` commute (``S`` is a polynomial in ``P``), so ``P'`` is symmetric, and its
eigenvalues ``r l / (l + r)`` (``l`` an eigenvalue of ``P``) are positive and below both
``l`` and ``r``: the fused covariance is positive definite and never larger than either
input. :func:`kalman_update_matrix` is the general numpy form, kept as the reference the
tests compare against and for callers with a full measurement covariance.

Orientation is not part of the filtered state (there is no orientation covariance in the
memory); :func:`fuse_orientation` moves the orientation towards the measured one by the
mean Kalman gain ``trace(K) / 3``, so a well-known object turns as little as it moves.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from knowledge.geometry import FloatArray

__all__ = [
    "Fused",
    "Quat",
    "Sym3",
    "Vec3",
    "fuse_orientation",
    "kalman_update",
    "kalman_update_matrix",
    "mahalanobis2",
    "predict_static",
    "slerp",
    "sym_add",
    "sym_from_matrix",
    "sym_inverse",
    "sym_isotropic",
    "sym_to_matrix",
    "sym_trace",
]

Vec3 = tuple[float, float, float]
#: Symmetric 3x3 matrix as its upper triangle (xx, xy, xz, yy, yz, zz).
Sym3 = tuple[float, float, float, float, float, float]
#: Quaternion (w, x, y, z).
Quat = tuple[float, float, float, float]


class Fused(NamedTuple):
    """Result of one Kalman update."""

    mean: Vec3
    covariance: Sym3
    gain: float
    """Mean Kalman gain ``trace(K) / 3`` in [0, 1): 0 ignores the measurement, 1 takes it."""


def sym_from_matrix(m: FloatArray) -> Sym3:
    """Upper triangle of a symmetric 3x3 array (the lower triangle is ignored)."""
    r0, r1, r2 = m.tolist()
    return (r0[0], r0[1], r0[2], r1[1], r1[2], r2[2])


def sym_to_matrix(s: Sym3) -> FloatArray:
    """A new, read-only 3x3 array of ``s``."""
    xx, xy, xz, yy, yz, zz = s
    arr = np.array(((xx, xy, xz), (xy, yy, yz), (xz, yz, zz)), dtype=np.float64)
    arr.setflags(write=False)
    return arr


def sym_isotropic(variance: float) -> Sym3:
    """``variance * I``."""
    return (variance, 0.0, 0.0, variance, 0.0, variance)


def sym_add(a: Sym3, b: Sym3) -> Sym3:
    """``a + b``: the covariance of a difference of two independent estimates."""
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2], a[3] + b[3], a[4] + b[4], a[5] + b[5])


def sym_trace(s: Sym3) -> float:
    """Trace [m^2 for a position covariance]."""
    return s[0] + s[3] + s[5]


def sym_inverse(s: Sym3) -> Sym3:
    """Inverse of a symmetric positive-definite 3x3 matrix.

    Through the factorisation ``S = L D L^T`` (unit lower ``L``, diagonal ``D``), which is
    backward stable for SPD matrices; the adjugate formula loses about four more digits
    on ill-conditioned covariances.
    """
    a, b, c, d, e, f = s
    l21 = b / a
    l31 = c / a
    d2 = d - b * l21
    l32 = (e - c * l21) / d2
    d3 = f - c * l31 - l32 * l32 * d2
    m31 = l21 * l32 - l31  # rows of L^-1: (1, 0, 0), (-l21, 1, 0), (m31, -l32, 1)
    i1 = 1.0 / a
    i2 = 1.0 / d2
    i3 = 1.0 / d3
    return (
        i1 + l21 * l21 * i2 + m31 * m31 * i3,
        -l21 * i2 - l32 * m31 * i3,
        m31 * i3,
        i2 + l32 * l32 * i3,
        -l32 * i3,
        i3,
    )


def predict_static(cov: Sym3, dt: float, rate: float, max_variance: float) -> Sym3:
    """Covariance after ``dt`` seconds under the static motion model.

    The mean stays; ``rate * dt`` [m^2] is added to each diagonal entry, but never past
    ``max_variance`` for the largest one. Adding a non-negative multiple of ``I`` keeps the
    matrix symmetric positive definite.
    """
    if dt <= 0.0 or rate <= 0.0:
        return cov
    xx, xy, xz, yy, yz, zz = cov
    room = max_variance - max(xx, yy, zz)
    add = min(rate * dt, room)
    if add <= 0.0:
        return cov
    return (xx + add, xy, xz, yy + add, yz, zz + add)


def kalman_update(mean: Vec3, cov: Sym3, measurement: Vec3, noise_variance: float) -> Fused:
    """Fuse a position measurement with isotropic noise ``noise_variance * I`` [m^2].

    Returns the posterior mean, the posterior covariance and the mean gain (see the module
    docstring for the equations).
    """
    r = noise_variance
    a, b, c, d, e, f = cov
    s_inv = sym_inverse((a + r, b, c, d + r, e, f + r))
    i0, i1, i2, i3, i4, i5 = s_inv
    z0, z1, z2 = measurement
    dx = z0 - mean[0]
    dy = z1 - mean[1]
    dz = z2 - mean[2]
    new_mean = (
        z0 - r * (i0 * dx + i1 * dy + i2 * dz),
        z1 - r * (i1 * dx + i3 * dy + i4 * dz),
        z2 - r * (i2 * dx + i4 * dy + i5 * dz),
    )
    new_cov = (
        r * (i0 * a + i1 * b + i2 * c),
        r * (i0 * b + i1 * d + i2 * e),
        r * (i0 * c + i1 * e + i2 * f),
        r * (i1 * b + i3 * d + i4 * e),
        r * (i1 * c + i3 * e + i4 * f),
        r * (i2 * c + i4 * e + i5 * f),
    )
    gain = 1.0 - r * (i0 + i3 + i5) / 3.0
    return Fused(new_mean, new_cov, min(max(gain, 0.0), 1.0))


def mahalanobis2(mean: Vec3, cov: Sym3, measurement: Vec3, noise_variance: float) -> float:
    """Squared Mahalanobis distance of a measurement from the belief: ``y^T (P + r I)^-1 y``.

    Small when the measurement is what the belief and the sensor noise expect; large when
    the object is not where memory thinks, whatever the noise.
    """
    a, b, c, d, e, f = cov
    r = noise_variance
    i0, i1, i2, i3, i4, i5 = sym_inverse((a + r, b, c, d + r, e, f + r))
    y0, y1, y2 = measurement[0] - mean[0], measurement[1] - mean[1], measurement[2] - mean[2]
    return i0 * y0 * y0 + i3 * y1 * y1 + i5 * y2 * y2 + 2.0 * (i1 * y0 * y1 + i2 * y0 * y2 + i4 * y1 * y2)


def kalman_update_matrix(
    mean: FloatArray, cov: FloatArray, measurement: FloatArray, noise: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """General Kalman update with a full measurement covariance ``noise`` (numpy).

    Uses the Joseph form ``(I - K) P (I - K)^T + K R K^T``, which stays symmetric positive
    semi-definite under rounding.
    """
    s = cov + noise
    k = np.linalg.solve(s.T, cov.T).T
    ik = np.eye(3) - k
    new_mean = mean + k @ (measurement - mean)
    new_cov = ik @ cov @ ik.T + k @ noise @ k.T
    return new_mean, 0.5 * (new_cov + new_cov.T)


def slerp(q0: Quat, q1: Quat, t: float) -> Quat:
    """Spherical linear interpolation from ``q0`` (t=0) to ``q1`` (t=1), shortest arc, unit result."""
    w0, x0, y0, z0 = q0
    w1, x1, y1, z1 = q1
    dot = w0 * w1 + x0 * x1 + y0 * y1 + z0 * z1
    if dot < 0.0:
        w1, x1, y1, z1, dot = -w1, -x1, -y1, -z1, -dot
    if dot > 0.9995:
        s0, s1 = 1.0 - t, t
    else:
        theta = math.acos(min(dot, 1.0))
        sin_theta = math.sin(theta)
        s0 = math.sin((1.0 - t) * theta) / sin_theta
        s1 = math.sin(t * theta) / sin_theta
    w = s0 * w0 + s1 * w1
    x = s0 * x0 + s1 * x1
    y = s0 * y0 + s1 * y1
    z = s0 * z0 + s1 * z1
    n = 1.0 / math.sqrt(w * w + x * x + y * y + z * z)
    return (w * n, x * n, y * n, z * n)


def fuse_orientation(prior: Quat, measured: Quat, gain: float) -> Quat:
    """The fused orientation: ``slerp(prior, measured, gain)`` with the mean Kalman gain."""
    return slerp(prior, measured, gain)
