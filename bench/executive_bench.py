"""Benchmark: the task execution monitor on the dinner scenario, with faults (issue 7's targets).

Runs every case of the fault suite (``tests/scenarios/fault_suite.py``: each simulator
fault injected into the demo's sub-tasks, plus wrong beliefs) with several seeds, each in
its own process with a wall-clock limit (so a hang is caught and counted), and the whole
demo without rendering. Reports:

- recoverable runs that reach the goal by the simulator's ground truth (target >= 90 %);
- unrecoverable runs that end with a correct reason (target 100 %): the structured cause
  (``failure_cause``) of an expected kind naming the missing object or location;
- runs of tasks that fail without any fault (the chair), counted apart: no fault run;
- runs over the replan bound, and hangs (target: none);
- time from a detected failure to the next plan, median (target <= 100 ms), split into
  plan repairs (the rest of the old plan kept) and calls to the planner; the robot
  actions of the recovery ladder (looking again, re-approaching) are robot time and are
  reported on their own line, not inside this figure;
- the recovery rungs taken (``executive/monitor/recovery.py``) and the memory corrections
  made from the gripper sensors;
- the demo's wall time (target <= 3 min);
- planning time per step and action execution time per step (robot clock) beside the
  dissertation's 0.89 s and 20.6 s (Table 7.10).

    python -m bench.executive_bench [--seeds 0 1 2] [--held-out 100 101] [--cases NAME ...]
        [--jobs 2] [--timeout 600]
"""

from __future__ import annotations

import argparse
import logging
import multiprocessing as mp
import statistics
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from bench.report import write_section
from tests.scenarios.fault_suite import CASES, FaultCase, fresh_home, run_case

logger = logging.getLogger("bench.executive")

DISSERTATION_PLANNING = 0.89  #: [s] average planning time (Table 7.10)
DISSERTATION_ACTION = 20.59  #: [s] average action execution per plan step (Table 7.10)


def _prior_store(root: Path) -> Path:
    from knowledge.prior import Ontology

    home = root / "prior"
    home.mkdir(parents=True, exist_ok=True)
    Ontology.open(home)
    return home


def _worker(case: FaultCase, seed: int, prior: str, home: str, bound: int, out: Any) -> None:
    logging.basicConfig(level=logging.ERROR)
    try:
        res = run_case(case, seed, fresh_home(Path(prior), Path(home)), max_replans=bound)
        out.put(
            {
                "ok": True,
                "reached": res.reached,
                "correct": res.correct,
                "reason": res.failure_reason,
                "cause": res.cause,
                "replans": res.replans,
                "wall": res.wall_seconds,
                "to_plan": list(res.seconds_to_plan),
                "repaired": [r["repaired"] for r in res.report["replans"]],
                "replacing": [r["replacing_seconds"] for r in res.report["replans"]],
                "rungs": [r.get("rung", "replan") for r in res.report["replans"]],
                "recovering": [r.get("recovery_seconds", 0.0) for r in res.report["replans"]],
                "corrections": sum(len(r.get("corrections", ())) for r in res.report["replans"]),
                "planning": list(res.planning_seconds),
                "actions": list(res.action_seconds),
                "steps": len(res.report["steps"]),
                "inconsistent": list(res.inconsistencies),
            }
        )
    except Exception as exc:  # reported as an error of this run, the others go on
        out.put({"ok": False, "error": f"{type(exc).__name__}: {exc}"})


def _run_all(
    cases: list[FaultCase], seeds: list[int], prior: Path, root: Path, bound: int, jobs: int, timeout: float
) -> list[dict[str, Any]]:
    ctx = mp.get_context("spawn")
    todo = [(c, s) for c in cases for s in seeds]
    rows: list[dict[str, Any]] = []
    running: list[tuple[Any, Any, FaultCase, int, float]] = []
    while todo or running:
        while todo and len(running) < jobs:
            case, seed = todo.pop(0)
            q = ctx.Queue()
            home = root / f"{case.name}-{seed}"
            p = ctx.Process(target=_worker, args=(case, seed, str(prior), str(home), bound, q))
            p.start()
            running.append((p, q, case, seed, time.perf_counter()))
        time.sleep(0.2)
        for item in list(running):
            p, q, case, seed, t0 = item
            row: dict[str, Any] | None = None
            if not q.empty():
                row = q.get()
                p.join(10)
            elif not p.is_alive():
                row = {"ok": False, "error": f"process died with exit code {p.exitcode}"}
            elif time.perf_counter() - t0 > timeout:
                p.terminate()
                p.join(5)
                row = {"ok": False, "hang": True, "error": f"no end within {timeout:.0f} s"}
            if row is None:
                continue
            running.remove(item)
            row.update(
                case=case.name,
                kind=case.kind,
                task=case.task,
                seed=seed,
                recoverable=case.recoverable,
                category=case.category,
            )
            rows.append(row)
            state = "ok" if row.get("correct") else "MISS"
            what = row.get("reason") or row.get("error") or ""
            wall = row.get("wall", 0.0)
            line = f"{case.name:28s} seed {seed}: {state} replans={row.get('replans')} wall={wall:.1f}s"
            print(f"{line} {what}"[:240], flush=True)
    return rows


