"""ScanForObject and autonomous gaze selection.

Gaze selection after the dissertation's MemoryX (§2.4.1): look where the requested
objects are most uncertain. Every candidate view is aimed at the believed position of one
object; a view's score sums, over every object whose believed position falls inside the
camera's view cone from there, the object's pose uncertainty (the standard deviation
``sqrt(trace(Sigma))`` [m]) times its localization priority, with objects that were not
requested counting ``other_weight`` as much. A view covering several uncertain objects
therefore beats a view of one. Views already taken are not chosen again.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from skills.interface import RobotInterface
from skills.statechart.behaviour import StateContext
from skills.states.base import RobotAction, vector

__all__ = [
    "SCAN_BEHAVIOURS",
    "GazeChoice",
    "GazeObject",
    "LookAndPerceive",
    "SelectView",
    "in_view_cone",
    "select_gaze",
]


@dataclass(frozen=True)
class GazeObject:
    """What gaze selection knows of one object: believed position [m], uncertainty [m], priority."""

    name: str
    position: tuple[float, float, float]
    uncertainty: float
    priority: float


@dataclass(frozen=True)
class GazeChoice:
    """The chosen view: aimed at ``target``'s position, seeing ``covered``, worth ``score``."""

    target: str
    point: tuple[float, float, float]
    covered: tuple[str, ...]
    score: float


def in_view_cone(
    eye: Sequence[float], aim: Sequence[float], point: Sequence[float], half_angle: float
) -> bool:
    """Whether ``point`` lies within ``half_angle`` [rad] of the line of sight from ``eye`` to ``aim``."""
    e = np.asarray(eye, dtype=float)
    a = np.asarray(aim, dtype=float) - e
    p = np.asarray(point, dtype=float) - e
    na, np_ = float(np.linalg.norm(a)), float(np.linalg.norm(p))
    if na < 1e-9 or np_ < 1e-9:
        return True
    return float(a @ p) / (na * np_) >= math.cos(half_angle)


def select_gaze(
    objects: Sequence[GazeObject],
    requested: Sequence[str],
    eye: Sequence[float],
    half_angle: float,
    *,
    other_weight: float,
    visited: Sequence[str] = (),
) -> GazeChoice | None:
    """The best view for finding ``requested`` objects, or None when no requested object is left.

    Candidate views aim at requested objects not in ``visited``.
    """
    wanted = set(requested)
    best: GazeChoice | None = None
    for target in objects:
        if target.name not in wanted or target.name in visited:
            continue
        covered = [o for o in objects if in_view_cone(eye, target.position, o.position, half_angle)]
        score = sum(o.uncertainty * o.priority * (1.0 if o.name in wanted else other_weight) for o in covered)
        if best is None or score > best.score + 1e-12:
            best = GazeChoice(target.name, target.position, tuple(sorted(o.name for o in covered)), score)
    return best


def gaze_objects(robot: RobotInterface) -> list[GazeObject]:
    """Every object working memory holds, as gaze selection sees it."""
    out = []
    for o in robot.memory.working.objects():
        if o.attached_to is not None:
            continue
        cov = np.asarray(o.covariance, dtype=float)
        pos = np.asarray(o.pose.position, dtype=float)
        out.append(
            GazeObject(
                o.name,
                (float(pos[0]), float(pos[1]), float(pos[2])),
                math.sqrt(max(float(np.trace(cov)), 0.0)),
                float(o.priority),
            )
        )
    return out


class SelectView(RobotAction):
    """Inputs: ``objects`` (list of names to find), ``found`` (list), ``visited`` (list),
    ``other_weight``, ``fov_share`` (share of the camera's smaller half angle used as the
    view cone), ``max_views``.

    Events: ``View`` (outputs ``point``, ``visited``), ``AllFound``, ``Exhausted``.
    """

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        wanted = [str(n) for n in ctx.input["objects"]]
        found = {str(n) for n in ctx.input["found"]}
        visited = [str(n) for n in ctx.input["visited"]]
        missing = [n for n in wanted if n not in found]
        if not missing:
            return "AllFound"
        if len(visited) >= int(ctx.input["max_views"]):
            return "Exhausted"
        half = min(robot.field_of_view()) * float(ctx.input["fov_share"])
        choice = select_gaze(
            gaze_objects(robot),
            missing,
            robot.head_position(),
            half,
            other_weight=float(ctx.input["other_weight"]),
            visited=visited,
        )
        if choice is None:
            return "Exhausted"
        ctx.set_output("point", list(choice.point))
        ctx.set_output("visited", [*visited, choice.target])
        return "View"


class LookAndPerceive(RobotAction):
    """Inputs: ``point`` (vector3), ``look_time`` [s], ``found`` (list so far).
    Event: ``Looked`` (output ``found``: the list extended by what this look saw)."""

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        robot.look_at(vector(ctx.input["point"], "LookAndPerceive.point").tolist())
        seen = robot.perceive(float(ctx.input["look_time"]))
        found = sorted({*(str(n) for n in ctx.input["found"]), *seen})
        ctx.set_output("found", found)
        return "Looked"


SCAN_BEHAVIOURS = {"SelectView": SelectView, "LookAndPerceive": LookAndPerceive}
