"""The dinner demo over many seeds: the sub-tasks it reaches, judged by the simulator.

Runs ``taskexec demo`` (without rendering) once per seed, each in its own process on a
fresh memory directory, and reports per seed which of the five sub-tasks reached their
goal (the simulator's verdict, ``report["success"]``) and why the others stopped. Seeds
0-13 are the ones changes were tuned on; seeds 100-119 were not, and are reported beside
them. Writes the ``demo`` section of docs/BENCHMARKS.md.

    python -m bench.demo_bench [--seeds 0 1 ...] [--held-out 100 101 ...] [--jobs 2]
"""

from __future__ import annotations

import argparse
import logging
import multiprocessing as mp
import statistics
import sys
import tempfile
import time
from collections import Counter
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path
from typing import Any

from bench.report import write_section
from tests.scenarios.fault_suite import fresh_home

TUNED = list(range(14))
HELD_OUT = list(range(100, 120))


def _run(seed: int, prior: str, root: str) -> dict[str, Any]:
    """One demo run; what each sub-task reached and why not."""
    logging.basicConfig(level=logging.ERROR)
    from executive.commands.demo import run_demo
    from knowledge.memory import RobotMemory
    from knowledge.scenario import load_scenario

    memory = RobotMemory.open(fresh_home(Path(prior), Path(root) / f"demo-{seed}"), load_scenario("dinner"))
    try:
        body = run_demo(memory, seed=seed, out=None, render=False)
    except Exception as exc:  # a crash is a result to report, not a reason to stop the bench
        return {"seed": seed, "error": f"{type(exc).__name__}: {exc}", "tasks": [], "wall": 0.0}
    finally:
        memory.close()
    tasks = [
        {
            "name": str(e.get("task") or i),
            "reached": bool(e["report"]["success"]),
            "impossible": "note" in e,  # the demo's own word that no skill can do it (the chair)
            "reason": str(e["report"].get("failure_reason") or ""),
            "cause": (e["report"].get("failure_cause") or {}).get("kind"),
        }
        for i, e in enumerate(body["tasks"])
    ]
    return {"seed": seed, "tasks": tasks, "wall": float(body["wall_seconds"])}


def _prior(root: Path) -> Path:
    from knowledge.prior import Ontology

    home = root / "prior"
    home.mkdir(parents=True, exist_ok=True)
    Ontology.open(home).close()
    return home


def _summary(label: str, rows: list[dict[str, Any]]) -> list[str]:
    reached = sum(t["reached"] for r in rows for t in r["tasks"])
    total = sum(len(r["tasks"]) for r in rows)
    possible = sum(1 for r in rows for t in r["tasks"] if not t["impossible"])
    full = sum(1 for r in rows if r["tasks"] and all(t["reached"] for t in r["tasks"] if not t["impossible"]))
    walls = [r["wall"] for r in rows if r["tasks"]]
    errors = [r for r in rows if "error" in r]
    lines = [
        f"| {label} | {len(rows)} | {reached} of {possible} possible ({reached} of {total}) | "
        f"{full} | {statistics.median(walls):.0f} s | {len(errors)} |"
        if walls
        else f"| {label} | {len(rows)} | - | - | - | {len(errors)} |"
    ]
    return lines


def _body(tuned: list[dict[str, Any]], held: list[dict[str, Any]], wall: float) -> str:
    lines = [
        f"Demo runs: {len(tuned) + len(held)} in {wall:.0f} s wall. A sub-task counts as reached when "
        "the simulator's verdict confirms its goal; the chair's sub-task is not possible (the chair is "
        "furniture no skill moves) and is counted apart.",
        "",
        "| seeds | runs | sub-tasks reached | runs reaching all four | wall per run (median) | crashed |",
        "|---|---|---|---|---|---|",
        *_summary("0-13 (tuned on)", tuned),
        *_summary("100-119 (not tuned on)", held),
        "",
        "Per seed (reached / possible; the sub-tasks not reached and why):",
        "",
    ]
    causes: Counter[str] = Counter()
    for r in [*tuned, *held]:
        if "error" in r:
            lines.append(f"- seed {r['seed']}: crashed: {r['error'][:200]}")
            continue
        missed = [t for t in r["tasks"] if not t["reached"] and not t["impossible"]]
        got = sum(t["reached"] for t in r["tasks"])
        possible = sum(1 for t in r["tasks"] if not t["impossible"])
        what = "; ".join(f"{t['name']}: {t['reason'][:160]}" for t in missed)
        lines.append(f"- seed {r['seed']}: {got}/{possible}" + (f" — {what}" if what else ""))
        causes.update(t["cause"] or "none" for t in missed)
    if causes:
        lines += [
            "",
            "Causes of the sub-tasks not reached: " + ", ".join(f"{k} {v}" for k, v in causes.items()),
        ]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--seeds", type=int, nargs="*", default=TUNED, help="seeds tuned on (default 0-13)")
    parser.add_argument("--held-out", type=int, nargs="*", default=HELD_OUT, help="seeds not tuned on")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--no-write", action="store_true", help="print only, do not edit docs/BENCHMARKS.md")
    args = parser.parse_args(argv)
    if args.jobs < 1:
        parser.error(f"--jobs must be at least 1, got {args.jobs}")
    with tempfile.TemporaryDirectory(prefix="demo-bench-") as tmp:
        root = Path(tmp)
        prior = _prior(root)
        seeds = [*args.seeds, *args.held_out]
        t0 = time.perf_counter()
        # worker processes that may start their own (a demo's remote skill groups): not a Pool's daemons
        with ProcessPoolExecutor(args.jobs, mp_context=mp.get_context("spawn")) as pool:
            results = []
            futures = [pool.submit(_run, s, str(prior), str(root)) for s in seeds]
            for future in as_completed(futures):
                row = future.result()
                got = sum(t["reached"] for t in row["tasks"])
                possible = sum(1 for t in row["tasks"] if not t["impossible"])
                print(f"seed {row['seed']}: {got}/{possible} {row.get('error', '')}", flush=True)
                results.append(row)
        wall = time.perf_counter() - t0
    by_seed = {r["seed"]: r for r in results}
    tuned = [by_seed[s] for s in args.seeds]
    held = [by_seed[s] for s in args.held_out]
    body = _body(tuned, held, wall)
    print("\n" + body)
    if not args.no_write:
        write_section("demo", body)
    return 0


if __name__ == "__main__":
    sys.exit(main())
