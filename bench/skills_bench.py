"""Reliability of the robot skills in the simulated dinner kitchen, judged by ground truth.

Every trial runs a skill's statechart on the simulated robot from a seeded start and
compares the outcome the skill reported with the simulator's ground truth: a reported
Success that ground truth contradicts is a *false success* (the figure that must stay
zero). Trials per skill (fixed seeds from ``seed0``; ``n`` per object for the grasps):

* grasp: every graspable dinner object, from reachable placements on the sideboard and
  the counter (the fridge objects are put there too), the placement jittered by a few
  centimetres per trial; counted apart, the fridge objects from the fridge shelf with
  the door open (toppling a neighbour on the packed shelf fails the trial), the salad
  bowl by its rim, and the set-up grasps of the other trials;
* place: the object just grasped, onto another spot of its surface;
* move: between random pairs of landmarks; judged within 5 cm and 5 degrees;
* open / close: the fridge door (close starts from the opened door);
* pour: the corn can from the counter into the salad bowl; judged by the share of
  particles that ends in the bowl (target >= 80 %);
* hand over, stir, wipe (no reliability target). A stir is a true success when the whisk
  is still held, the bowl stands where it stood, and at least half of the 12 grains put in
  the bowl moved 1 cm or more relative to it (``sim.stirring``); a wipe when the sponge is
  still held and the dirt the simulator spread over the counter (``sim.dirt``) was wiped
  off over at least 80 % of the strip one stroke covers (stroke length x the sponge's
  width).

Also: simulated seconds per action and the ratio of simulated to wall time (target:
>= 20x). Run ``python -m bench.skills_bench [--trials N] [--seed S]``; tables are written
to docs/BENCHMARKS.md, section ``skills``.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import shutil
import statistics
import sys
import tempfile
import time
from collections import defaultdict
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import mujoco
import numpy as np

from bench.report import write_section
from executive.report import MIXED_SHARE
from knowledge.geometry import Pose
from knowledge.memory import RobotMemory
from knowledge.prior import Ontology
from knowledge.scenario import load_scenario
from knowledge.scenario.loader import load_scenario_text
from knowledge.scenario.model import Scenario
from sim.dirt import spread_dirt
from sim.ground_truth import ground_truth, particles_inside
from sim.robot_interface import SimRobot
from sim.scene import build_world
from sim.stirring import track_stirring
from sim.world import DOOR_OPEN_ANGLE, KitchenWorld
from skills.library import SkillResult, run_skill

#: object -> (support location, x, y) of its reachable placement for the grasp trials
PLACEMENTS: dict[str, tuple[str, float, float]] = {
    "red_cup": ("sideboard", -0.5, 2.05),
    "green_cup": ("sideboard", -0.3, 2.05),
    "milk": ("sideboard", -0.63, 2.05),
    "juice": ("sideboard", 0.62, 2.05),
    "blue_cup": ("counter", 1.45, 2.05),
    "corn": ("counter", 1.6, 2.05),
    "oil": ("counter", 2.08, 2.05),
    "sponge": ("counter", 2.3, 2.05),
    "whisk": ("counter", 2.55, 2.05),
}
#: objects no grasp handles: too wide for the 12 cm hand and too flat for a grasp from above
NOT_GRASPABLE = {
    "plate_1": "26 cm wide, 2 cm high",
    "plate_2": "26 cm wide, 2 cm high",
}
#: objects whose place orientation is lying (ground truth's "upright" does not apply)
LYING = {"whisk"}
#: yaw [rad] of a placement where the scenario turns the object (the whisk's handle toward the robot)
YAW = {"whisk": 1.5708}
JITTER = 0.015  #: [m] placement jitter per trial
LANDMARKS = ("sideboard", "counter", "dining_table", "fridge")


@dataclass
class Trial:
    skill: str
    case: str
    reported: bool
    truth: bool
    sim: float
    wall: float
    extra: float = math.nan


@dataclass
class Bench:
    world: KitchenWorld
    home: Path
    trials: list[Trial] = field(default_factory=list)

    def robot(self, seed: int, scenario: str = "dinner") -> SimRobot:
        memory = RobotMemory.open(self.home, load_scenario(scenario))
        return SimRobot(self.world, memory, seed=seed)

    def grains_robot(self, seed: int) -> SimRobot:
        """The robot in the dinner kitchen with grains in the salad bowl (for the stir trials)."""
        if self._grains is None:
            scenario = load_scenario_text(GRAINS_IN_BOWL, "skills-bench")
            world = build_world(scenario.world)
            self._grains = (scenario, world)
        scenario, world = self._grains
        return SimRobot(world, RobotMemory.open(self.home, scenario), seed=seed)

    _grains: tuple[Scenario, KitchenWorld] | None = None

    verbose: bool = False
    heading_errors: list[float] = field(default_factory=list)  #: move trials' final |yaw error| [rad]

    def record(self, skill: str, case: str, res: SkillResult, truth: bool, extra: float = math.nan) -> Trial:
        t = Trial(skill, case, res.success, truth, res.sim_seconds, res.wall_seconds, extra)
        self.trials.append(t)
        if self.verbose and not (t.reported and t.truth):
            print(
                f"  {skill} {case}: reported {res.outcome}, truth {truth}: {res.reason or '-'}",
                file=sys.stderr,
            )
        return t


def _put(robot: SimRobot, name: str, location: str, x: float, y: float, yaw: float) -> None:
    """Set-up (not a skill): put the object at (x, y) on ``location`` in its class's place
    orientation (the whisk lies, as the scenario has it) turned by ``yaw``; the robot is
    told it is about there, and has looked."""
    world = robot.world
    geometry = world.objects[name].geometry
    place = np.asarray(geometry.place_quat, dtype=float)
    turn = np.array([math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)])
    quat = np.zeros(4)
    mujoco.mju_mulQuat(quat, turn, place)
    rot = np.zeros(9)
    mujoco.mju_quat2Mat(rot, quat)
    up = rot.reshape(3, 3)[2]  # world z in the object's axes
    if geometry.kind == "box":
        half = float(np.abs(up) @ np.asarray(geometry.dims[:3], dtype=float))
    else:  # a cylinder: radius dims[0], half-height dims[1] along its z axis
        half = (
            abs(float(up[2])) * geometry.dims[1]
            + math.sqrt(max(1.0 - float(up[2]) ** 2, 0.0)) * geometry.dims[0]
        )
    z = robot.memory.scenario.support_height(location) + half + 0.002
    world.set_object_pose(name, (x, y, z), quat.tolist())
    world.step(0.3)
    _tell_and_look(robot, name, (x, y, z))


def _tell_and_look(robot: SimRobot, name: str, where: tuple[float, float, float]) -> None:
    """Set-up: tell memory, vaguely, that ``name`` is about at ``where`` (as a person would),
    then look there. Perception names nothing, so the sightings are associated with that
    belief; without it (an object never seen, or its belief removed) the look made a
    tentative instance of another name and the trial's skill found no ``name``."""
    working = robot.memory.working
    cls = robot.world.object_info(name).class_name
    if working.has_object(name):
        working.remove_object(name)
    working.add_object(name, cls, Pose.make(where), np.eye(3) * 0.1**2, existence=0.5)
    robot.look_at(robot.world.object_position(name).tolist())
    robot.perceive(0.5)


