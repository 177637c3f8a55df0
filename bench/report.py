"""Write one benchmark's figures into its own section of ``docs/BENCHMARKS.md``.

Each benchmark owns a section between ``<!-- bench:NAME -->`` markers, so several
benchmarks can update the file independently; the machine and the command that produced
the figures are written with them.
"""

from __future__ import annotations

import fcntl
import os
import platform
import re
import statistics
import sys
import time
from collections.abc import Sequence
from pathlib import Path

BENCHMARKS_MD = Path(__file__).resolve().parent.parent / "docs" / "BENCHMARKS.md"

HEADER = (
    "# Benchmarks\n\n"
    "Figures written by the scripts in `bench/`; each section names the command that produced it and "
    "the machine it ran on. These machines are shared and noisy: figures are medians over repeated runs, "
    "and ratios are measured within one run.\n"
)


def machine_description() -> str:
    """One line naming the machine: CPU model, cores, Python."""
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as fh:
            for line in fh:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return f"{cpu}, {os.cpu_count()} cores, Python {platform.python_version()}, {platform.system()}"


def commit() -> str:
    """The short hash of the checkout's HEAD (``unknown`` outside git): figures name the
    commit that made them."""
    import subprocess

    root = Path(__file__).resolve().parent.parent
    done = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True, cwd=root)
    return done.stdout.strip() or "unknown"


def median(values: Sequence[float]) -> float:
    """Median of a non-empty sequence."""
    return float(statistics.median(values))


def write_section(name: str, body: str, command: str | None = None) -> None:
    """Replace (or append) the section ``name`` of docs/BENCHMARKS.md with ``body``."""
    command = command or _invocation()
    stamp = time.strftime("%Y-%m-%d")
    block = (
        f"<!-- bench:{name} -->\n"
        f"{body.rstrip()}\n\n"
        f"Command: `{command}` — measured {stamp} on {machine_description()}.\n"
        f"<!-- /bench:{name} -->"
    )
    BENCHMARKS_MD.parent.mkdir(parents=True, exist_ok=True)
    with open(BENCHMARKS_MD.with_suffix(".lock"), "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        text = BENCHMARKS_MD.read_text(encoding="utf-8") if BENCHMARKS_MD.exists() else HEADER
        pattern = re.compile(rf"<!-- bench:{re.escape(name)} -->.*?<!-- /bench:{re.escape(name)} -->", re.S)
        if pattern.search(text):
            text = pattern.sub(lambda _m: block, text)
        else:
            text = text.rstrip() + "\n\n" + block + "\n"
        tmp = BENCHMARKS_MD.with_suffix(".tmp")
        tmp.write_text(text, encoding="utf-8")
        os.replace(tmp, BENCHMARKS_MD)


def _invocation() -> str:
    """How this bench was started: ``python -m bench.NAME ARGS`` (the module, not its path)."""
    spec = getattr(sys.modules.get("__main__"), "__spec__", None)
    name = getattr(spec, "name", None)
    head = f"python -m {name}" if name else f"python {sys.argv[0]}"
    return " ".join([head, *sys.argv[1:]])
