"""Benchmark: domain generation + planning on the dinner scenario (issue 3's six goals).

Measures, in process and wall time: each goal's generation + planning (``plan_goal``),
medians over repeats; the same with 300 extra objects and 30 extra locations, with the
unpruned problem measured in the same run for the ratio; model + UP problem generation
alone; dumping both PDDL files (ours and UP's ``PDDLWriter`` for the ratio).

    python -m bench.domains_bench [--repeats 7] [--no-unpruned]
"""

from __future__ import annotations

import argparse
import logging
import shutil
import statistics
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

from bench.report import write_section
from domains.generate import build_model, inputs_from_memory, to_up
from domains.pddl import dump
from domains.planning import plan_goal
from domains.relevance import relevant_constants
from knowledge.geometry import Pose
from knowledge.memory import RobotMemory
from knowledge.prior import NavNode, Region
from knowledge.scenario import load_scenario

GOALS = {
    "1 bowl on sideboard": "(objectAt salad_bowl sideboard)",
    "2 corn and oil in bowl": "(and (contains salad_bowl corn) (contains salad_bowl oil))",
    "3 bowl on dining table": "(objectAt salad_bowl dining_table)",
    "4 drink in human's hand": "(exists (?d - beverage) (inHand ?d human_hand))",
    "5 table set for two": "(forall (?s - placesetting) (exists (?c - cup ?p - plate) "
    "(and (objectAt ?c ?s) (objectAt ?p ?s))))",
    "6 every door closed": "(forall (?d - door) (not (open ?d)))",
}
DOORS = "6 every door closed"
CLUTTER_CLASSES = ["cup", "plate", "bowl", "sponge", "whisk", "orange_juice_carton", "milk_carton"]


def add_hypotheses(memory: RobotMemory) -> None:
    """corn and oil as location hypotheses on the fridge shelf (what the replacement manager inserts)."""
    w = memory.working
    for name, cls, x in (("corn", "can_of_corn", -1.93), ("oil", "cooking_oil_bottle", -1.8)):
        w.add_object(
            name,
            cls,
            Pose.make((x, 2.05, 1.0), (1.0, 0.0, 0.0, 0.0)),
            np.eye(3) * 0.05,
            existence=0.4,
            hypothesis_source="common_places",
            time=w.time,
        )