def _move(robot: SimRobot, target: str) -> SkillResult:
    return run_skill(robot, "MovePlatformToLandmark", {"target": target})


def grasp_and_place(b: Bench, n: int, seed0: int) -> None:
    """``n`` trials per object (the objects take turns, seed by seed)."""
    names = list(PLACEMENTS)
    for i in range(n * len(names)):
        seed = seed0 + i
        rng = np.random.default_rng(seed)
        name = names[i % len(names)]
        location, x, y = PLACEMENTS[name]
        robot = b.robot(seed)
        try:
            if location != "sideboard":
                _move(robot, location)
            dx, dy = rng.uniform(-JITTER, JITTER, 2)
            _put(robot, name, location, x + dx, y + dy, YAW.get(name, 0.0) + float(rng.uniform(-0.3, 0.3)))
            res = run_skill(robot, "GraspObject", {"object": name})
            truth = ground_truth(robot.world).objects[name]
            b.record("grasp", name, res, truth.held_by == res.outputs.get("hand", "?"))
            hand = str(res.outputs.get("hand", ""))
            if res.success and truth.held_by == hand:
                pres = run_skill(robot, "PlaceObject", {"hand": hand, "object": name, "location": location})
                t2 = ground_truth(robot.world).objects[name]
                upright = t2.upright or name in LYING  # a lying object's "upright" is lying
                b.record("place", name, pres, t2.held_by is None and t2.on == location and upright)
        finally:
            robot.close()
            robot.memory.close()


