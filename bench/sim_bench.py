"""Speed of the simulated kitchen: scene build time and real-time factor with the robot moving.

Runs, each repeated, medians reported (``python bench/sim_bench.py [--repeats N]``):

- build: the dinner scenario from its YAML file to a settled MuJoCo world.
- tour: the robot drives sideboard -> fridge -> dining table -> counter -> sideboard with
  perception at 10 Hz feeding a working memory (no rendering).
- pick_and_place: look, pick green_cup on the sideboard, carry it to placesetting_1,
  place it, with perception at 10 Hz.
- pour: pick the corn can and pour its 24 particles into the salad bowl (a variant with
  the corn on the counter), with perception at 10 Hz: the worst case, every particle awake.

Real-time factor = simulated seconds / wall-clock seconds. Targets: build <= 1 s, the
dinner scene with the robot moving >= 20x real time.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from collections.abc import Callable
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")
sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import numpy as np

from bench.report import median, write_section
from knowledge.scenario import load_scenario, load_scenario_text
from sim.scripts import go_to, pick_and_place
from sim.session import Simulation
from sim.world import build_world

CORN_ON_COUNTER = """
scenario: corn_on_counter
extends: dinner
world:
  objects:
    - {name: corn, on: counter, xy: [2.2, 2.0]}
"""


def _memory() -> object:
    try:
        from knowledge.working import WorkingMemory

        return WorkingMemory(lambda c: c)
    except ImportError:  # pragma: no cover - the memory package is part of the project
        raise SystemExit("knowledge.working is needed for the perception-into-memory part") from None


def _timed(sim: Simulation, body: Callable[[Simulation], object]) -> tuple[float, float]:
    memory = _memory()
    remove = sim.perception.attach(memory)
    t0, s0 = time.perf_counter(), sim.world.time
    body(sim)
    wall = time.perf_counter() - t0
    remove()
    return sim.world.time - s0, wall


def _tour(sim: Simulation) -> None:
    for place in ("fridge", "dining_table", "counter", "sideboard"):
        go_to(sim, place)


def _pick_place(sim: Simulation) -> None:
    results = pick_and_place(sim, "green_cup", "left_hand", "sideboard", "placesetting_1")
    if not all(r.success for r in results):
        raise SystemExit(f"pick and place failed: {[r.reason for r in results]}")


def _pour(sim: Simulation) -> None:
    sim.control.move_base(2.0, 1.25, 1.5708)
    if not sim.manipulation.pick("right_hand", sim.world.object_position("corn")).success:
        raise SystemExit("pick of the corn failed")
    bowl = sim.world.object_position("salad_bowl")
    sim.manipulation.pour("right_hand", bowl + np.array([0.0, 0.0, 0.1]), mouth=0.04)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--no-write", action="store_true", help="print only; leave docs/BENCHMARKS.md alone")
    args = parser.parse_args()

    scenario = load_scenario("dinner")
    builds = []
    for _ in range(max(args.repeats, 3)):
        t0 = time.perf_counter()
        world = build_world(load_scenario("dinner").world)
        builds.append(time.perf_counter() - t0)
    model = world.model
    particles = sum(len(info.particle_body_ids) for info in world.objects.values())
    load_before = os.getloadavg()[0]

    sim = Simulation.from_world(scenario.world)
    pour_sim = Simulation.from_world(load_scenario_text(CORN_ON_COUNTER).world)
    rows = []
    for label, target, body in (
        ("tour (base driving)", sim, _tour),
        ("pick and place green_cup", sim, _pick_place),
        ("pour corn into the bowl", pour_sim, _pour),
    ):
        factors, sims = [], []
        for seed in range(args.repeats):
            target.reset(seed)
            simulated, wall = _timed(target, body)
            factors.append(simulated / wall)
            sims.append(simulated)
        rows.append((label, median(sims), median(factors), min(factors)))
        print(
            f"{label}: {median(sims):.1f} s simulated, {median(factors):.1f}x real time"
            f" (min {min(factors):.1f}x)"
        )
    print(f"build: first {builds[0]:.3f} s, median {median(builds[1:]):.3f} s (max {max(builds):.3f} s)")
    load = max(load_before, os.getloadavg()[0])

    body = [
        "Dinner scene: "
        f"{model.nbody} bodies, {model.nv} degrees of freedom ({particles} poured particles), timestep "
        f"{model.opt.timestep * 1000:.0f} ms, sleeping islands on; perception at 10 Hz into a working memory;"
        " "
        "no rendering.",
        "",
        "| run | simulated [s] | real-time factor (median) | min | target |",
        "|---|---|---|---|---|",
    ]
    for label, simulated, factor, low in rows:
        body.append(f"| {label} | {simulated:.1f} | {factor:.1f}x | {low:.1f}x | >= 20x |")
    body += [
        "",
        "Scene build from the scenario file (YAML, object models, MjSpec compile, 0.3 s settle): "
        f"first build in the process {builds[0]:.3f} s (reads the object-model YAML), then median "
        f"{median(builds[1:]):.3f} s, max {max(builds):.3f} s over {len(builds)} builds (target <= 1 s).",
        "",
        f"Machine load while measuring: 1-minute load average {load:.1f} on {os.cpu_count()} cores (other "
        "jobs "
        "share these cores; on an idle core the factors are higher). Where the time goes (cProfile, pick and "
        "place): MuJoCo stepping about half, perception at 10 Hz (one mj_multiRay batch per look, memory "
        "fusion) and mink IK (one QP per waypoint iteration) the rest. The pour keeps 24 particles and the "
        "can awake in contact (about 110 contacts), so its step costs several times a resting scene's.",
    ]
    if not args.no_write:
        write_section("sim", "\n".join(["## Simulation (`sim/`)", "", *body]))


if __name__ == "__main__":
    main()
