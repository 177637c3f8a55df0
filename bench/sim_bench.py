"""Speed of the simulated kitchen: scene build time and real-time factor with the robot moving.

Runs, each repeated, medians reported (``python -m bench.sim_bench [--repeats N]``):

- build: the dinner scenario from its YAML file to a settled MuJoCo world.
- tour: the robot drives sideboard -> fridge -> dining table -> counter -> sideboard with
  perception at 10 Hz feeding a working memory (no rendering).
- pick_and_place: look, pick green_cup on the sideboard, carry it to placesetting_1,
  place it, with perception at 10 Hz.
- pour: pick the corn can and pour its particles (as many as the dinner scenario gives it)
  into the salad bowl (a variant with the corn on the counter), with perception at 10 Hz:
  the worst case, the held can, its grains and the robot one awake island in contact.

Real-time factor = simulated seconds / wall-clock seconds; the same per CPU second of this
process is given too, since the machine is shared (a loaded machine lowers the first, not
the second). For each run, MuJoCo's own timers say how much of the wall time was physics
(``mj_step``) and how much of that the constraint solver; a 10 Hz probe averages the awake
degrees of freedom and the contacts. Targets: build <= 1 s, the dinner scene with the
robot moving >= 20x real time.
"""

from __future__ import annotations

import argparse
import os
import time
from collections.abc import Callable
from dataclasses import dataclass

os.environ.setdefault("MUJOCO_GL", "egl")

import mujoco
import numpy as np

from bench.report import median, write_section
from knowledge.scenario import load_scenario, load_scenario_text
from sim.scene import build_world
from sim.scripts import go_to, pick_and_place
from sim.session import Simulation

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


@dataclass
class Run:
    """One timed run: simulated, wall and CPU seconds, MuJoCo's share, what was awake."""

    simulated: float
    wall: float
    cpu: float
    step: float  #: [s] wall time inside mj_step (MuJoCo's timer)
    solver: float  #: [s] of that in the constraint solver
    awake_dofs: float  #: mean over the 10 Hz probe
    contacts: float  #: mean over the 10 Hz probe


def _timed(sim: Simulation, body: Callable[[Simulation], object]) -> Run:
    memory = _memory()
    remove = sim.perception.attach(memory)
    d = sim.world.data
    probe: list[tuple[int, int]] = []
    stop_probe = sim.world.add_ticker(lambda w: probe.append((w.data.nv_awake, w.data.ncon)), 0.1, "probe")
    step0 = d.timer[int(mujoco.mjtTimer.mjTIMER_STEP)].duration
    solver0 = d.timer[int(mujoco.mjtTimer.mjTIMER_CONSTRAINT)].duration
    t0, c0, s0 = time.perf_counter(), time.process_time(), sim.world.time
    body(sim)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    stop_probe()
    remove()
    awake, contacts = np.mean(np.array(probe, dtype=float), axis=0) if probe else (0.0, 0.0)
    return Run(
        sim.world.time - s0,
        wall,
        cpu,
        d.timer[int(mujoco.mjtTimer.mjTIMER_STEP)].duration - step0,
        d.timer[int(mujoco.mjtTimer.mjTIMER_CONSTRAINT)].duration - solver0,
        float(awake),
        float(contacts),
    )


