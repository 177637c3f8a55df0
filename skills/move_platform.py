"""MovePlatformToLandmark's states: plan a path over the navigation graph, follow it, check arrival.

The path starts at the landmark nearest to where the robot localizes itself and follows
the graph's shortest path; the base drives straight from waypoint to waypoint. A segment
the base cannot finish (something in the way) ends in ``Blocked``; running past the
skill's time budget ends in ``Timeout``; the final pose is checked against the landmark.
"""

from __future__ import annotations

import math

from skills.geometry import yaw_difference
from skills.interface import RobotInterface
from skills.statechart.behaviour import StateContext
from skills.states.base import RobotAction

__all__ = ["MOVE_BEHAVIOURS", "CheckArrival", "FollowPath", "PlanPath", "landmark_pose", "position_sigma"]


def landmark_pose(robot: RobotInterface, name: str) -> tuple[float, float, float]:
    """Where the base stands at landmark (or placement location) ``name``."""
    node = robot.memory.prior.navigation.node(name)
    return float(node.x), float(node.y), float(node.yaw)


class PlanPath(RobotAction):
    """Inputs: ``target`` (a landmark). Events: ``Planned`` (output ``waypoints``: list of
    landmark names, the start excluded), ``NoPath``."""

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        nav = robot.memory.prior.navigation
        target = str(ctx.input["target"])
        goal = nav.node(target)
        if goal.node_type != "landmark" and goal.landmark:
            target = goal.landmark
        x, y, _ = robot.base_pose()
        start = min(nav.landmarks(), key=lambda n: math.hypot(n.x - x, n.y - y)).name
        try:
            path = nav.shortest_path(start, target)
        except Exception:  # networkx raises its own NetworkXNoPath
            return self.failed(ctx, "NoPath", f"no path from {start} to {target} in the navigation graph")
        sx, sy, _ = landmark_pose(robot, start)
        if path and path[0] == start and math.hypot(sx - x, sy - y) < float(ctx.input["at_start"]):
            path = path[1:]
        ctx.set_output("waypoints", list(path) if path else [target])
        return "Planned"


class FollowPath(RobotAction):
    """Inputs: ``waypoints`` (landmark names), ``speed`` [m/s], ``segment_timeout`` [s],
    ``timeout`` [s] (for the whole path). Events: ``Arrived``, ``Blocked``, ``Timeout``."""

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        deadline = robot.now() + float(ctx.input["timeout"])
        for name in ctx.input["waypoints"]:
            if ctx.cancelled.is_set():
                return "Cancelled"
            left = deadline - robot.now()
            if left <= 0:
                return "Timeout"
            x, y, yaw = landmark_pose(robot, str(name))
            res = robot.move_base(
                x,
                y,
                yaw,
                speed=float(ctx.input["speed"]),
                timeout=min(float(ctx.input["segment_timeout"]), left),
            )
            if not res.success:
                if robot.now() >= deadline - 1e-6:
                    robot.stop()
                    return self.failed(ctx, "Timeout", f"the path to {name} took longer than its timeout")
                robot.stop()
                return self.failed(ctx, "Blocked", f"the base did not arrive at {name}: {res.reason}")
        return "Arrived"


def position_sigma(robot: RobotInterface) -> float:
    """The base position's largest standard deviation [m] (the long half axis of its 1-sigma ellipse)."""
    cov = robot.base_pose_covariance()
    a, b, d = float(cov[0][0]), float(cov[0][1]), float(cov[1][1])
    return math.sqrt(max(0.5 * (a + d) + math.sqrt(0.25 * (a - d) ** 2 + b * b), 0.0))


class CheckArrival(RobotAction):
    """Inputs: ``target``, ``position_tolerance`` [m], ``yaw_tolerance`` [rad], ``settle`` [s],
    ``relocalize`` [s] (optional, default 0). Events: ``Arrived`` (output ``error`` [m]), ``OffTarget``.

    The pose it compares is the robot's estimate, which is only worth its uncertainty: an
    arrival is confirmed when the estimate is within the tolerance *and* twice the
    position's standard deviation is too (else "within 5 cm" could be 8 cm off). An
    estimate too uncertain is given up to ``relocalize`` seconds of standing still, in
    which the base's scans against the map fix it; one still too uncertain is OffTarget,
    with the reason.
    """

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        robot.wait(float(ctx.input["settle"]))
        tolerance = float(ctx.input["position_tolerance"])
        budget = float(ctx.input.get("relocalize") or 0.0)
        waited = 0.0
        while 2.0 * position_sigma(robot) > tolerance and waited < budget:
            step = min(0.25, budget - waited)
            robot.wait(step)
            waited += step
        sigma = position_sigma(robot)
        tx, ty, tyaw = landmark_pose(robot, str(ctx.input["target"]))
        x, y, yaw = robot.base_pose()
        err = math.hypot(tx - x, ty - y)
        ctx.set_output("error", err)
        if 2.0 * sigma > tolerance:
            return self.failed(
                ctx,
                "OffTarget",
                f"the base does not know where it stands at {ctx.input['target']} to within "
                f"{tolerance:.3f} m (2 sigma {2.0 * sigma:.3f} m after {waited:.1f} s of relocalizing)",
            )
        ok = err <= float(ctx.input["position_tolerance"]) and abs(yaw_difference(yaw, tyaw)) <= float(
            ctx.input["yaw_tolerance"]
        )
        if not ok:
            return self.failed(ctx, "OffTarget", f"the base stopped {err:.3f} m from {ctx.input['target']}")
        return "Arrived"


MOVE_BEHAVIOURS = {"PlanPath": PlanPath, "FollowPath": FollowPath, "CheckArrival": CheckArrival}
