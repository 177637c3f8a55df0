"""Data association: do detections without identities find the right instances?

Scene: the dinner kitchen with two identical plates and three cups (red, green, blue) on
the sideboard, the robot standing in front of it, perception at 10 Hz into a working
memory that starts empty (every instance is made from detections and named by class).
Perception runs with its default rates: misses, ghosts and class confusions included.

- moved in view: between two looks the simulated person moves each object with
  probability one half by up to 10 cm (the world's act, logged as the person's; objects
  keep clear of one another). A detection counts as associated with the right instance
  when that instance was made from the same true object at its first sighting (the
  bench's map instance -> true object; memory never sees it). Target >= 98 %.
- swapped out of view: the robot looks away, the person swaps the two plates and the red
  and green cups, three seconds later the robot looks back for two seconds. Target: no
  instance lost and none duplicated (the plates may trade instances: no sensor can tell
  identical plates apart; the cups may not, their colours tell them apart).
- ``--look-timing``: one look (rays, recognizer, association, fusion, the rest of a
  perception cycle) on the dinner scene with the scenario's beliefs in memory, from the
  sideboard and from the counter; median and 90th percentile. Target: median <= 5 ms.

``python -m bench.association_bench [--seeds N] [--looks N] [--look-timing] [--no-write]``
"""

from __future__ import annotations

import argparse
import math
import os
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")

import numpy as np

from bench.report import median, write_section
from knowledge.geometry import Pose
from knowledge.prior.ontology import Ontology
from knowledge.scenario import load_scenario, load_scenario_text
from knowledge.working import WorkingMemory
from sim.observations import PerceptionConfig, Seen
from sim.perception import Perception
from sim.scripts import go_to
from sim.session import Simulation

SCENE = """
scenario: association_bench
extends: dinner
world:
  objects:
    - {name: blue_cup, on: sideboard, xy: [-0.1, 2.22]}
"""

#: The objects the person moves and the bench scores.
MOVED = ("red_cup", "green_cup", "blue_cup", "plate_1", "plate_2")
SIDEBOARD_VIEW = (0.0, 2.1, 0.9)
CLEARANCE = 0.02  #: [m] kept between two objects' footprints when the person moves one
MAX_STEP = 0.10  #: [m] the most an object moves between two looks


@dataclass
class Score:
    """One seed's counts."""

    detections: int = 0
    right: int = 0
    ghosts: int = 0
    ghost_instances: int = 0  #: ghost detections memory took into an instance (made or existing)
    ghosts_planned: int = 0
    duplicates: int = 0
    left_out: int = 0  #: detections of real objects that memory left out as doubtful
    moves: int = 0
    swap_lost: int = 0
    swap_duplicated: int = 0
    swap_cups_right: bool = True
    swap_plates_traded: bool = False
    notes: list[str] = field(default_factory=list)


def _ontology() -> Ontology:
    return Ontology.open(Path(tempfile.mkdtemp(prefix="assoc-bench-")))


def _radius(sim: Simulation, name: str) -> float:
    dims = sim.world.objects[name].geometry.dims
    return float(dims[0])


def _person_moves(sim: Simulation, rng: np.random.Generator) -> int:
    """Each object with probability 1/2 by up to 10 cm, on the sideboard, clear of the others."""
    top = sim.world.world.location("sideboard").surface
    assert top is not None
    moved = 0
    for name in MOVED:
        if rng.random() >= 0.5:
            continue
        here = sim.world.object_position(name)[:2]
        for _try in range(10):
            angle = rng.uniform(-math.pi, math.pi)
            step = rng.uniform(0.02, MAX_STEP)
            xy = here + step * np.array([math.cos(angle), math.sin(angle)])
            r = _radius(sim, name)
            inside = (
                abs(xy[0] - top.center[0]) <= top.size[0] / 2 - r - 0.02
                and abs(xy[1] - top.center[1]) <= top.size[1] / 2 - r - 0.02
            )
            clear = all(
                np.linalg.norm(xy - sim.world.object_position(o)[:2]) >= r + _radius(sim, o) + CLEARANCE
                for o in MOVED
                if o != name
            )
            if inside and clear and abs(xy[0]) <= 0.55:  # stays in the camera's view
                assert sim.human is not None
                sim.human.move_object(name, "sideboard", (float(xy[0]), float(xy[1])))
                moved += 1
                break
    return moved


def _look(perception: Perception, memory: WorkingMemory, truth_of: dict[str, str], score: Score) -> None:
    """One perception cycle, scored against the bench's first-sight map. Every detection
    of the look counts (perception's history has them all): a ghost, one of a real object
    that memory left out as doubtful, or an association, right or not."""
    first = len(perception.history)
    seen = perception.update_memory(memory)
    made = perception.history[first:]
    score.ghosts += sum(d.truth_name is None for d in made)
    taken = sum(s.detection.truth_name is not None for s in seen)
    score.left_out += sum(d.truth_name is not None for d in made) - taken
    _score_look(seen, truth_of, score)