FRIDGE_OBJECTS = ("juice", "milk", "corn", "oil")
STIR_BOWL_SHIFT = 0.03  #: [m] the most a stir may move the bowl it stirs in
#: The dinner scenario with 12 grains in the salad bowl: what a stir has to move.
GRAINS_IN_BOWL = """
scenario: dinner_grains_in_bowl
extends: dinner
world:
  objects:
    - {name: salad_bowl, particles: 12}
"""
WIPE_STROKE = 0.2  #: [m] WipeStrokes' stroke length in the simulated robot's profile
WIPE_SHARE = 0.8  #: share of one stroke's strip that must be wiped clean


def fridge(b: Bench, n: int, seed0: int) -> None:
    """Grasp from the fridge shelf with the door open (scenario ``dinner_fridge_open``), as
    placed; ``n`` trials per object."""
    for i in range(n * len(FRIDGE_OBJECTS)):
        seed = seed0 + i
        name = FRIDGE_OBJECTS[i % len(FRIDGE_OBJECTS)]
        robot = b.robot(seed, "dinner_fridge_open")
        try:  # set-up: the world was built closed; open the door as the scenario variant has it
            robot.world.set_door_angle("fridge_door", DOOR_OPEN_ANGLE)
            _move(robot, "fridge")
            # set-up: told where it stands (the corn and the oil were never seen), a look in
            x, y, z = (float(v) for v in robot.world.object_position(name))
            _tell_and_look(robot, name, (x, y, z))
            res = run_skill(robot, "GraspObject", {"object": name, "location": "fridge_shelf"})
            objects = ground_truth(robot.world).objects
            # the shelf is packed: a grasp that topples a neighbour fails, whatever it holds
            standing = all(objects[o].upright for o in FRIDGE_OBJECTS if o != name)
            held = objects[name].held_by == res.outputs.get("hand", "?")
            b.record("grasp", f"{name} (fridge shelf)", res, held and standing)
        finally:
            robot.close()
            robot.memory.close()


def bowl(b: Bench, n: int, seed0: int) -> None:
    """The salad bowl by its rim, as the demo moves it: from the counter with one hand onto the
    sideboard, from there with the other hand onto the dining table (hands alternate per trial)."""
    for i in range(n):
        seed = seed0 + i
        first, second = ("left_hand", "right_hand") if i % 2 == 0 else ("right_hand", "left_hand")
        robot = b.robot(seed)
        try:
            for hand, start, goal in ((first, "counter", "sideboard"), (second, "sideboard", "dining_table")):
                if not _move(robot, start).success:
                    break
                res = run_skill(robot, "GraspObject", {"object": "salad_bowl", "hand": hand})
                held = ground_truth(robot.world).objects["salad_bowl"].held_by == hand
                b.record("grasp", f"salad_bowl ({start}, rim)", res, held)
                if not (res.success and held) or not _move(robot, goal).success:
                    break
                pres = run_skill(
                    robot, "PlaceObject", {"hand": hand, "object": "salad_bowl", "location": goal}
                )
                t = ground_truth(robot.world).objects["salad_bowl"]
                b.record(
                    "place", f"salad_bowl -> {goal}", pres, t.held_by is None and t.on == goal and t.upright
                )
                if not pres.success:
                    break
        finally:
            robot.close()
            robot.memory.close()


def move(b: Bench, n: int, seed0: int) -> None:
    for i in range(n):
        seed = seed0 + i
        rng = np.random.default_rng(seed)
        robot = b.robot(seed)
        try:
            start, goal = rng.choice(LANDMARKS, 2, replace=False)
            if start != "sideboard":
                _move(robot, str(start))
            res = _move(robot, str(goal))
            x, y, yaw = ground_truth(robot.world).robot_pose
            node = robot.memory.prior.navigation.node(str(goal))
            err = math.hypot(x - node.x, y - node.y)
            dyaw = abs(math.atan2(math.sin(yaw - node.yaw), math.cos(yaw - node.yaw)))
            b.record("move", f"{start}->{goal}", res, err < 0.05 and dyaw < math.radians(5), err)
            b.heading_errors.append(dyaw)
        finally:
            robot.close()
            robot.memory.close()