def _demo_wall(prior: Path, root: Path, seed: int) -> dict[str, Any]:
    from executive.commands.demo import run_demo
    from knowledge.memory import RobotMemory
    from knowledge.scenario import load_scenario

    memory = RobotMemory.open(fresh_home(prior, root / f"demo-{seed}"), load_scenario("dinner"))
    try:
        body = run_demo(memory, seed=seed, out=None, render=False)
    finally:
        memory.close()
    reached = sum(1 for e in body["tasks"] if e["report"]["success"])
    return {"wall": body["wall_seconds"], "reached": reached, "tasks": len(body["tasks"])}


def _median(xs: list[float]) -> float:
    return statistics.median(xs) if xs else float("nan")


def _mean(xs: list[float]) -> float:
    return statistics.fmean(xs) if xs else float("nan")


def _pct(n: int, d: int) -> str:
    return f"{n}/{d} ({100.0 * n / d:.0f} %)" if d else "0/0"


def _table(
    rows: list[dict[str, Any]],
    demos: list[dict[str, Any]],
    args: argparse.Namespace,
    n_cases: int,
    suite_wall: float,
    title: str,
) -> str:
    done = [r for r in rows if r.get("ok")]
    rec = [r for r in rows if r["category"] == "recoverable"]
    unrec = [r for r in rows if r["category"] == "unrecoverable"]
    impossible = [r for r in rows if r["category"] == "impossible"]
    rec_ok = sum(1 for r in rec if r.get("correct"))
    unrec_ok = sum(1 for r in unrec if r.get("correct"))
    impossible_ok = sum(1 for r in impossible if r.get("correct"))
    over = sum(1 for r in done if r["replans"] > args.max_replans)
    hangs = sum(1 for r in rows if r.get("hang"))
    errors = [r for r in rows if not r.get("ok") and not r.get("hang")]
    inconsistent = [r for r in done if r["inconsistent"]]
    to_plan = [t for r in done for t in r["to_plan"]]
    pairs = [(t, rep) for r in done for t, rep in zip(r["to_plan"], r["repaired"], strict=True)]
    repaired = [t for t, rep in pairs if rep]
    planned = [t for t, rep in pairs if not rep]
    triples = [
        (t, rep, x)
        for r in done
        for t, rep, x in zip(r["to_plan"], r["repaired"], r["replacing"], strict=True)
    ]
    planner_only = [t - x for t, rep, x in triples if not rep]
    rungs: dict[str, int] = {}
    for r in done:
        for name in r.get("rungs", ()):
            rungs[name] = rungs.get(name, 0) + 1
    recovering = [x for r in done for x in r.get("recovering", ()) if x > 0]
    corrections = sum(r.get("corrections", 0) for r in done)
    plan_secs = [t for r in done for t in r["planning"]]
    steps = sum(r["steps"] for r in done)
    actions = [a for r in done for a in r["actions"]]
    plan_per_step = sum(plan_secs) / steps if steps else float("nan")
    kinds = sorted({r["kind"] for r in rows})
    seeds = " ".join(map(str, sorted({r["seed"] for r in rows})))
    lines = [
        f"**{title}.** Fault suite: {n_cases} cases ({len(kinds)} fault kinds: {', '.join(kinds)}) x "
        f"seeds {seeds} = {len(rows)} runs, each in its own process (limit {args.timeout:.0f} s), "
        f"replan bound {args.max_replans}; the whole suite's wall time {suite_wall:.0f} s with "
        f"{args.jobs} processes.",
        "",
        "| measure | result | target |",
        "|---|---|---|",
        f"| recoverable runs reaching the goal (by ground truth) | {_pct(rec_ok, len(rec))} | >= 90 % |",
        f"| unrecoverable runs ending with a correct reason (cause kind and the entity named) | "
        f"{_pct(unrec_ok, len(unrec))} | 100 % |",
        f"| tasks impossible without any fault (no fault runs) ending with a correct reason | "
        f"{_pct(impossible_ok, len(impossible))} | 100 % |",
        f"| runs over the replan bound / hangs / errors | {over} / {hangs} / {len(errors)} | 0 / 0 / - |",
        f"| runs whose memory disagrees with what the robot last saw | {len(inconsistent)} | 0 |",
        f"| failure -> next plan, median over {len(to_plan)} replans | {1000 * _median(to_plan):.0f} ms "
        "| <= 100 ms |",
        f"| ... plan repairs (rest of the plan kept), median over {len(repaired)} | "
        f"{1000 * _median(repaired):.0f} ms | |",
        f"| ... planner calls, median over {len(planned)} | {1000 * _median(planned):.0f} ms | |",
        f"| ... planner calls without the replacement manager's share, median | "
        f"{1000 * _median(planner_only):.0f} ms | |",
        f"| recovery rungs taken (each one replan) | "
        f"{', '.join(f'{k} {v}' for k, v in sorted(rungs.items())) or 'none'} | |",
        f"| robot actions of the rungs (looking, driving; not in the times above), median wall over "
        f"{len(recovering)} | {1000 * _median(recovering):.0f} ms | |",
        f"| memory corrections from the gripper sensors | {corrections} | |",
    ]
    if demos:
        walls = [d["wall"] for d in demos]
        reached = ", ".join(f"{d['reached']}/{d['tasks']}" for d in demos)
        lines.append(
            f"| whole demo without rendering, median of {len(demos)} seeds | {_median(walls):.0f} s "
            f"(sub-tasks reached: {reached}) | <= 180 s |"
        )
    lines += [
        "",
        "| per plan step | ours | dissertation (Table 7.10) |",
        "|---|---|---|",
        f"| planning time per executed step (all planning / steps) | {plan_per_step:.2f} s | "
        f"{DISSERTATION_PLANNING} s |",
        f"| planning time per plan, median over {len(plan_secs)} | {_median(plan_secs):.2f} s | - |",
        f"| action execution per step (robot clock), median over {len(actions)} | {_median(actions):.1f} s "
        f"| {DISSERTATION_ACTION} s |",
        f"| action execution per step (robot clock), mean | {_mean(actions):.1f} s "
        f"| {DISSERTATION_ACTION} s |",
    ]
    if inconsistent:
        lines += ["", "Runs whose memory disagrees with the simulator at the end:", ""]
        for r in inconsistent:
            lines.append(f"- {r['case']} (seed {r['seed']}): {'; '.join(r['inconsistent'])[:300]}")
    misses = [r for r in rows if not r.get("correct")]
    if misses:
        lines += ["", "Runs that missed their target:", ""]
        for r in misses:
            cause = r.get("cause") or {}
            named = ", ".join([*cause.get("objects", ()), *cause.get("locations", ())])
            what = f"[{cause.get('kind')}: {named}] " if cause else ""
            text = (r.get("reason") or r.get("error") or "").replace("|", "/")[:300]
            lines.append(f"- {r['case']} (seed {r['seed']}, {r['category']}): {what}{text}")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2], help="seeds tuned on")
    parser.add_argument(
        "--held-out",
        type=int,
        nargs="*",
        default=[],
        help="seeds not tuned on, reported in a table of their own",
    )
    parser.add_argument("--cases", nargs="+", default=None, help="case names (default: all)")
    parser.add_argument("--max-replans", type=int, default=5)
    parser.add_argument("--jobs", type=int, default=2, help="runs in parallel (processes)")
    parser.add_argument("--timeout", type=float, default=600.0, help="wall-clock limit per run [s]")
    parser.add_argument("--no-demo", action="store_true", help="skip the timed demo runs")
    parser.add_argument("--no-write", action="store_true", help="do not write docs/BENCHMARKS.md")
    args = parser.parse_args(argv)
    cases = [c for c in CASES if args.cases is None or c.name in args.cases]
    with tempfile.TemporaryDirectory(prefix="executive-bench-") as tmp:
        root = Path(tmp)
        prior = _prior_store(root)
        t0 = time.perf_counter()
        seeds = list(dict.fromkeys([*args.seeds, *args.held_out]))
        rows = _run_all(cases, seeds, prior, root, args.max_replans, args.jobs, args.timeout)
        suite_wall = time.perf_counter() - t0
        demos = [] if args.no_demo else [_demo_wall(prior, root, s) for s in args.seeds[:3]]
    tuned = [r for r in rows if r["seed"] in args.seeds]
    held = [r for r in rows if r["seed"] not in args.seeds]
    body = _table(tuned, demos, args, len(cases), suite_wall, "Seeds tuned on")
    if held:
        body += "\n\n" + _table(held, [], args, len(cases), suite_wall, "Seeds not tuned on")
    print("\n" + body)
    if not args.no_write:
        write_section("executive", body)
    return 0


if __name__ == "__main__":
    sys.exit(main())
