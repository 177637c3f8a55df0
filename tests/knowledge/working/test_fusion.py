"""Property tests of the Kalman fusion and the static prediction (knowledge.working.fusion).

Properties, for a prior N(x, P) (P symmetric positive definite) and a measurement z with
isotropic noise r I:

* the posterior covariance is symmetric positive definite, and P - P' is positive
  semi-definite (the update never adds uncertainty), so the trace never grows;
* "between prior and measurement": for diagonal P, every coordinate of the estimate lies
  between the prior's and the measurement's; for isotropic P = p I, the estimate lies on
  the segment from x to z; for any P, the estimate is no farther from x than z is in P's
  Mahalanobis metric, and no farther from z than x is in R's metric (the estimate
  minimises the sum of both squared distances);
* the closed form equals the general numpy Kalman update, and the squared Mahalanobis
  distance equals ``y^T (P + r I)^-1 y`` computed with numpy;
* a confident localization far outside a well-known belief restarts it there (the object
  was moved); a near one, a doubtful one or one of a held object is averaged in.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from knowledge.geometry import Pose
from knowledge.working import WorkingMemory
from knowledge.working.fusion import (
    kalman_update,
    kalman_update_matrix,
    mahalanobis2,
    predict_static,
    slerp,
    sym_from_matrix,
    sym_isotropic,
    sym_to_matrix,
    sym_trace,
)

coord = st.floats(-10.0, 10.0, allow_nan=False)
vec3 = st.tuples(coord, coord, coord)
variance = st.floats(1e-6, 4.0)
noise = st.floats(1e-6, 1.0)


@st.composite
def spd(draw: st.DrawFn) -> np.ndarray:
    """A symmetric positive-definite 3x3 matrix with eigenvalues in [1e-6, ~4]."""
    angles = draw(st.tuples(*[st.floats(-math.pi, math.pi)] * 3))
    eig = np.array(draw(st.tuples(variance, variance, variance)))
    a, b, c = angles
    rz = np.array([[math.cos(a), -math.sin(a), 0], [math.sin(a), math.cos(a), 0], [0, 0, 1]])
    ry = np.array([[math.cos(b), 0, math.sin(b)], [0, 1, 0], [-math.sin(b), 0, math.cos(b)]])
    rx = np.array([[1, 0, 0], [0, math.cos(c), -math.sin(c)], [0, math.sin(c), math.cos(c)]])
    r = rz @ ry @ rx
    m = r @ np.diag(eig) @ r.T
    return 0.5 * (m + m.T)


def _assert_spd(m: np.ndarray) -> None:
    assert np.array_equal(m, m.T)
    assert np.all(np.linalg.eigvalsh(m) > 0.0)
    np.linalg.cholesky(m)


@given(vec3, spd(), vec3, noise)
def test_posterior_covariance_is_symmetric_positive_definite_and_not_larger(x, p, z, r) -> None:
    fused = kalman_update(x, sym_from_matrix(p), z, r)
    post = sym_to_matrix(fused.covariance)
    _assert_spd(post)
    shrink = np.linalg.eigvalsh(p - post)
    assert shrink.min() >= -1e-9 * max(1.0, float(np.abs(p).max()))
    assert sym_trace(fused.covariance) <= float(np.trace(p)) * (1 + 1e-12)
    assert np.all(np.linalg.eigvalsh(post) <= r * (1 + 1e-9))


@given(vec3, spd(), vec3, noise)
def test_closed_form_matches_general_kalman_update(x, p, z, r) -> None:
    # cond(S) reaches 4e6 here (S = P + r I), far worse than in the memory itself (r >= 1e-4 m^2).
    fused = kalman_update(x, sym_from_matrix(p), z, r)
    mean, cov = kalman_update_matrix(np.array(x), p, np.array(z), r * np.eye(3))
    scale = max(1.0, float(np.abs(np.array(z) - np.array(x)).max()))
    np.testing.assert_allclose(fused.mean, mean, rtol=1e-7, atol=1e-9 * scale)
    np.testing.assert_allclose(sym_to_matrix(fused.covariance), cov, rtol=1e-7, atol=1e-12)
    k = p @ np.linalg.inv(p + r * np.eye(3))
    assert math.isclose(fused.gain, float(np.trace(k)) / 3.0, rel_tol=1e-8, abs_tol=1e-12)
    assert 0.0 <= fused.gain < 1.0


@given(vec3, st.tuples(variance, variance, variance), vec3, noise)
def test_estimate_between_prior_and_measurement_per_axis_for_diagonal_covariance(x, diag, z, r) -> None:
    fused = kalman_update(x, (diag[0], 0.0, 0.0, diag[1], 0.0, diag[2]), z, r)
    for xi, zi, ei in zip(x, z, fused.mean, strict=True):
        tol = 1e-12 * max(1.0, abs(xi), abs(zi))
        assert min(xi, zi) - tol <= ei <= max(xi, zi) + tol


@given(vec3, variance, vec3, noise)
def test_estimate_on_segment_for_isotropic_covariance(x, p, z, r) -> None:
    fused = kalman_update(x, sym_isotropic(p), z, r)
    xa, za, ea = np.array(x), np.array(z), np.array(fused.mean)
    # e = x + k (z - x) with k = p / (p + r) in [0, 1]
    k = p / (p + r)
    np.testing.assert_allclose(ea, xa + k * (za - xa), rtol=1e-9, atol=1e-9)
    d = za - xa
    if float(d @ d) > 1e-12:
        t = float((ea - xa) @ d / (d @ d))
        assert -1e-9 <= t <= 1 + 1e-9
        assert np.linalg.norm(np.cross(ea - xa, d)) <= 1e-7 * max(1.0, float(np.linalg.norm(d)) ** 2)


@given(vec3, spd(), vec3, noise)
def test_estimate_between_prior_and_measurement_in_mahalanobis_sense(x, p, z, r) -> None:
    fused = kalman_update(x, sym_from_matrix(p), z, r)
    xa, za, ea = np.array(x), np.array(z), np.array(fused.mean)
    p_inv = np.linalg.inv(p)
    tol = 1e-6
    assert (ea - xa) @ p_inv @ (ea - xa) <= (za - xa) @ p_inv @ (za - xa) * (1 + tol) + tol
    assert (ea - za) @ (ea - za) / r <= (za - xa) @ (za - xa) / r * (1 + tol) + tol


@given(vec3, spd(), st.lists(st.tuples(vec3, noise), min_size=2, max_size=12))
def test_repeated_measurements_shrink_the_covariance(x, p, measurements) -> None:
    cov = sym_from_matrix(p)
    mean = x
    traces = [sym_trace(cov)]
    for z, r in measurements:
        fused = kalman_update(mean, cov, z, r)
        mean, cov = fused.mean, fused.covariance
        _assert_spd(sym_to_matrix(cov))
        traces.append(sym_trace(cov))
    assert all(b <= a * (1 + 1e-12) for a, b in itertools.pairwise(traces))
    assert traces[-1] < traces[0]


@given(spd(), st.floats(0.0, 1e4), st.floats(0.0, 1e-2), st.floats(0.5, 10.0))
def test_static_prediction_grows_isotropically_up_to_the_cap(p, dt, rate, cap) -> None:
    cov = sym_from_matrix(p)
    pred = predict_static(cov, dt, rate, cap)
    grown = sym_to_matrix(pred) - p
    _assert_spd(sym_to_matrix(pred))
    add = grown[0, 0]
    np.testing.assert_allclose(grown, add * np.eye(3), atol=1e-12)
    largest = float(max(p[0, 0], p[1, 1], p[2, 2]))
    expected = max(0.0, min(rate * dt, cap - largest))
    assert math.isclose(add, expected, rel_tol=1e-9, abs_tol=1e-12)


@settings(max_examples=50)
@given(
    st.tuples(*[st.floats(-1, 1)] * 4).filter(lambda q: sum(v * v for v in q) > 0.1),
    st.tuples(*[st.floats(-1, 1)] * 4).filter(lambda q: sum(v * v for v in q) > 0.1),
    st.floats(0.0, 1.0),
)
def test_slerp_is_unit_and_hits_its_endpoints(a, b, t) -> None:
    na, nb = math.sqrt(sum(v * v for v in a)), math.sqrt(sum(v * v for v in b))
    q0 = tuple(v / na for v in a)
    q1 = tuple(v / nb for v in b)
    q = slerp(q0, q1, t)  # type: ignore[arg-type]
    assert math.isclose(sum(v * v for v in q), 1.0, rel_tol=1e-12)
    start = slerp(q0, q1, 0.0)  # type: ignore[arg-type]
    end = slerp(q0, q1, 1.0)  # type: ignore[arg-type]
    assert abs(abs(float(np.dot(start, q0))) - 1.0) < 1e-9
    assert abs(abs(float(np.dot(end, q1))) - 1.0) < 1e-9
    # the angle to q0 grows linearly in t along the shortest arc
    total = 2 * math.acos(min(1.0, abs(float(np.dot(q0, q1)))))
    part = 2 * math.acos(min(1.0, abs(float(np.dot(q0, q)))))
    assert abs(part - t * total) < 1e-6


def test_memory_fusion_converges_and_resists_a_false_positive(memory: WorkingMemory) -> None:
    memory.add_object("cup1", "cup", Pose.make((1.0, 0.0, 0.8)))
    traces = [memory.object("cup1").covariance_trace]
    for k in range(10):
        obj = memory.localize("cup1", Pose.make((1.1, 0.0, 0.8)), 0.9, 1.0 + k * 0.01)
        traces.append(obj.covariance_trace)
    assert all(b < a for a, b in itertools.pairwise(traces))
    assert abs(memory.object("cup1").position[0] - 1.1) < 2e-3
    before = memory.object("cup1").position.copy()
    after = memory.localize("cup1", Pose.make((2.1, 0.0, 0.8)), 0.1, 1.2).position
    assert float(np.linalg.norm(after - before)) < 0.01


def test_confidence_sets_the_measurement_noise(check_class) -> None:
    low = WorkingMemory(check_class)
    high = WorkingMemory(check_class)
    for mem in (low, high):
        mem.add_object("cup1", "cup", Pose.make((0.0, 0.0, 0.0)))
    a = low.localize("cup1", Pose.make((0.1, 0.0, 0.0)), 0.2, 0.0)
    b = high.localize("cup1", Pose.make((0.1, 0.0, 0.0)), 1.0, 0.0)
    assert a.position[0] < b.position[0]
    assert a.covariance_trace > b.covariance_trace
    r = low.config.measurement_variance(0.2)
    p = low.config.initial_variance
    assert math.isclose(a.position[0], 0.1 * p / (p + r), rel_tol=1e-9)


def test_orientation_moves_by_the_mean_gain(memory: WorkingMemory) -> None:
    memory.add_object("cup1", "cup", Pose.make((0.0, 0.0, 0.0)))
    measured = Pose.from_xyz_yaw(0.0, 0.0, 0.0, 1.0)
    obj = memory.localize("cup1", measured, 1.0, 0.0)
    p = memory.config.initial_variance
    gain = p / (p + memory.config.measurement_variance(1.0))
    assert math.isclose(obj.pose.yaw, gain * 1.0, rel_tol=1e-9)


@given(vec3, spd(), vec3, noise)
def test_mahalanobis_distance_matches_numpy(x, p, z, r) -> None:
    y = np.array(z) - np.array(x)
    expected = float(y @ np.linalg.solve(p + r * np.eye(3), y))
    got = mahalanobis2(x, sym_from_matrix(p), z, r)
    assert got >= 0.0
    assert math.isclose(got, expected, rel_tol=1e-6, abs_tol=1e-9)


def _well_known(memory: WorkingMemory, sightings: int = 100) -> None:
    memory.add_object("cup1", "cup", Pose.make((1.0, 0.0, 0.8)))
    for k in range(sightings):
        memory.localize("cup1", Pose.make((1.0, 0.0, 0.8)), 0.9, 1.0 + k * 0.1)


def test_a_confident_far_localization_restarts_the_belief_where_it_was_seen(memory: WorkingMemory) -> None:
    """A bottle knocked off the counter: one sighting on the floor moves the belief there."""
    _well_known(memory)
    fallen = Pose.from_xyz_yaw(1.3, 0.1, 0.05, 1.2)
    obj = memory.localize("cup1", fallen, 0.8, 20.0)
    assert math.dist(obj.position, fallen.position) < 1e-9
    assert math.isclose(obj.pose.yaw, 1.2, rel_tol=1e-9)
    # as uncertain as half the jump: it may still be moving (a fall is seen mid-air)
    jump = math.dist((1.0, 0.0, 0.8), fallen.position)
    assert np.allclose(obj.covariance, (jump / 2) ** 2 * np.eye(3), rtol=0.05)
    assert obj.last_seen == 20.0
    settled = memory.localize("cup1", fallen, 0.8, 20.1)  # seen again where it lies: sure again
    assert settled.covariance[0, 0] < 2 * memory.config.measurement_variance(0.8)


def test_near_doubtful_or_held_localizations_are_averaged_in(memory: WorkingMemory) -> None:
    _well_known(memory)
    near = memory.localize("cup1", Pose.make((1.06, 0.0, 0.8)), 0.9, 11.0)  # inside jump_distance
    assert 1.0 < near.position[0] < 1.03
    before = memory.object("cup1").position.copy()
    doubtful = memory.localize("cup1", Pose.make((1.6, 0.0, 0.8)), 0.3, 11.1)  # below jump_confidence
    assert float(np.linalg.norm(doubtful.position - before)) < 0.05
    memory.add_agent("robot", "robot", Pose.make((0.0, 0.0, 0.0)), time=11.2)
    memory.attach("cup1", "robot", time=11.2)
    held = memory.localize("cup1", Pose.make((1.6, 0.0, 0.8)), 0.9, 11.3)
    assert held.position[0] < 1.3  # a held object follows its holder; a far sighting is averaged