def doors(b: Bench, n: int, seed0: int) -> None:
    for i in range(n):
        seed = seed0 + i
        robot = b.robot(seed)
        try:
            _move(robot, "fridge")
            res = run_skill(robot, "OpenDoor", {"hand": "left_hand", "door": "fridge_door"})
            angle = robot.world.door_angle("fridge_door")
            b.record("open", "fridge_door", res, angle > 1.4, angle)
            if not res.success:  # set-up for the close trial: the door as a person would leave it open
                robot.human.open_door("fridge_door", 1.85)
                robot.world.step(1.2)
                _move(robot, "fridge")
            res = run_skill(robot, "CloseDoor", {"hand": "left_hand", "door": "fridge_door"})
            angle = robot.world.door_angle("fridge_door")
            b.record(
                "close", "fridge_door", res, not ground_truth(robot.world).doors["fridge_door"].open, angle
            )
        finally:
            robot.close()
            robot.memory.close()


def _setup_grasp(b: Bench, robot: SimRobot, name: str, purpose: str) -> SkillResult:
    """A grasp that sets up another skill's trial, counted like every other grasp trial
    (a set-up grasp counted only when it failed would bias the grasp figures)."""
    g = run_skill(robot, "GraspObject", {"object": name})
    held = ground_truth(robot.world).objects[name].held_by
    b.record("grasp", f"{name} ({purpose} set-up)", g, held is not None and held == g.outputs.get("hand"))
    if g.success and held is None:  # a false success: the trial it sets up cannot run
        return dataclasses.replace(g, outcome="Failure", reason="set-up: ground truth says nothing is held")
    return g


def pour(b: Bench, n: int, seed0: int) -> None:
    for i in range(n):
        seed = seed0 + i
        rng = np.random.default_rng(seed)
        robot = b.robot(seed)
        try:
            _move(robot, "counter")
            dx, dy = rng.uniform(-JITTER, JITTER, 2)
            _put(robot, "corn", "counter", 1.6 + dx, 2.05 + dy, 0.0)
            g = _setup_grasp(b, robot, "corn", "pour")
            if not g.success:
                continue
            total = sum(particles_inside(robot.world, "corn").values())
            res = run_skill(
                robot,
                "Pour",
                {
                    "hand": str(g.outputs["hand"]),
                    "source": "corn",
                    "target": "salad_bowl",
                    "ingredient": "corn",
                },
            )
            share = particles_inside(robot.world, "salad_bowl").get("corn", 0) / max(total, 1)
            b.record("pour", "corn->salad_bowl", res, share >= 0.8, share)
        finally:
            robot.close()
            robot.memory.close()