def add_clutter(memory: RobotMemory, objects: int, locations: int, seed: int = 2026) -> None:
    """Extra landmarks with a table region each, and objects spread over them."""
    rng = np.random.default_rng(seed)
    nav = memory.prior.navigation
    regions = []
    for k in range(locations):
        x, y = 6.0 + 2.0 * (k % 6), -4.0 + 2.0 * (k // 6)
        node = NavNode(
            name=f"shelf_{k}",
            x=x,
            y=y - 0.8,
            yaw=1.5708,
            node_type="landmark",
            location_class="table",
            region=Region(center=(x, y, 0.975), half_extents=(0.6, 0.3, 0.245)),
            landmark=None,
            parent_location=None,
        )
        nav.add_node(node)
        regions.append((x, y))
    w = memory.working
    for k in range(objects):
        x, y = regions[k % len(regions)]
        pos = (x + rng.uniform(-0.5, 0.5), y + rng.uniform(-0.25, 0.25), 0.85)
        w.add_object(
            f"thing_{k}",
            CLUTTER_CLASSES[k % len(CLUTTER_CLASSES)],
            Pose.make(pos, (1.0, 0.0, 0.0, 0.0)),
            np.eye(3) * 0.01,
            time=w.time,
        )


def set_door(memory: RobotMemory, is_open: bool) -> None:
    memory.working.tell("open", ("fridge_door",), is_open, source="bench", time=memory.working.time)


def run_goal(memory: RobotMemory, name: str, **kw: Any) -> Any:
    if name == DOORS:
        set_door(memory, True)
    try:
        t0 = time.perf_counter()
        result = plan_goal(memory, GOALS[name], **kw)
        elapsed = time.perf_counter() - t0
    finally:
        if name == DOORS:
            set_door(memory, False)
    if not result.solved:
        raise SystemExit(f"goal {name!r} not solved: {result.status} {result.reason}")
    return elapsed, result


def measure_goals(memory: RobotMemory, repeats: int) -> dict[str, dict[str, Any]]:
    for name in GOALS:  # warm-up: imports, engine modules, caches
        run_goal(memory, name)
    out: dict[str, dict[str, Any]] = {}
    for name in GOALS:
        times, last = [], None
        for _ in range(repeats):
            t, last = run_goal(memory, name)
            times.append(t)
        assert last is not None
        out[name] = {
            "median": statistics.median(times),
            "worst": max(times),
            "steps": len(last.steps),
            "planner": last.planner,
            "constants": last.attempts[-1].constants,
        }
    return out


def measure_generation(memory: RobotMemory, repeats: int) -> dict[str, float]:
    inputs = inputs_from_memory(memory)
    goal = GOALS["5 table set for two"]
    gen, full, dumps, upw = [], [], [], []
    tmp = Path(tempfile.mkdtemp(prefix="domains-bench-"))
    from unified_planning.io import PDDLWriter

    for _ in range(repeats):
        t0 = time.perf_counter()
        model = build_model(inputs_from_memory(memory), goal)
        pruned = model.restrict(relevant_constants(model))
        to_up(pruned)
        gen.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        generated = to_up(build_model(inputs, goal))
        full.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        dump(generated, tmp)
        dumps.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        writer = PDDLWriter(generated.problem)
        writer.get_domain()
        writer.get_problem()
        upw.append(time.perf_counter() - t0)
    shutil.rmtree(tmp, ignore_errors=True)
    return {
        "pruned": statistics.median(gen),
        "full": statistics.median(full),
        "dump": statistics.median(dumps),
        "pddlwriter": statistics.median(upw),
    }


def table(rows: dict[str, dict[str, Any]]) -> str:
    lines = [
        "| goal | median [s] | worst [s] | steps | planner | constants planned over |",
        "|---|---|---|---|---|---|",
    ]
    for name, r in rows.items():
        lines.append(
            f"| {name} | {r['median']:.3f} | {r['worst']:.3f} | {r['steps']} | {r['planner']} | "
            f"{r['constants']} |"
        )
    return "\n".join(lines)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--no-unpruned", action="store_true", help="skip the (slow) unpruned comparison")
    args = parser.parse_args()
    logging.basicConfig(level=logging.WARNING)
    home = Path(tempfile.mkdtemp(prefix="domains-bench-home-"))
    memory = RobotMemory.open(home, load_scenario("dinner"))
    add_hypotheses(memory)

    dinner = measure_goals(memory, args.repeats)
    gen = measure_generation(memory, args.repeats)
    medians = [r["median"] for r in dinner.values()]
    print(table(dinner))

    add_clutter(memory, 300, 30)
    n_entities = len(build_model(inputs_from_memory(memory), GOALS["1 bowl on sideboard"]).entities)
    cluttered = measure_goals(memory, max(3, args.repeats // 2))
    print(table(cluttered))
    unpruned: dict[str, tuple[float, str]] = {}
    if not args.no_unpruned:
        for name in ("1 bowl on sideboard", "3 bowl on dining table"):
            t0 = time.perf_counter()
            result = plan_goal(memory, GOALS[name], prune=False, timeout=30)
            unpruned[name] = (time.perf_counter() - t0, result.status)
            print(name, "unpruned", unpruned[name])
    memory.close()
    shutil.rmtree(home, ignore_errors=True)

    ratio_lines = []
    for name, (t, status) in unpruned.items():
        pruned_t = cluttered[name]["median"]
        ratio_lines.append(f"| {name} | {pruned_t:.3f} | {t:.2f} ({status}) | {t / pruned_t:.0f}x |")
    body = [
        "## domains: generation + planning (issue 3)",
        "",
        "Wall time of `plan_goal` in process (model from memory, goal check, binding, relevance pruning, "
        "UP problem, pyperplan within its work budget, then Fast Downward, clean-up), medians over "
        f"{args.repeats} runs after one warm-up run per goal. Goal 2 uses corn and oil inserted as location "
        "hypotheses in the fridge; goal 6 starts with the fridge door told open.",
        "",
        "### Dinner scenario",
        "",
        table(dinner),
        "",
        f"Median over the six goals: **{statistics.median(medians):.3f} s** (target <= 0.15 s); "
        "worst goal median "
        f"**{max(medians):.3f} s**, worst single run {max(r['worst'] for r in dinner.values()):.3f} s "
        "(target <= 1 s). Anchor: the dissertation's planner took 0.89 s on average and 7.99 s at most.",
        "",
        f"### With 300 extra objects and 30 extra locations ({n_entities} constants in memory)",
        "",
        table(cluttered),
        "",
        f"Worst single run: **{max(r['worst'] for r in cluttered.values()):.3f} s** (target <= 1 s).",
    ]
    if ratio_lines:
        body += [
            "",
            "Unpruned problem, same memory, same run (one run each, 30 s limit: a timeout makes the ratio "
            "a lower bound):",
            "",
            "| goal | pruned median [s] | unpruned [s] | ratio |",
            "|---|---|---|---|",
            *ratio_lines,
        ]
    body += [
        "",
        "### Generation and dumps (dinner, goal 5)",
        "",
        f"- model + relevance + UP problem (pruned): **{gen['pruned'] * 1000:.1f} ms** (target <= 20 ms); "
        f"model + UP problem over the whole memory: {gen['full'] * 1000:.1f} ms",
        f"- dumping domain.pddl + problem.pddl (whole memory): **{gen['dump'] * 1000:.1f} ms** "
        "(target <= 20 ms); "
        f"UP's PDDLWriter on the same problem: {gen['pddlwriter'] * 1000:.1f} ms "
        f"({gen['pddlwriter'] / gen['dump']:.0f}x)",
    ]
    text = "\n".join(body)
    print(text)
    write_section("domains", text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
