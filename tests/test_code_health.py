"""The code stays as the style guide asks: ruff and mypy clean, and no logic copied between
modules (pylint's duplicate-code check). Each check runs the real tool on the repository."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
PACKAGES = ("knowledge", "domains", "skills", "sim", "executive")

#: pylint's duplicate-code check: six lines alike (after imports, docstrings and comments are
#: left out) are a copy. Package ``__init__`` files are left out: a facade lists its modules'
#: names again by design.
DUPLICATE_CODE = (
    "--disable=all",
    "--enable=duplicate-code",
    "--min-similarity-lines=6",
    "--ignore-imports=yes",
    "--ignore-docstrings=yes",
    "--ignore-comments=yes",
    "--ignore-patterns=__init__.py",
    "--score=no",
)


def _run(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", *args], cwd=ROOT, capture_output=True, text=True, timeout=600
    )


def test_ruff_finds_nothing() -> None:
    done = _run("ruff", "check", "--no-cache", ".")
    assert done.returncode == 0, done.stdout[-4000:] + done.stderr[-2000:]


def test_ruff_format_leaves_the_code_as_it_is() -> None:
    done = _run("ruff", "format", "--check", "--no-cache", ".")
    assert done.returncode == 0, done.stdout[-4000:] + done.stderr[-2000:]


def test_mypy_finds_nothing(tmp_path: Path) -> None:
    done = _run("mypy", "--cache-dir", str(tmp_path / "mypy"))
    assert done.returncode == 0, done.stdout[-4000:] + done.stderr[-2000:]


def test_no_logic_is_copied_between_modules() -> None:
    done = _run("pylint", *DUPLICATE_CODE, *PACKAGES)
    assert done.returncode == 0, done.stdout[-6000:] + done.stderr[-2000:]


def test_the_duplicate_check_finds_a_copy(tmp_path: Path) -> None:
    """The check as configured reports six copied lines (so a clean run means something)."""
    body = "".join(f"    total = total + {k} * value\n" for k in range(7))
    for name in ("one", "two"):
        (tmp_path / f"{name}.py").write_text(
            f"def {name}(value: int) -> int:\n    total = 0\n{body}    return total\n"
        )
    done = subprocess.run(
        [sys.executable, "-m", "pylint", *DUPLICATE_CODE, "one.py", "two.py"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode != 0 and "duplicate-code" in done.stdout, done.stdout


@pytest.mark.parametrize("tool", ["ruff", "mypy", "pylint"])
def test_each_tool_is_installed(tool: str) -> None:
    assert _run(tool, "--version").returncode == 0, f"{tool} is a test extra: pip install -e '.[test]'"


#: a module longer than this holds one idea, and says which in its docstring ("One idea: ...")
LONG_MODULE = 620


def test_long_modules_say_which_one_idea_they_hold() -> None:
    import ast

    offenders = []
    for package in PACKAGES:
        for path in sorted((ROOT / package).rglob("*.py")):
            text = path.read_text(encoding="utf-8")
            lines = text.count("\n") + 1
            if lines <= LONG_MODULE:
                continue
            doc = ast.get_docstring(ast.parse(text)) or ""
            if "One idea:" not in doc:
                offenders.append(f"{path.relative_to(ROOT)} ({lines} lines)")
    assert not offenders, "split these, or say in the docstring which one idea each holds: " + ", ".join(
        offenders
    )
