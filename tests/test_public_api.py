"""Every package's ``__all__`` resolves, imports only point down the package stack, and no two
modules import each other, however hidden the import."""

from __future__ import annotations

import ast
import importlib
import pkgutil
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
PACKAGES = ("knowledge", "domains", "skills", "sim", "executive")

#: Which taskexec packages each package may import (docs/architecture.md, "depends on").
ALLOWED = {
    "knowledge": {"knowledge"},
    "domains": {"knowledge", "domains"},
    "skills": {"knowledge", "skills"},
    "sim": {"knowledge", "sim", "skills"},
    "executive": set(PACKAGES),
}


def _modules(package: str) -> list[str]:
    pkg = importlib.import_module(package)
    names = [package]
    for info in pkgutil.walk_packages(pkg.__path__, prefix=f"{package}."):
        names.append(info.name)
    return names


@pytest.mark.parametrize("package", PACKAGES)
def test_all_names_resolve(package: str) -> None:
    for name in _modules(package):
        module = importlib.import_module(name)
        missing = [n for n in getattr(module, "__all__", []) if not hasattr(module, n)]
        assert not missing, f"{name}.__all__ lists names it does not define: {missing}"


def _imported_packages(path: Path) -> set[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    found: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found.update(alias.name.split(".")[0] for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            found.add(node.module.split(".")[0])
    return found & set(PACKAGES)


@pytest.mark.parametrize("package", PACKAGES)
def test_imports_point_down_the_stack(package: str) -> None:
    offenders = []
    for path in sorted((ROOT / package).rglob("*.py")):
        bad = _imported_packages(path) - ALLOWED[package]
        if bad:
            offenders.append(f"{path.relative_to(ROOT)} imports {sorted(bad)}")
    assert not offenders, "\n".join(offenders)


def test_sim_uses_only_the_robot_interface_of_skills() -> None:
    for path in sorted((ROOT / "sim").rglob("*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("skills"):
                assert node.module in {"skills.interface", "skills.robot_interface"}, (
                    f"{path.relative_to(ROOT)} imports {node.module}; "
                    "sim may only use the robot-interface Protocol"
                )


def _module_graph(root: Path = ROOT, packages: tuple[str, ...] = PACKAGES) -> dict[str, set[str]]:
    """Module -> the modules of ours it imports, counting every import: those inside
    functions and under ``TYPE_CHECKING`` too (they hide a cycle, they do not remove it)."""

    def module_name(path: Path) -> str:
        parts = path.relative_to(root).with_suffix("").parts
        return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)

    files = {module_name(p): p for package in packages for p in (root / package).rglob("*.py")}

    def resolve(name: str) -> str | None:
        parts = name.split(".")
        while parts and ".".join(parts) not in files:
            parts.pop()
        return ".".join(parts) or None

    graph: dict[str, set[str]] = {}
    for name, path in files.items():
        is_package = path.name == "__init__.py"
        targets: list[str] = []
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Import):
                targets += [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = node.module or ""
                if node.level:
                    here = name.split(".") if is_package else name.split(".")[:-1]
                    base = ".".join(
                        [*here[: len(here) - node.level + 1], *([node.module] if node.module else [])]
                    )
                targets += [base, *(f"{base}.{alias.name}" for alias in node.names)]
        graph[name] = {r for t in targets if (r := resolve(t)) is not None and r != name}
    return graph


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    import networkx as nx

    digraph = nx.DiGraph([(a, b) for a, targets in graph.items() for b in targets])
    return sorted(sorted(c) for c in nx.strongly_connected_components(digraph) if len(c) > 1)


def test_module_graph_has_no_cycles() -> None:
    cycles = _cycles(_module_graph())
    assert not cycles, (
        "modules that import each other (untie with a Protocol or a shared module): "
        + "; ".join(" <-> ".join(c) for c in cycles)
    )


def test_cycle_check_sees_hidden_imports(tmp_path: Path) -> None:
    """A cycle closed only by an import under TYPE_CHECKING or inside a function is found."""
    pkg = tmp_path / "pkg"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "a.py").write_text("from pkg.b import B\n")
    (pkg / "b.py").write_text(
        "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from pkg.a import A\n"
    )
    (pkg / "c.py").write_text("from . import b\n")
    (pkg / "d.py").write_text("def f():\n    from .c import x\n")
    (pkg / "e.py").write_text("import pkg.d\n")
    graph = _module_graph(tmp_path, ("pkg",))
    assert graph["pkg.c"] == {"pkg", "pkg.b"} and graph["pkg.d"] == {"pkg.c"} and graph["pkg.e"] == {"pkg.d"}
    assert _cycles(graph) == [["pkg.a", "pkg.b"]]
    (pkg / "c.py").write_text("def g():\n    from pkg.e import y\n")
    assert _cycles(_module_graph(tmp_path, ("pkg",)))[-1] == ["pkg.c", "pkg.d", "pkg.e"]
