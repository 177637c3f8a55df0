"""Matching a planar laser scan against the robot's floor map: a pose fix with a covariance.

Why a module of its own: it is the pure half of localization. It knows a map (boxes on
the floor plan, as the robot's knowledge describes the furniture at the scanner's
height) and a scan (beam angles in the base frame and measured ranges), never the
simulator, so the same code can be tested on synthetic scans and on the MuJoCo kitchen.

The match is a Gauss-Newton fit in range space: at the current guess every beam is cast
against the map (ray against the boxes' edges), the residual is measured minus expected
range, and the pose is corrected with the analytic Jacobian of the expected range (for
a beam hitting an edge of unit normal ``n`` along direction ``u`` at range ``r``:
``∂r/∂(x, y) = -n / (n·u)`` and ``∂r/∂yaw = -r (n·u⊥) / (n·u)``). Beams that see what
the map lacks (a person, a chair moved, a door opened, an object on the floor) are left
out by a gate on the residual, set by the guess's uncertainty and narrowing over the
iterations, and grazing hits are left
out because their range is unstable. The covariance of the fix is the Gauss-Newton one,
``σ² (JᵀJ)⁻¹``, inflated as if only :attr:`MatchConfig.independent_beams` beams were
independent (neighbouring beams share the map's errors), and regularised along
directions the scan does not constrain (one straight wall says nothing about the
position along it).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from knowledge.geometry import FloatArray
from sim.errors import SimError
from sim.pose_filter import wrap_angle

__all__ = ["FloorMap", "MapBox", "MapDoor", "MatchConfig", "ScanMatch", "cast_scan", "match_scan"]


INSIDE = 0.02  #: [m] a beam ending this far inside a cabinet's footprint saw into it


@dataclass(frozen=True)
class MapBox:
    """A rectangle of the floor plan: centre (x, y) [m], half extents [m] along its own axes, yaw [rad]."""

    center: tuple[float, float]
    half: tuple[float, float]
    yaw: float = 0.0
    name: str = ""

    def __post_init__(self) -> None:
        if not (self.half[0] > 0.0 and self.half[1] > 0.0):
            raise SimError(f"map box {self.name!r}: half extents must be positive, got {self.half}")


@dataclass(frozen=True)
class MapDoor:
    """A door of the map: the box that is its panel when shut, the box of the cabinet it
    closes (the door is on the cabinet's -y face, in the cabinet's frame), its hinge (x, y)
    [m], and the radius [m] of the floor it sweeps (the panel's width, with a margin)."""

    box: int
    cabinet: int
    hinge: tuple[float, float]
    radius: float


class FloorMap:
    """The furniture's cross-section at the scanner's height, as line segments (each box's four edges).

    Args:
        boxes: the rectangles of the map.
        doors: which boxes are doors, drawn shut (:func:`match_scan` finds out whether they are).

    Raises:
        SimError: a door naming a box the map does not have.
    """

    def __init__(self, boxes: list[MapBox], doors: tuple[MapDoor, ...] = ()) -> None:
        self.boxes = tuple(boxes)
        for door in doors:
            if not (0 <= door.box < len(self.boxes) and 0 <= door.cabinet < len(self.boxes)):
                raise SimError(
                    f"map door: box {door.box} or cabinet {door.cabinet} out of range; "
                    f"the map has {len(self.boxes)} boxes"
                )
        self.doors = tuple(doors)
        starts, ends = [], []
        for box in self.boxes:
            c, s = math.cos(box.yaw), math.sin(box.yaw)
            hx, hy = box.half
            corners = [
                (box.center[0] + c * px - s * py, box.center[1] + s * px + c * py)
                for px, py in ((hx, hy), (-hx, hy), (-hx, -hy), (hx, -hy))
            ]
            for i in range(4):
                starts.append(corners[i])
                ends.append(corners[(i + 1) % 4])
        self.starts = np.array(starts, dtype=float).reshape(-1, 2)
        self.edges = np.array(ends, dtype=float).reshape(-1, 2) - self.starts
        lengths = np.linalg.norm(self.edges, axis=1) if len(self.edges) else np.zeros(0)
        self.normals = (
            np.column_stack([-self.edges[:, 1], self.edges[:, 0]]) / np.maximum(lengths, 1e-12)[:, None]
        )


@dataclass(frozen=True)
class MatchConfig:
    """How the scan matcher weighs and gates beams.

    ``range_sigma`` [m]: the scanner's range noise. A beam counts in an iteration when its
    residual is within ``gate_sigmas`` standard deviations of what the guess's uncertainty
    and the range noise allow it (the guess's position sd plus its yaw sd times the range,
    the guess's part shrunk by ``gate_shrink`` per iteration as the fit converges),
    clipped to [``min_gate``, ``max_gate``] [m]: the filter's prediction is good to a few
    millimetres between two scans, and gates wider than it lets beams that see an open
    door pull the fit (a fixed 30 cm gate did, by 7 cm at the open fridge).
    ``min_inliers``: fewer matched beams give no fix. ``min_incidence``: |cos| of the angle
    between beam and edge normal below which a hit is grazing. ``independent_beams``: the
    covariance is inflated as if no more beams than this were independent.
    ``prior_sigma`` (x, y [m], yaw [rad]): the regulariser along directions the scan leaves
    free. ``guess_sigma``: the guess's uncertainty when the caller gives none.
    """

    range_sigma: float = 0.01
    gate_sigmas: float = 3.0
    gate_shrink: tuple[float, ...] = (1.0, 0.5, 0.25, 0.25)
    min_gate: float = 0.03
    max_gate: float = 0.3
    min_inliers: int = 12
    min_incidence: float = 0.25
    independent_beams: int = 20
    prior_sigma: tuple[float, float, float] = (1.0, 1.0, 0.5)
    guess_sigma: tuple[float, float, float] = (0.1, 0.1, 0.05)
    converged: float = 1e-4  #: [m or rad] a step this small ends the iterations

    def __post_init__(self) -> None:
        if self.range_sigma <= 0 or not self.gate_shrink or not 0 < self.min_gate <= self.max_gate:
            raise SimError(
                f"scan match range_sigma must be positive, gate_shrink non-empty and "
                f"0 < min_gate <= max_gate; got {self.range_sigma}, {self.gate_shrink}, "
                f"{self.min_gate}, {self.max_gate}"
            )
        if self.min_inliers < 3 or self.independent_beams < 1:
            raise SimError(
                f"scan match needs min_inliers >= 3 and independent_beams >= 1, "
                f"got {self.min_inliers}, {self.independent_beams}"
            )


@dataclass(frozen=True)
class ScanMatch:
    """A pose fix: the pose (x, y, yaw) the scan fits best, its covariance, beams used, rms [m]."""

    pose: FloatArray
    covariance: FloatArray
    inliers: int
    rms: float


def cast_scan(
    floor: FloorMap, pose: FloatArray, angles: FloatArray, max_range: float
) -> tuple[FloatArray, FloatArray]:
    """Expected ranges of beams at ``angles`` (base frame) from the scanner at ``pose``.

    Returns the ranges (``inf`` where a beam hits nothing within ``max_range``) and the
    index of the map edge each beam hits (-1: none).
    """
    phi = float(pose[2]) + np.asarray(angles, dtype=float)
    u = np.column_stack([np.cos(phi), np.sin(phi)])
    n = len(u)
    if len(floor.edges) == 0:
        return np.full(n, np.inf), np.full(n, -1, dtype=np.int64)
    a = floor.starts - np.asarray(pose[:2], dtype=float)  # (S, 2) edge starts from the origin
    # a beam from outside a box meets one of the edges facing it first: the others (normals
    # point inwards) are left out, which halves the work
    facing = np.nonzero(np.sum(floor.normals * a, axis=1) > 0.0)[0]
    a, e = a[facing], floor.edges[facing]
    denom = u[:, None, 0] * e[None, :, 1] - u[:, None, 1] * e[None, :, 0]  # cross(u, e)
    cross_ae = a[:, 0] * e[:, 1] - a[:, 1] * e[:, 0]  # (S,)
    with np.errstate(divide="ignore", invalid="ignore"):
        r = cross_ae[None, :] / denom
        t = (a[None, :, 0] * u[:, None, 1] - a[None, :, 1] * u[:, None, 0]) / denom
    valid = (np.abs(denom) > 1e-12) & (r > 1e-6) & (t >= 0.0) & (t <= 1.0) & (r <= max_range)
    r = np.where(valid, r, np.inf)
    idx = np.argmin(r, axis=1)
    best = r[np.arange(n), idx]
    hit = np.isfinite(best)
    return best, np.where(hit, facing[idx], -1)


def match_scan(
    floor: FloorMap,
    guess: FloatArray,
    angles: FloatArray,
    ranges: FloatArray,
    max_range: float,
    config: MatchConfig | None = None,
    guess_covariance: FloatArray | None = None,
) -> ScanMatch | None:
    """The pose near ``guess`` at which the measured ``ranges`` fit the map best, or None.

    ``ranges``: one per beam angle, ``inf`` (or >= ``max_range``) where the beam returned
    nothing. ``guess_covariance``: how uncertain the guess is (3x3; the filter's prediction),
    which sets how far each beam may be off (:class:`MatchConfig`). None when fewer than
    :attr:`MatchConfig.min_inliers` beams match.
    """
    cfg = config or MatchConfig()
    if guess_covariance is None:
        guess_covariance = np.diag(np.square(cfg.guess_sigma))
    p = np.asarray(guess_covariance, dtype=float)
    pos_var = float(np.max(np.linalg.eigvalsh(p[:2, :2])))
    yaw_var = max(float(p[2, 2]), 0.0)
    angles = np.asarray(angles, dtype=float)
    measured = np.asarray(ranges, dtype=float)
    if angles.shape != measured.shape or angles.ndim != 1:
        raise SimError(
            f"scan: {angles.shape} beam angles for {measured.shape} ranges; they must be equal 1-D"
        )
    returned = np.isfinite(measured) & (measured < max_range)
    # only beams that returned can be matched: cast just those (half the beams in a room)
    angles, measured = angles[returned], measured[returned]
    pose = np.asarray(guess, dtype=float).copy()
    if floor.doors:
        keep = _shut_doors_only(floor, pose, angles, measured, max_range, cfg.min_gate)
        angles, measured = angles[keep], measured[keep]
    prior_info = np.diag([1.0 / s**2 for s in cfg.prior_sigma])
    jac = np.zeros((0, 3))
    res = np.zeros(0)
    for shrink in cfg.gate_shrink:
        spread = np.sqrt(cfg.range_sigma**2 + shrink**2 * (pos_var + measured**2 * yaw_var))
        gate = np.clip(cfg.gate_sigmas * spread, cfg.min_gate, cfg.max_gate)
        jac, res = _linearize(floor, pose, angles, measured, max_range, gate, cfg.min_incidence)
        if len(res) < cfg.min_inliers:
            return None
        info = jac.T @ jac / cfg.range_sigma**2
        step = np.linalg.solve(info + prior_info, jac.T @ res / cfg.range_sigma**2)
        pose = pose + step
        pose[2] = wrap_angle(float(pose[2]))
        if float(np.max(np.abs(step))) < cfg.converged:
            break
    # The last linearization stands for the fit: its step was the smallest, and casting the
    # beams once more would cost a fifth of the match. Its residuals are those before the
    # step, an upper bound on the fit's rms.
    rms = float(np.sqrt(np.mean(res**2)))
    inflate = max(1.0, len(res) / cfg.independent_beams)
    sigma = max(cfg.range_sigma, rms)
    info = jac.T @ jac / (sigma**2 * inflate) + prior_info
    cov = np.linalg.inv(info)
    return ScanMatch(pose, 0.5 * (cov + cov.T), len(res), rms)


def _shut_doors_only(
    floor: FloorMap, pose: FloatArray, angles: FloatArray, measured: FloatArray, max_range: float, gate: float
) -> FloatArray:
    """Which beams to match, given what the scan says of each door: all but an open door's.

    A door is open when most beams the map sends to its shut panel see beyond it. Then the
    beams at the panel, and those that end on the floor it sweeps (the swung panel, the
    cabinet's inside), are left out: at the open fridge they made the fit slide 3.6 cm and
    1.5 degrees into a false match that 3 cm gates did not stop.
    """
    expected, edge = cast_scan(floor, pose, angles, max_range)
    box = np.where(edge >= 0, edge // 4, -1)
    phi = float(pose[2]) + angles
    ends = np.asarray(pose[:2], dtype=float) + measured[:, None] * np.column_stack([np.cos(phi), np.sin(phi)])
    keep = np.ones(len(angles), dtype=bool)
    for door in floor.doors:
        on = box == door.box
        if int(on.sum()) < 3 or float(np.mean(measured[on] > expected[on] + gate)) <= 0.5:
            continue  # shut (or not in view): its panel is a surface like any other
        cab = floor.boxes[door.cabinet]
        c, s = math.cos(cab.yaw), math.sin(cab.yaw)
        dx, dy = ends[:, 0] - cab.center[0], ends[:, 1] - cab.center[1]
        lx, ly = c * dx + s * dy, -s * dx + c * dy
        # the floor in front of the cabinet the panel swings over, and the cabinet's inside;
        # not the cabinet's outer faces, which stand where the map has them
        swept = (ly < -cab.half[1] + INSIDE) & (
            np.hypot(ends[:, 0] - door.hinge[0], ends[:, 1] - door.hinge[1]) < door.radius
        )
        inside = (np.abs(lx) < cab.half[0] - INSIDE) & (np.abs(ly) < cab.half[1] - INSIDE)
        keep &= ~(on | swept | inside)
    return keep


def _linearize(
    floor: FloorMap,
    pose: FloatArray,
    angles: FloatArray,
    measured: FloatArray,
    max_range: float,
    gate: FloatArray,
    min_incidence: float,
) -> tuple[FloatArray, FloatArray]:
    """Jacobian rows and residuals (measured - expected) of the beams within their ``gate``."""
    expected, edge = cast_scan(floor, pose, angles, max_range)
    use = edge >= 0
    idx = np.nonzero(use)[0]
    phi = float(pose[2]) + angles[idx]
    u = np.column_stack([np.cos(phi), np.sin(phi)])
    u_perp = np.column_stack([-np.sin(phi), np.cos(phi)])
    n = floor.normals[edge[idx]]
    nu = np.sum(n * u, axis=1)
    res = measured[idx] - expected[idx]
    keep = (np.abs(nu) >= min_incidence) & (np.abs(res) <= gate[idx])
    n, nu, u_perp, r, res = n[keep], nu[keep], u_perp[keep], expected[idx][keep], res[keep]
    jac = np.column_stack([-n[:, 0] / nu, -n[:, 1] / nu, -r * np.sum(n * u_perp, axis=1) / nu])
    return jac, res
