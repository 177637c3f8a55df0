"""The base's pose filter: SE(2) composition, and the EKF's prediction and update as properties."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sim.errors import SimError
from sim.pose_filter import OdometryNoise, PoseEKF, compose, relative, wrap_angle

coord = st.floats(-5.0, 5.0, allow_nan=False)
angle = st.floats(-math.pi, math.pi, allow_nan=False)
poses = st.tuples(coord, coord, angle).map(np.array)
sigmas = st.floats(1e-3, 0.5, allow_nan=False)


@st.composite
def covariances(draw: st.DrawFn) -> np.ndarray:
    """A random symmetric positive definite 3x3 matrix: a rotation of positive variances."""
    sd = np.array([draw(sigmas), draw(sigmas), draw(sigmas)])
    q, _ = np.linalg.qr(
        np.array(draw(st.lists(st.floats(-1, 1), min_size=9, max_size=9))).reshape(3, 3) + np.eye(3) * 3
    )
    return q @ np.diag(sd**2) @ q.T


def _spd(m: np.ndarray) -> bool:
    return bool(np.allclose(m, m.T, atol=1e-12) and np.linalg.eigvalsh(m)[0] > 0.0)


@given(poses, poses)
def test_relative_inverts_compose(a: np.ndarray, b: np.ndarray) -> None:
    back = compose(a, relative(a, b))
    assert np.allclose(back[:2], b[:2], atol=1e-9)
    assert abs(wrap_angle(float(back[2] - b[2]))) < 1e-9


@settings(max_examples=200)
@given(poses, covariances(), poses, covariances())
def test_an_update_keeps_the_covariance_spd_and_never_adds_uncertainty(
    mean: np.ndarray, prior: np.ndarray, measured: np.ndarray, noise: np.ndarray
) -> None:
    ekf = PoseEKF(mean, prior)
    ekf.update(measured, noise)
    assert _spd(ekf.covariance)
    # the posterior is below the prior in the Loewner order (P - P+ is semi-definite)...
    assert np.linalg.eigvalsh(prior - ekf.covariance)[0] > -1e-9 * float(np.max(np.abs(prior)))
    # ... and strictly less uncertain in volume
    assert np.linalg.det(ekf.covariance) < np.linalg.det(prior)
    assert -math.pi <= ekf.mean[2] <= math.pi


@given(poses, covariances(), st.tuples(st.floats(-0.3, 0.3), st.floats(-0.3, 0.3), st.floats(-0.5, 0.5)))
def test_a_prediction_moves_the_mean_by_the_increment_and_adds_the_odometry_noise(
    mean: np.ndarray, prior: np.ndarray, delta: tuple[float, float, float]
) -> None:
    ekf = PoseEKF(mean, prior)
    step = np.array(delta)
    ekf.predict(step, OdometryNoise().covariance(step, 0.05))
    assert np.allclose(ekf.mean, compose(mean, step))
    assert _spd(ekf.covariance)
    # what the motion carries over (the yaw's uncertainty swings the position) plus the
    # odometry's noise: never less than the carried-over part
    th, (dx, dy) = float(mean[2]), step[:2]
    f = np.array(
        [
            [1, 0, -math.sin(th) * dx - math.cos(th) * dy],
            [0, 1, math.cos(th) * dx - math.sin(th) * dy],
            [0, 0, 1],
        ]
    )
    assert np.linalg.eigvalsh(ekf.covariance - f @ prior @ f.T)[0] > -1e-12
    assert ekf.covariance[2, 2] >= prior[2, 2]


def test_an_exact_measurement_pulls_the_mean_to_it_and_a_vague_one_barely() -> None:
    ekf = PoseEKF(np.zeros(3), np.diag([0.01, 0.01, 0.01]))
    ekf.update(np.array([0.1, -0.1, 0.05]), np.eye(3) * 1e-8)
    assert np.allclose(ekf.mean, [0.1, -0.1, 0.05], atol=1e-5)
    vague = PoseEKF(np.zeros(3), np.diag([1e-4, 1e-4, 1e-4]))
    vague.update(np.array([0.1, 0.0, 0.0]), np.eye(3) * 1.0)
    assert abs(vague.mean[0]) < 1e-3


def test_the_yaw_innovation_goes_the_short_way_round() -> None:
    ekf = PoseEKF(np.array([0.0, 0.0, math.pi - 0.01]), np.eye(3) * 0.01)
    nu = ekf.innovation(np.array([0.0, 0.0, -math.pi + 0.01]))
    assert abs(nu[2] - 0.02) < 1e-9


@pytest.mark.parametrize(
    "mean, cov, match",
    [
        ([0.0, 0.0], np.eye(3), "three finite numbers"),
        ([0.0, float("nan"), 0.0], np.eye(3), "three finite numbers"),
        ([0.0, 0.0, 0.0], np.eye(2), "3x3"),
        ([0.0, 0.0, 0.0], np.array([[1.0, 0.5, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]), "symmetric"),
        ([0.0, 0.0, 0.0], np.diag([1.0, 0.0, 1.0]), "positive definite"),
    ],
)
def test_bad_filter_input_is_refused_naming_it(mean: list[float], cov: np.ndarray, match: str) -> None:
    with pytest.raises(SimError, match=match):
        PoseEKF(np.array(mean), cov)


def test_odometry_noise_grows_with_the_motion_not_the_time() -> None:
    noise = OdometryNoise(still_sigma=0.0)
    assert np.all(noise.covariance(np.zeros(3), 10.0) == 0.0)
    short, long = noise.covariance(np.array([0.1, 0, 0]), 0.1), noise.covariance(np.array([1.0, 0, 0]), 0.1)
    assert long[0, 0] > short[0, 0] > 0 and long[2, 2] > short[2, 2] > 0
    with pytest.raises(SimError, match="scale_sigma"):
        OdometryNoise(scale_sigma=-0.1)
