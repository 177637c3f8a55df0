"""A catalogue of chart files by name, for tools such as ``taskexec statechart list``.

Registration is explicit (:meth:`ChartRegistry.register`); a package that ships charts
builds a registry of its files (see :mod:`skills.charts`).
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

from skills.statechart.behaviour import Extensions
from skills.statechart.errors import StatechartError, UnknownName
from skills.statechart.io import load_chart
from skills.statechart.model import ChartSpec

__all__ = ["ChartRegistry"]


class ChartRegistry:
    """Chart files by chart name."""

    def __init__(self) -> None:
        self._paths: dict[str, Path] = {}

    def register(self, name: str, path: str | Path) -> None:
        """Register the chart ``name`` defined in ``path``."""
        p = Path(path)
        if name in self._paths and self._paths[name] != p:
            raise StatechartError(f"chart {name!r} is registered twice ({self._paths[name]} and {p})")
        self._paths[name] = p

    def register_file(self, path: str | Path, extensions: Extensions | None = None) -> ChartSpec:
        """Load ``path`` and register it under the chart name it declares."""
        chart = load_chart(path, extensions=extensions)
        self.register(chart.name, path)
        return chart

    def names(self) -> tuple[str, ...]:
        return tuple(sorted(self._paths))

    def path(self, name: str) -> Path:
        try:
            return self._paths[name]
        except KeyError:
            raise UnknownName(name, "chart", self._paths) from None

    def load(self, name: str, extensions: Extensions | None = None) -> ChartSpec:
        """Load and validate the chart ``name``."""
        return load_chart(self.path(name), extensions=extensions)

    def __iter__(self) -> Iterator[str]:
        return iter(self.names())

    def __len__(self) -> int:
        return len(self._paths)
