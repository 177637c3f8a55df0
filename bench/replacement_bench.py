"""Symbol replacement speed on the dinner scenario: rewrite, refute-to-next-hypothesis, object replacement.

The monitor's budget from a detected failure to the next plan is 100 ms (median, issue 7);
this measures the replacement manager's share of it: ``refute`` (remove the refuted
hypothesis, ask the location strategies, place the next one) and a full ``rewrite``.

Run: ``python -m bench.replacement_bench`` (``--quick`` for fewer repeats). Writes the
``replacement`` section of docs/BENCHMARKS.md and exits 1 if the median refute exceeds
the 100 ms budget.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from bench.report import median, write_section
from executive.replacement import (
    FixedResponder,
    ScriptedResponder,
    SymbolReplacementManager,
    TrustTable,
    default_registry,
)
from knowledge.memory import RobotMemory
from knowledge.scenario import load_scenario

BUDGET_MS = 100.0


def _ms(seconds: float) -> float:
    return seconds * 1000.0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--quick", action="store_true", help="fewer repeats")
    args = parser.parse_args(argv)
    repeats = 10 if args.quick else 50
    with tempfile.TemporaryDirectory() as tmp:
        memory = RobotMemory.open(Path(tmp), load_scenario("dinner"))
        registry = default_registry(entry_points=False)
        start = time.perf_counter()
        first = SymbolReplacementManager(registry, trust=TrustTable())
        first.rewrite("(contains salad_bowl corn)", memory, ScriptedResponder())
        cold = _ms(time.perf_counter() - start)
        first.conclude(memory)
        rewrite_ms, refute_ms, object_ms = [], [], []
        for _ in range(repeats):
            manager = SymbolReplacementManager(registry, trust=TrustTable())
            t0 = time.perf_counter()
            result = manager.rewrite("(contains salad_bowl corn)", memory, ScriptedResponder())
            t1 = time.perf_counter()
            manager.refute(result.hypotheses[0].name, memory, ScriptedResponder())
            t2 = time.perf_counter()
            manager.conclude(memory)
            t3 = time.perf_counter()
            manager.rewrite(
                "(inHand soda human_hand)", memory, FixedResponder(yes=True), affordances={"soda": ["drink"]}
            )
            t4 = time.perf_counter()
            manager.conclude(memory)
            rewrite_ms.append(_ms(t1 - t0))
            refute_ms.append(_ms(t2 - t1))
            object_ms.append(_ms(t4 - t3))
        memory.close()
    refute_median = median(refute_ms)
    body = (
        "## Symbol replacement (dinner scenario)\n\n"
        f"Medians over {repeats} requests, one process, shipped strategies.\n\n"
        "| step | median [ms] |\n|---|---|\n"
        f"| first `rewrite` in a process (builds the common-sense index) | {cold:.1f} |\n"
        f"| `rewrite` `(contains salad_bowl corn)` → hypothesis | {median(rewrite_ms):.2f} |\n"
        f"| `refute` → next hypothesis (failure → plan budget {BUDGET_MS:.0f} ms) | {refute_median:.2f} |\n"
        f"| `rewrite` soda → juice/milk (affordance, confirmed) | {median(object_ms):.2f} |\n\n"
        f"Refute uses {refute_median / BUDGET_MS:.1%} of the failure-to-plan budget.\n"
    )
    write_section("replacement", body)
    print(body)
    return 0 if refute_median <= BUDGET_MS else 1


if __name__ == "__main__":
    raise SystemExit(main())
