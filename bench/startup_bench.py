"""Start-up time of the command line (targets: ``taskexec --help`` <= 0.5 s, ``taskexec parse``
<= 1.0 s on a first call).

Run: ``python -m bench.startup_bench [--runs N] [--no-write]``. Each figure is the wall time
of a fresh process, from its start to its exit, as a user waits for it: ``--help``,
``--version``, and ``parse "bring me the juice"`` on a memory folder whose stores exist (every
process is a first call: nothing is kept between processes but what the memory folder holds,
the lemma table among it). Beside them, the interpreter
alone (``python -c pass``) and the parse on a new folder that must first create its
long-term store (the prior knowledge copied in, as a first run would find it after the
build). The first run of each is not counted (the OS page cache). Figures go to
docs/BENCHMARKS.md, section ``startup``.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from bench.report import commit, median, write_section

ROOT = Path(__file__).resolve().parent.parent

HELP_TARGET_S = 0.5
PARSE_TARGET_S = 1.0
SENTENCE = "bring me the juice"


def _wall(argv: list[str]) -> float:
    """Seconds from starting ``argv`` to its exit; it must succeed.

    The child may write bytecode (``PYTHONDONTWRITEBYTECODE`` is dropped): an installed
    package has its modules compiled, and compiling sixty modules on every start is the
    sandbox's setting, not taskexec's start-up.
    """
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    t0 = time.perf_counter()
    done = subprocess.run(argv, capture_output=True, text=True, cwd=ROOT, env=env)
    seconds = time.perf_counter() - t0
    if done.returncode != 0:
        raise SystemExit(f"{' '.join(argv)} exited {done.returncode}: {done.stderr.strip()[-300:]}")
    return seconds


def measure(runs: int) -> dict[str, list[float]]:
    """Wall times per case, ``runs`` counted runs each after one uncounted."""
    from knowledge.prior import Ontology
    from knowledge.prior.paths import PRIOR_STORE_NAME

    cli = [sys.executable, "-m", "executive.cli"]
    with tempfile.TemporaryDirectory() as tmp:
        home = Path(tmp) / "home"
        Ontology.open(home).close()  # the prior knowledge, built once
        _wall([*cli, "parse", SENTENCE, "--memory", str(home)])  # and the long-term store
        cases = {
            "python -c pass": [sys.executable, "-c", "pass"],
            "taskexec --help": [*cli, "--help"],
            "taskexec --version": [*cli, "--version"],
            "taskexec parse": [*cli, "parse", SENTENCE, "--memory", str(home)],
        }
        times: dict[str, list[float]] = {name: [] for name in cases}
        times["taskexec parse, new folder"] = []
        for i in range(runs + 1):
            for name, argv in cases.items():
                seconds = _wall(argv)
                if i > 0:
                    times[name].append(seconds)
            fresh = Path(tmp) / f"fresh{i}"
            fresh.mkdir()
            shutil.copy2(home / PRIOR_STORE_NAME, fresh / PRIOR_STORE_NAME)
            seconds = _wall([*cli, "parse", SENTENCE, "--memory", str(fresh)])
            if i > 0:
                times["taskexec parse, new folder"].append(seconds)
    return times


def report(times: dict[str, list[float]], runs: int) -> str:
    """The section's text."""
    base = median(times["python -c pass"])
    rows = [
        "| command | median wall [s] | runs | over the bare interpreter | target |",
        "|---|---|---|---|---|",
    ]
    targets = {
        "taskexec --help": HELP_TARGET_S,
        "taskexec --version": HELP_TARGET_S,
        "taskexec parse": PARSE_TARGET_S,
    }
    for name, values in times.items():
        m = median(values)
        target = targets.get(name)
        verdict = "" if target is None else f"<= {target:.1f} s: {'met' if m <= target else 'NOT met'}"
        rows.append(f"| `{name}` | {m:.2f} | {len(values)} | {m / base:.1f}x | {verdict} |")
    return (
        "## Start-up of the command line\n\n"
        f"Each row is a fresh process, from start to exit, at commit {commit()}; {runs} counted runs "
        "after one uncounted (the page cache and the modules' bytecode, as an install leaves them). "
        f'`taskexec parse` reads the sentence "{SENTENCE}" with a memory folder whose stores and '
        "lemma table exist; a new folder must first create its long-term store and the lemma "
        "table. The ratio is to the bare interpreter measured in the same run.\n\n" + "\n".join(rows)
    )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=7, help="counted runs per command (default 7)")
    parser.add_argument("--no-write", action="store_true", help="print only, do not edit docs/BENCHMARKS.md")
    args = parser.parse_args(argv)
    if args.runs < 1:
        parser.error(f"--runs must be at least 1, got {args.runs}")
    text = report(measure(args.runs), args.runs)
    print(text)
    if not args.no_write:
        write_section("startup", text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
