"""Working-memory speed: fused localization updates per second and snapshot cost.

Targets (issue 2): >= 20,000 fused localization updates per second on one core with 200
objects in memory, and a snapshot of a memory with 1,000 objects in <= 2 ms (median).

Run: ``python -m bench.working_memory_bench`` (``--quick`` for fewer repeats). Writes the
``working_memory`` section of docs/BENCHMARKS.md and exits 1 if a target is missed.
"""

from __future__ import annotations

import argparse
import os
import random
import time

from bench.report import median, write_section
from knowledge.geometry import Pose
from knowledge.working import MemoryChange, WorkingMemory

UPDATE_TARGET = 20_000.0  # updates/s
SNAPSHOT_TARGET_MS = 2.0


def _any_class(name: str) -> str:
    return name


def _memory(n_objects: int, rng: random.Random) -> WorkingMemory:
    memory = WorkingMemory(_any_class)
    memory.add_agent("robot", "robot", Pose.make((0.0, 0.0, 0.0)), hands=("left_hand", "right_hand"))
    for i in range(n_objects):
        memory.add_object(f"obj{i}", "cup", Pose.make((rng.uniform(0, 5), rng.uniform(0, 5), 0.8)))
    return memory


def _update_rate(
    n_objects: int, n_updates: int, rng: random.Random, *, subscriber: bool, build_pose: bool
) -> float:
    """Fused localizations per second on a memory with ``n_objects`` objects."""
    memory = _memory(n_objects, rng)
    if subscriber:
        seen: list[MemoryChange] = []
        memory.subscribe(seen.append)
    names = [f"obj{rng.randrange(n_objects)}" for _ in range(n_updates)]
    raw = [(rng.uniform(0, 5), rng.uniform(0, 5), 0.8 + rng.gauss(0, 0.01)) for _ in range(n_updates)]
    yaw_q = (0.9950041652780258, 0.0, 0.0, 0.09983341664682815)
    poses = [Pose.make(p, yaw_q) for p in raw]
    confidences = [rng.uniform(0.3, 1.0) for _ in range(n_updates)]
    t0 = memory.time
    localize = memory.localize
    start = time.perf_counter()
    if build_pose:
        for k in range(n_updates):
            localize(names[k], Pose.make(raw[k], yaw_q), confidences[k], t0 + 0.001 * k)
    else:
        for k in range(n_updates):
            localize(names[k], poses[k], confidences[k], t0 + 0.001 * k)
    elapsed = time.perf_counter() - start
    return n_updates / elapsed


def _snapshot_times(
    n_objects: int, trials: int, rng: random.Random
) -> tuple[list[float], list[float], list[float]]:
    """Per trial: snapshot time, time of the next update (pays the copy), a plain update [s]."""
    memory = _memory(n_objects, rng)
    snap_t: list[float] = []
    after_t: list[float] = []
    plain_t: list[float] = []
    pose = Pose.make((1.0, 1.0, 0.8))
    now = memory.time
    for k in range(trials):
        now += 0.01
        name = f"obj{rng.randrange(n_objects)}"
        s = time.perf_counter()
        memory.localize(name, pose, 0.9, now)  # no snapshot holds the dictionaries
        plain_t.append(time.perf_counter() - s)
        s = time.perf_counter()
        snap = memory.snapshot()
        snap_t.append(time.perf_counter() - s)
        s = time.perf_counter()
        memory.localize(name, pose, 0.9, now)  # copy-on-write: copies the dictionaries first
        after_t.append(time.perf_counter() - s)
        assert len(snap.objects) == n_objects and k >= 0
    return snap_t, after_t, plain_t


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer repeats (for a smoke run)")
    parser.add_argument("--no-write", action="store_true", help="do not write docs/BENCHMARKS.md")
    args = parser.parse_args(argv)
    repeats = 3 if args.quick else 7
    n_updates = 5_000 if args.quick else 20_000
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})  # one core
    rng = random.Random(2026)

    rates: list[float] = []
    rates_sub: list[float] = []
    rates_make: list[float] = []
    rates_1000: list[float] = []
    snap_runs = []
    for _ in range(repeats):  # variants interleaved, so that ratios compare like with like
        rates.append(_update_rate(200, n_updates, rng, subscriber=False, build_pose=False))
        rates_sub.append(_update_rate(200, n_updates, rng, subscriber=True, build_pose=False))
        rates_make.append(_update_rate(200, n_updates, rng, subscriber=False, build_pose=True))
        rates_1000.append(_update_rate(1000, n_updates, rng, subscriber=False, build_pose=False))
        snap_runs.append(_snapshot_times(1000, 200 if args.quick else 1000, rng))
    snap_ms = median([median(s) for s, _, _ in snap_runs]) * 1e3
    all_snaps = sorted(t for s, _, _ in snap_runs for t in s)
    snap_p99_ms = all_snaps[int(0.99 * (len(all_snaps) - 1))] * 1e3
    after_us = median([median(a) for _, a, _ in snap_runs]) * 1e6
    plain_us = median([median(p) for _, _, p in snap_runs]) * 1e6

    rate = median(rates)
    ok_rate = rate >= UPDATE_TARGET
    ok_snap = snap_ms <= SNAPSHOT_TARGET_MS
    body = "\n".join(
        [
            "## Working memory (`knowledge/working/`)",
            "",
            f"Medians over {repeats} runs; {n_updates:,} localizations per run on random objects, "
            "poses built beforehand unless noted; one core.",
            "",
            "| measure | median | target |",
            "|---|---|---|",
            f"| fused localization updates, 200 objects | {rate:,.0f} /s | >= {UPDATE_TARGET:,.0f} /s "
            f"({'met' if ok_rate else 'MISSED'}) |",
            f"| same, with one subscriber | {median(rates_sub):,.0f} /s | |",
            f"| same, building each `Pose.make` in the loop | {median(rates_make):,.0f} /s | |",
            f"| fused localization updates, 1,000 objects | {median(rates_1000):,.0f} /s | |",
            f"| snapshot, 1,000 objects | {snap_ms * 1e3:.1f} µs (99th pct {snap_p99_ms * 1e3:.1f} µs) | "
            f"<= {SNAPSHOT_TARGET_MS:.0f} ms ({'met' if ok_snap else 'MISSED'}) |",
            f"| first update after a snapshot (copy-on-write copy), 1,000 objects | {after_us:.1f} µs | |",
            f"| update with no snapshot outstanding, 1,000 objects | {plain_us:.1f} µs | |",
            "",
            f"In-run ratios: a subscriber costs {rate / median(rates_sub):.2f}× in update rate; "
            f"building the pose in the loop {rate / median(rates_make):.2f}×; 1,000 vs 200 objects "
            f"{rate / median(rates_1000):.2f}×; the copy-on-write update after a snapshot costs "
            f"{after_us / plain_us:.1f}× a plain update.",
        ]
    )
    print(body)
    if not args.no_write:
        write_section("working_memory", body, command="python -m bench.working_memory_bench")
    return 0 if ok_rate and ok_snap else 1


if __name__ == "__main__":
    raise SystemExit(main())