def others(b: Bench, n: int, seed0: int) -> None:
    for i in range(n):
        seed = seed0 + i
        robot = b.robot(seed)
        try:  # hand over a cup
            g = _setup_grasp(b, robot, "green_cup", "hand-over")
            if g.success:
                _move(robot, "dining_table")
                res = run_skill(
                    robot,
                    "HandOver",
                    {"hand": str(g.outputs["hand"]), "object": "green_cup", "receiver": "human_hand"},
                )
                b.record(
                    "handover",
                    "green_cup",
                    res,
                    ground_truth(robot.world).objects["green_cup"].held_by == "human_hand",
                )
        finally:
            robot.close()
            robot.memory.close()
        robot = b.grains_robot(seed)
        try:  # stir with the whisk in the bowl with grains
            _move(robot, "counter")
            g = _setup_grasp(b, robot, "whisk", "stir")
            if g.success:
                hand = str(g.outputs["hand"])
                bowl = robot.world.object_position("salad_bowl").copy()
                track_stirring(robot.world, "salad_bowl")  # the world follows its grains from now
                res = run_skill(robot, "Stir", {"hand": hand, "tool": "whisk", "container": "salad_bowl"})
                truth = ground_truth(robot.world)
                t = truth.objects
                moved = truth.stirring["salad_bowl"].moved_share
                shift = float(np.linalg.norm(robot.world.object_position("salad_bowl")[:2] - bowl[:2]))
                # a stir that pushes the bowl away, or leaves the grains where they lay, failed
                ok = (
                    t["whisk"].held_by == hand
                    and t["salad_bowl"].upright
                    and shift < STIR_BOWL_SHIFT
                    and moved >= MIXED_SHARE
                )
                b.record("stir", "whisk", res, ok, moved)
                pres = run_skill(
                    robot, "PlaceObject", {"hand": hand, "object": "whisk", "location": "counter"}
                )
                t2 = ground_truth(robot.world).objects["whisk"]
                # counted apart from place's figure: see docs/skills.md, Known limits
                b.record("place after stir", "whisk", pres, t2.held_by is None and t2.on == "counter")
        finally:
            robot.close()
            robot.memory.close()
        robot = b.robot(seed)
        try:  # wipe the counter with the sponge
            _move(robot, "counter")
            g = _setup_grasp(b, robot, "sponge", "wipe")
            if g.success:
                hand = str(g.outputs["hand"])
                dirt = spread_dirt(robot.world, "counter")  # the simulator's dirt, unseen by the robot
                res = run_skill(robot, "Wipe", {"hand": hand, "tool": "sponge", "location": "counter"})
                dims = robot.world.objects["sponge"].geometry.dims
                strip = WIPE_STROKE * 2 * min(dims[0], dims[1])
                held = ground_truth(robot.world).objects["sponge"].held_by == hand
                b.record(
                    "wipe", "sponge", res, held and dirt.area_removed >= WIPE_SHARE * strip, dirt.area_removed
                )
        finally:
            robot.close()
            robot.memory.close()


def _table(trials: list[Trial], key: Callable[[Trial], str], header: str, extra: str | None = None) -> str:
    groups: dict[str, list[Trial]] = defaultdict(list)
    for t in trials:
        groups[key(t)].append(t)
    cols = (
        f"| {header} | trials | reported success | true success | false successes | false failures "
        "| sim s/action (median) | sim s (max) | sim/wall |"
    )
    if extra:
        cols += f" {extra} |"
    lines = [cols, "|" + "---|" * (cols.count("|") - 1)]
    for name in sorted(groups):
        g = groups[name]
        sim = [t.sim for t in g]
        row = (
            f"| {name} | {len(g)} | {sum(t.reported for t in g) / len(g):.0%} "
            f"| {sum(t.truth for t in g) / len(g):.0%} "
            f"| {sum(t.reported and not t.truth for t in g)} | {sum(t.truth and not t.reported for t in g)} "
            f"| {statistics.median(sim):.1f} "
            f"| {max(sim):.1f} | {sum(sim) / max(sum(t.wall for t in g), 1e-9):.0f}x |"
        )
        if extra:
            vals = [t.extra for t in g if not math.isnan(t.extra)]
            row += f" {statistics.median(vals):.3f} |" if vals else " - |"
        lines.append(row)
    return "\n".join(lines)


