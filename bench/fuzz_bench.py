"""The command line's fuzz suite, run longer than in CI (targets: 0 tracebacks, 0 inputs taking
over 10 s to be accepted or refused, 0 runs over 1 GB of memory).

Run: ``python -m bench.fuzz_bench [--examples N] [--no-write]``. Runs
``tests/executive/test_fuzz_cli.py`` in a child pytest with ``TASKEXEC_FUZZ_EXAMPLES=N``
(each example is one input to one or two verbs; every check of the suite applies to each)
and reports the inputs tried, the failures, the wall time and the most resident memory one
input added while it ran (the suite samples it every 5 ms). Figures go to
docs/BENCHMARKS.md, section ``fuzz``.
"""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from bench.report import commit, write_section

ROOT = Path(__file__).resolve().parent.parent

SUITE = "tests/executive/test_fuzz_cli.py"
#: inputs per example of each test (the sentence test runs parse and run on each sentence)
COMMANDS_PER_EXAMPLE = {"sentences": 2}
MAX_GROWTH_BYTES = 1 << 30  #: what one input may add to the process's resident memory


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--examples", type=int, default=300, help="examples per fuzz test (default 300)")
    parser.add_argument("--no-write", action="store_true", help="print only, do not edit docs/BENCHMARKS.md")
    args = parser.parse_args(argv)
    if args.examples < 1:
        parser.error(f"--examples must be at least 1, got {args.examples}")
    report_file = Path(tempfile.mkdtemp()) / "growth.txt"
    env = {
        **os.environ,
        "TASKEXEC_FUZZ_EXAMPLES": str(args.examples),
        "TASKEXEC_FUZZ_REPORT": str(report_file),
        "MUJOCO_GL": "egl",
    }
    t0 = time.perf_counter()
    done = subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", SUITE, "-rA"],
        capture_output=True,
        text=True,
        cwd=ROOT,
        env=env,
    )
    wall = time.perf_counter() - t0
    growths = [int(line) for line in report_file.read_text().split()] if report_file.exists() else []
    worst = max(growths, default=0)
    over = sum(g >= MAX_GROWTH_BYTES for g in growths)
    tests = re.findall(r"^(PASSED|FAILED) \S+::test_fuzzed_(\w+)", done.stdout, re.M)
    inputs = len(growths) or sum(args.examples * COMMANDS_PER_EXAMPLE.get(name, 1) for _, name in tests)
    failed = [name for verdict, name in tests if verdict == "FAILED"]
    text = (
        "## Fuzzing the command line\n\n"
        f"`{SUITE}` at commit {commit()} with {args.examples} examples per test: about {inputs} inputs "
        f"to {len(tests)} tests (goals, sentences to parse and run, SPARQL, argument lists, goal files, "
        "scenario files); each must be accepted or refused with one line within 10 s, with no traceback "
        "and every store file and table unchanged. "
        f"**{len(failed)} failing tests**{': ' + ', '.join(failed) if failed else ''}; "
        f"{wall:.0f} s wall; the most one input added to the resident memory while it ran: "
        f"{worst / 2**20:.0f} MiB; inputs over 1 GiB: {over} (target 0)."
    )
    print(text)
    if done.returncode != 0:
        print(done.stdout[-3000:], file=sys.stderr)
    if not args.no_write:
        write_section("fuzz", text)
    return 0 if done.returncode == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