def _score_look(seen: list[Seen], truth_of: dict[str, str], score: Score) -> None:
    """Score one look's associations against the bench's first-sight map."""
    for s in seen:
        truth = s.detection.truth_name
        if truth is None:
            score.ghost_instances += 1
            continue
        score.detections += 1
        inst = s.instance
        if inst not in truth_of:
            if truth in truth_of.values():  # the object has an instance already: a duplicate
                score.duplicates += 1
                truth_of[inst] = truth
                continue
            truth_of[inst] = truth
        if truth_of[inst] == truth:
            score.right += 1


def run_seed(seed: int, looks: int, onto: Ontology) -> Score:
    """One seed: ``looks`` looks with the person moving things, then the swap out of view."""
    spec = load_scenario_text(SCENE).world
    sim = Simulation.from_world(spec, seed=seed)
    sim.reset(seed)
    rng = np.random.default_rng(1000 + seed)
    if not go_to(sim, "sideboard").success:
        raise SystemExit(f"seed {seed}: the robot did not reach the sideboard")
    sim.control.look_at(SIDEBOARD_VIEW)
    sim.world.step(0.5)
    perception = Perception(sim.world, PerceptionConfig(), np.random.default_rng(seed))
    memory = WorkingMemory(onto.check_class, is_a=onto.is_a)
    truth_of: dict[str, str] = {}
    score = Score()
    for _ in range(looks):
        _look(perception, memory, truth_of, score)
        score.moves += _person_moves(sim, rng)
        sim.world.step(0.1)
    for _ in range(10):  # the last moves seen
        _look(perception, memory, truth_of, score)
        sim.world.step(0.1)
    ghost_names = {o.name for o in memory.objects()} - set(truth_of)
    score.ghosts_planned = sum(memory.object(n).plannable for n in ghost_names)
    before = {o.name: o.class_name for o in memory.objects() if o.plannable and o.name in truth_of}
    # swapped out of view
    sim.control.set_head(math.pi / 2 + 0.3, 0.3)
    sim.world.step(0.5)
    where = {n: sim.world.object_position(n)[:2].copy() for n in MOVED}
    assert sim.human is not None
    for a, b in (("plate_1", "plate_2"), ("red_cup", "green_cup")):
        sim.human.move_object(a, "sideboard", (float(where[b][0]), float(where[b][1])))
        sim.human.move_object(b, "sideboard", (float(where[a][0]), float(where[a][1])))
    for _ in range(25):
        perception.update_memory(memory)
        sim.world.step(0.1)
    sim.control.look_at(SIDEBOARD_VIEW)
    swap_truth: dict[str, set[str]] = {}
    for _ in range(20):
        for s in perception.update_memory(memory):
            if s.detection.truth_name is not None:
                swap_truth.setdefault(s.instance, set()).add(s.detection.truth_name)
        sim.world.step(0.1)
    after = {o.name: o for o in memory.objects()}
    score.swap_lost = sum(1 for n in before if n not in after or not after[n].plannable)
    new = [n for n, o in after.items() if n not in before and o.plannable and n in swap_truth]
    score.swap_duplicated = len(new)
    for n in new:
        score.notes.append(f"after the swap: {n} ({after[n].class_name}) from {sorted(swap_truth[n])}")
    for inst, truths in swap_truth.items():
        cup = truth_of.get(inst) in {"red_cup", "green_cup", "blue_cup"}
        if inst in before and cup and truths != {truth_of[inst]}:
            score.swap_cups_right = False
        if inst in before and truth_of.get(inst) in {"plate_1", "plate_2"} and truths - {truth_of[inst]}:
            score.swap_plates_traded = True
    return score