def _summary(runs: list[Run]) -> dict[str, float]:
    """Medians of a run's figures (and the lowest real-time factor)."""
    factors = [r.simulated / r.wall for r in runs]
    return {
        "simulated": median([r.simulated for r in runs]),
        "factor": median(factors),
        "min": min(factors),
        "cpu": median([r.simulated / r.cpu for r in runs]),
        "step": median([r.step / r.wall for r in runs]),
        "solver": median([r.solver / r.step for r in runs]),
        "awake": median([r.awake_dofs for r in runs]),
        "contacts": median([r.contacts for r in runs]),
    }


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
    parser.add_argument(
        "--pour-grains",
        type=int,
        nargs="*",
        default=[],
        metavar="N",
        help="also pour with the corn can holding N grains (a scenario variant; one row each)",
    )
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
    grains = pour_sim.world.objects["corn"].particle_body_ids
    corn = len(grains)
    pm = pour_sim.world.model
    grain = float(pm.geom_size[pm.body_geomadr[grains[0]]][0]) if grains else 0.0
    runs_to_do: list[tuple[str, Simulation, Callable[[Simulation], None]]] = [
        ("tour (base driving)", sim, _tour),
        ("pick and place green_cup", sim, _pick_place),
        (f"pour corn into the bowl ({corn} grains of {grain * 1000:.1f} mm)", pour_sim, _pour),
    ]
    for n in args.pour_grains:
        variant = load_scenario_text(
            CORN_ON_COUNTER.replace("xy: [2.2, 2.0]}", f"xy: [2.2, 2.0], particles: {n}}}")
        )
        vsim = Simulation.from_world(variant.world)
        vg = vsim.world.objects["corn"].particle_body_ids
        radius = float(vsim.world.model.geom_size[vsim.world.model.body_geomadr[vg[0]]][0])
        runs_to_do.append((f"pour, variant: {n} grains of {radius * 1000:.1f} mm", vsim, _pour))
    rows = []
    for label, target, script in runs_to_do:
        runs = []
        for seed in range(args.repeats):
            target.reset(seed)
            runs.append(_timed(target, script))
        rows.append((label, _summary(runs)))
        m = rows[-1][1]
        print(
            f"{label}: {m['simulated']:.1f} s simulated, {m['factor']:.1f}x real time (min {m['min']:.1f}x),"
            f" {m['cpu']:.1f}x per CPU second; mj_step {m['step']:.0%} of the wall time (solver"
            f" {m['solver']:.0%} of it), {m['awake']:.0f} dofs awake, {m['contacts']:.0f} contacts"
        )
    print(f"build: first {builds[0]:.3f} s, median {median(builds[1:]):.3f} s (max {max(builds):.3f} s)")
    load = max(load_before, os.getloadavg()[0])

    lines = [
        "Dinner scene: "
        f"{model.nbody} bodies, {model.nv} degrees of freedom ({particles} poured particles), timestep "
        f"{model.opt.timestep * 1000:.0f} ms, sleeping islands on; perception at 10 Hz into a working memory;"
        " "
        "no rendering.",
        "",
        "| run | simulated [s] | real-time factor (median) | min | per CPU second | mj_step share of wall "
        "| solver share of mj_step | dofs awake (mean) | contacts (mean) | target |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for label, m in rows:
        lines.append(
            f"| {label} | {m['simulated']:.1f} | {m['factor']:.1f}x | {m['min']:.1f}x | {m['cpu']:.1f}x"
            f" | {m['step']:.0%} | {m['solver']:.0%} | {m['awake']:.0f} | {m['contacts']:.0f} | >= 20x |"
        )
    lines += [
        "",
        "Scene build from the scenario file (YAML, object models, MjSpec compile, 0.3 s settle): "
        f"first build in the process {builds[0]:.3f} s (reads the object-model YAML), then median "
        f"{median(builds[1:]):.3f} s, max {max(builds):.3f} s over {len(builds)} builds (target <= 1 s).",
        "",
        f"Machine load while measuring: 1-minute load average {load:.1f} on {os.cpu_count()} cores (other "
        "jobs share these cores; 'per CPU second' is what this process got done per second it ran).",
        "",
        f"The pour is the costly run: from the grasp on, the can, its {corn} grains (radius"
        f" {grain * 1000:.1f} mm) and the robot form one awake island in contact. Its cost scales with the"
        " grains (three sliding dofs and a few contacts each), so the simulator uses few large grains (1 cm,"
        " smaller only when a container is asked for more than fit) and gives every grain contact a single"
        " frictionless row (condim 1 with a priority, so that a grain against a wall is not an elliptic"
        " cone of four rows). The fingers grip the can by a solid shell around it that no grain touches,"
        " while its ring of wall boxes touches only the grains: two contacts per pad instead of eight"
        " (sim/objects.py). Solver options (CG, pyramidal cones, impratio 1, looser tolerance, fewer"
        " iterations) changed it by less than the noise or made it slower. Outside the pour, the rest of"
        " the time is perception (one mj_multiRay batch per look for objects and one for doors, memory"
        " fusion) and mink IK (one QP per waypoint iteration).",
    ]
    if args.pour_grains:
        lines += [
            "",
            "Variant rows: the same pour with the corn can given another number of grains (the dinner"
            " scenario sets it: `particles:` of `corn` in `knowledge/scenarios/dinner.yaml`).",
        ]
    if not args.no_write:
        write_section("sim", "\n".join(["## Simulation (`sim/`)", "", *lines]))


if __name__ == "__main__":
    main()