def _move_errors(trials: list[Trial], headings: list[float]) -> str:
    """One line on how far the moves ended off their landmarks (judged within 5 cm and 5 degrees)."""
    errs = [t.extra for t in trials if t.skill == "move" and not math.isnan(t.extra)]
    if not errs or not headings:
        return ""
    deg = [math.degrees(h) for h in headings]
    return (
        f"Move ends: position error median {statistics.median(errs) * 100:.1f} cm, worst "
        f"{max(errs) * 100:.1f} cm; heading error median {statistics.median(deg):.1f} deg, "
        f"worst {max(deg):.1f} deg."
    )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument(
        "--trials",
        type=int,
        default=50,
        help="trials per skill, and per object for the grasps (default 50)",
    )
    parser.add_argument(
        "--others", type=int, default=50, help="trials of hand over, stir and wipe (default 50)"
    )
    parser.add_argument("--seed", type=int, default=1000, help="first seed")
    parser.add_argument(
        "--bowl", type=int, default=26, help="salad bowl trials, two grasps and places each (default 26)"
    )
    parser.add_argument("--no-write", action="store_true", help="print only, do not edit docs/BENCHMARKS.md")
    parser.add_argument("-v", "--verbose", action="store_true", help="print each failed trial's reason")
    parser.add_argument(
        "--only",
        choices=("move", "grasp", "pour", "doors", "fridge", "bowl", "others"),
        default=None,
        help="run one group only (implies --no-write)",
    )
    args = parser.parse_args(argv)
    tmp = Path(tempfile.mkdtemp(prefix="skills-bench-"))
    try:
        Ontology.open(tmp).close()
        first = RobotMemory.open(tmp, load_scenario("dinner"))
        world = build_world(first.scenario.world)
        first.close()
        b = Bench(world, tmp, verbose=args.verbose)
        start = time.perf_counter()
        groups = (
            ("move", move, args.trials),
            ("grasp", grasp_and_place, args.trials),
            ("pour", pour, args.trials),
            ("doors", doors, args.trials),
            ("fridge", fridge, args.trials),
            ("bowl", bowl, args.bowl),
            ("others", others, args.others),
        )
        for label, fn, n in groups:
            if args.only and label != args.only:
                continue
            t0 = time.perf_counter()
            fn(b, n, args.seed)
            print(f"{label}: {n} trials in {time.perf_counter() - t0:.0f} s", file=sys.stderr)
        elapsed = time.perf_counter() - start
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    trials = b.trials
    false = sum(t.reported and not t.truth for t in trials)
    missed = sum(t.truth and not t.reported for t in trials)
    body = "\n\n".join(
        [
            f"{len(trials)} trials in {elapsed:.0f} s wall, seeds {args.seed}..: {args.trials} per "
            f"object for the grasp (and place) from the counter and sideboard and for the grasp from "
            f"the fridge shelf; {args.trials} each of move, open/close and pour (each pour's set-up "
            f"grasp of the corn counted with the grasps); the salad bowl: {args.bowl} runs of two rim "
            f"grasps and places each (counted in grasp and place); hand over, stir, wipe: "
            f"{args.others} each (their set-up grasps counted too). "
            f"**False successes: {false}** (reported Success "
            "while the simulator's ground truth disagrees); "
            f"**false failures: {missed}** (reported failure while ground truth says it worked). "
            "'true success' is ground truth's verdict.",
            "Per skill:\n\n" + _table(trials, lambda t: t.skill, "skill", "median extra"),
            "'median extra': move - final position error [m]; pour - share of the particles in the "
            "target; open/close - final hinge angle [rad]; stir - share of the bowl's grains moved "
            f"1 cm or more relative to it (true success needs {MIXED_SHARE:.0%}, the whisk held and "
            f"the bowl moved less than {STIR_BOWL_SHIFT * 100:.0f} cm); wipe - counter area wiped "
            f"clean of the simulator's dirt [m^2] (true success needs {WIPE_SHARE:.0%} of one "
            f"{WIPE_STROKE * 100:.0f} cm stroke's strip and the sponge held). "
            + _move_errors(trials, b.heading_errors),
            "Grasp per object: reachable placements on the counter and the sideboard (the fridge "
            "objects too), jittered by +-1.5 cm and turned by up to 0.3 rad; `(fridge shelf)`: the "
            "fridge objects where the scenario puts them, door open, hand chosen by the skill (the "
            "one on the door's hinge side), a success only if the other fridge objects still "
            "stand; the salad bowl by its rim with the hand given "
            "(left and right alternate):\n\n"
            + _table([t for t in trials if t.skill == "grasp"], lambda t: t.case, "object"),
            "Place per object (onto another spot of the surface it was grasped from; the bowl "
            "onto the sideboard, then the dining table):\n\n"
            + _table([t for t in trials if t.skill == "place"], lambda t: t.case, "object"),
            "Not graspable: "
            + "; ".join(f"{k} ({v})" for k, v in NOT_GRASPABLE.items())
            + ". Not reachable: the right hand cannot take the juice, milk or corn from the fridge "
            "shelf (the open door's panel stands where the base would have to step for that arm); "
            "such a grasp fails at the base step and leaves the robot where it started.",
        ]
    )
    print(body)
    if not args.no_write and not args.only:
        write_section("skills", body, command="python -m bench.skills_bench")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