def look_timing(repeats: int) -> dict[str, float]:
    """Milliseconds per perception cycle on the dinner scene with its beliefs in memory."""
    onto = _ontology()
    scenario = load_scenario("dinner")
    sim = Simulation.from_world(scenario.world, seed=0)
    sim.reset(0)
    memory = WorkingMemory(onto.check_class, is_a=onto.is_a)
    for belief in scenario.beliefs.objects:
        p = sim.world.object_position(belief.name)
        memory.add_object(
            belief.name,
            belief.class_name,
            Pose.make(tuple(float(v) for v in p)),
            np.eye(3) * 0.03**2,
            time=0.0,
        )
    x, y, yaw = sim.control.base_pose()
    memory.add_agent("robot", "robot", Pose.from_xyz_yaw(x, y, 0.0, yaw), hands=("left_hand", "right_hand"))
    perception = Perception(sim.world, PerceptionConfig(), np.random.default_rng(0))
    out: dict[str, float] = {}
    cycle: list[float] = []
    bare: list[float] = []
    counts: list[int] = []
    for place, view in (("sideboard", SIDEBOARD_VIEW), ("counter", (2.0, 2.1, 0.9))):
        go_to(sim, place)
        sim.control.look_at(view)
        sim.world.step(0.3)
        for _ in range(repeats):
            t0 = time.perf_counter()
            seen = perception.update_memory(memory)
            cycle.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            perception.look()
            bare.append(time.perf_counter() - t0)
            counts.append(len(seen))
            sim.world.step(0.1)
    out["median_ms"] = median(cycle) * 1000
    out["p90_ms"] = float(np.percentile(cycle, 90)) * 1000
    out["look_only_ms"] = median(bare) * 1000
    out["detections"] = median([float(c) for c in counts])
    out["looks"] = float(len(cycle))
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--seeds", type=int, default=5)
    parser.add_argument(
        "--looks", type=int, default=150, help="looks with the person moving things, per seed"
    )
    parser.add_argument("--look-timing", action="store_true", help="also time one look on the dinner scene")
    parser.add_argument("--timing-repeats", type=int, default=150)
    parser.add_argument("--no-write", action="store_true", help="print only; leave docs/BENCHMARKS.md alone")
    args = parser.parse_args()
    onto = _ontology()
    scores = []
    for seed in range(args.seeds):
        s = run_seed(seed, args.looks, onto)
        scores.append(s)
        print(
            f"seed {seed}: {s.right}/{s.detections} right ({100 * s.right / max(s.detections, 1):.1f} %), "
            f"{s.duplicates} duplicates, {s.ghosts} ghosts ({s.ghosts_planned} planned), {s.moves} moves; "
            f"swap: {s.swap_lost} lost, {s.swap_duplicated} duplicated, cups right {s.swap_cups_right}, "
            f"plates traded {s.swap_plates_traded}",
            flush=True,
        )
        for note in s.notes:
            print("   ", note)
    total = sum(s.detections for s in scores)
    right = sum(s.right for s in scores)
    share = 100 * right / max(total, 1)
    lost = sum(s.swap_lost for s in scores)
    dup = sum(s.swap_duplicated for s in scores)
    rows = [
        "| part | figure | target |",
        "|---|---|---|",
        f"| moved in view (<= 10 cm between looks) | {right} of {total} detections with the right instance "
        f"({share:.1f} %) | >= 98 % |",
        "| ... of the wrong ones: detections that made a second (tentative) instance for an object | "
        f"{sum(s.duplicates for s in scores)} | |",
        "| ... detections of real objects left out as doubtful (confusions, glimpses; not associated) | "
        f"{sum(s.left_out for s in scores)} | |",
        "| ghosts (false positives) / taken into an instance / entered plans | "
        f"{sum(s.ghosts for s in scores)} / {sum(s.ghost_instances for s in scores)} / "
        f"{sum(s.ghosts_planned for s in scores)} | 0 in plans |",
        f"| swapped out of view: instances lost / duplicated | {lost} / {dup} | 0 / 0 |",
        f"| ... cups (colours) kept their instances | {sum(s.swap_cups_right for s in scores)} of "
        f"{len(scores)} seeds | |",
        f"| ... the identical plates traded instances | {sum(s.swap_plates_traded for s in scores)} of "
        f"{len(scores)} seeds | (allowed) |",
    ]
    timing_line = ""
    if args.look_timing:
        t = look_timing(args.timing_repeats)
        timing_line = (
            "\nOne look on the dinner scene (scenario beliefs in memory, from the sideboard and the "
            f"counter, {int(t['looks'])} looks, median {t['detections']:.0f} detections): full perception "
            "cycle "
            f"(rays, recognizer, association, fusion, expected-but-missed rays, pose and joints) median "
            f"**{t['median_ms']:.2f} ms**, 90th percentile {t['p90_ms']:.2f} ms; the recognizer's look alone "
            f"{t['look_only_ms']:.2f} ms. Target: median <= 5 ms.\n"
        )
        print(timing_line.strip())
    body = (
        "## Data association\n\n"
        f"Two identical plates and three cups on the sideboard, {len(scores)} seeds x {args.looks} looks at "
        "10 Hz, perception at its default rates (misses 2 %, a ghost in 2 % of looks, class confusions 1 %), "
        "memory starting empty; the person moves objects by up to 10 cm between looks "
        f"({sum(s.moves for s in scores)} moves in all).\n\n" + "\n".join(rows) + "\n" + timing_line
    )
    print(body)
    if not args.no_write:
        write_section("association", body)


if __name__ == "__main__":
    main()
