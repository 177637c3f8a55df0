"""Every bench runs as ``python -m bench.NAME`` from the repository root, without touching
``sys.path``, and its figures name the command that reproduces them."""

from __future__ import annotations

import subprocess
import sys
import types
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
BENCHES = sorted(p.stem for p in (ROOT / "bench").glob("*_bench.py"))


def test_there_are_benches() -> None:
    assert {"skills_bench", "executive_bench", "demo_bench", "startup_bench"} <= set(BENCHES)


@pytest.mark.parametrize("name", BENCHES)
def test_bench_starts_as_a_module(name: str) -> None:
    source = (ROOT / "bench" / f"{name}.py").read_text(encoding="utf-8")
    assert "sys.path.insert" not in source
    done = subprocess.run(
        [sys.executable, "-m", f"bench.{name}", "--help"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 0, done.stderr[-2000:]
    assert "usage:" in done.stdout


def test_figures_name_the_module_command(monkeypatch: pytest.MonkeyPatch) -> None:
    from bench import report

    main = types.ModuleType("__main__")
    main.__spec__ = types.SimpleNamespace(name="bench.skills_bench")  # type: ignore[assignment]
    monkeypatch.setitem(sys.modules, "__main__", main)
    monkeypatch.setattr(sys, "argv", ["/somewhere/bench/skills_bench.py", "--only", "pour"])
    assert report._invocation() == "python -m bench.skills_bench --only pour"
