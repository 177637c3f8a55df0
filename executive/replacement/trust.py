"""How much the robot trusts each strategy and each (class, place) pair, learned per request.

Beyond the dissertation: its strategy confidences were fixed. Here every confirmed or
refuted hypothesis and every accepted or declined object replacement is counted, and the
counts move the prior confidence towards the observed success rate, Beta-style::

    trust = (successes + k * prior) / (successes + failures + k)

with a pseudo-count ``k`` (default 2): with no evidence the prior stands; a refuted
place drops below it (prior 0.6, one refutation: 0.4) and ranks lower next time; a
confirmed one rises. The table is a small JSON file in the memory directory, written
atomically, so it survives restarts like the rest of long-term memory.
"""

from __future__ import annotations

import json
import logging
import os
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from executive.replacement.errors import InvalidTrustWeight, TrustFileError

__all__ = ["TRUST_FILE", "Tally", "TrustTable"]

logger = logging.getLogger(__name__)

#: File name of the trust table inside the memory directory.
TRUST_FILE = "replacement_trust.json"
_VERSION = 1


@dataclass(frozen=True)
class Tally:
    """Successes and failures counted for one strategy or one (class, place)."""

    successes: int = 0
    failures: int = 0

    def add(self, success: bool) -> Tally:
        return Tally(self.successes + int(success), self.failures + int(not success))

    def posterior(self, prior: float, pseudo_count: float) -> float:
        """The prior moved towards the observed rate: ``(s + k p) / (n + k)``."""
        n = self.successes + self.failures
        return (self.successes + pseudo_count * prior) / (n + pseudo_count)


class TrustTable:
    """Counts of outcomes per strategy and per (class, place); persisted when ``path`` is set.

    Args:
        path: the JSON file (``<memory home>/replacement_trust.json``); None keeps it in memory.
        pseudo_count: weight ``k`` of the prior, in observations (> 0).
    """

    def __init__(self, path: Path | None = None, pseudo_count: float = 2.0) -> None:
        if not pseudo_count > 0:
            raise InvalidTrustWeight(f"pseudo_count must be > 0, got {pseudo_count!r}")
        self.path = path
        self.pseudo_count = float(pseudo_count)
        self._strategies: dict[str, Tally] = {}
        self._places: dict[tuple[str, str], Tally] = {}
        if path is not None and path.exists():
            self._strategies, self._places = _read(path)

    @classmethod
    def in_home(cls, home: Path, pseudo_count: float = 2.0) -> TrustTable:
        """The trust table of the memory directory ``home``."""
        return cls(Path(home) / TRUST_FILE, pseudo_count)

    # -- queries ----------------------------------------------------------------------------

    def strategy(self, name: str) -> Tally:
        return self._strategies.get(name, Tally())

    def place(self, class_name: str, location: str) -> Tally:
        return self._places.get((class_name, location), Tally())

    def strategy_confidence(self, name: str, prior: float) -> float:
        """The strategy's prior confidence adjusted by its record."""
        return self.strategy(name).posterior(prior, self.pseudo_count)

    def place_score(self, class_name: str, location: str, prior: float) -> float:
        """A proposal's confidence for ``class_name`` at ``location`` adjusted by that place's record."""
        return self.place(class_name, location).posterior(prior, self.pseudo_count)

    def as_dict(self) -> dict[str, Any]:
        """The table as JSON-ready data (what the file holds)."""
        places: dict[str, dict[str, list[int]]] = {}
        for (cls, loc), t in sorted(self._places.items()):
            places.setdefault(cls, {})[loc] = [t.successes, t.failures]
        return {
            "version": _VERSION,
            "strategies": {k: [t.successes, t.failures] for k, t in sorted(self._strategies.items())},
            "places": places,
        }

    # -- updates ----------------------------------------------------------------------------

    def record_strategy(self, name: str, success: bool) -> None:
        self._strategies[name] = self.strategy(name).add(success)

    def record_place(self, class_name: str, location: str, success: bool) -> None:
        self._places[(class_name, location)] = self.place(class_name, location).add(success)

    def save(self) -> None:
        """Write the table atomically (no-op without a path)."""
        if self.path is None:
            return
        self.path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=".trust-", suffix=".json", dir=self.path.parent)
        try:
            with os.fdopen(fd, "w", encoding="utf-8") as fh:
                json.dump(self.as_dict(), fh, indent=1, sort_keys=True)
            os.replace(tmp, self.path)
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise
        logger.debug("trust table written to %s", self.path)


def _pair(value: Any, where: str) -> Tally:
    if (
        not isinstance(value, list)
        or len(value) != 2
        or not all(isinstance(v, int) and not isinstance(v, bool) and v >= 0 for v in value)
    ):
        raise TrustFileError(f"{where}: expected [successes, failures] as two counts >= 0, got {value!r}")
    return Tally(value[0], value[1])


def _read(path: Path) -> tuple[dict[str, Tally], dict[tuple[str, str], Tally]]:
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError) as exc:
        raise TrustFileError(f"{path}: cannot read the replacement trust table: {exc}") from exc
    if not isinstance(data, dict) or data.get("version") != _VERSION:
        raise TrustFileError(
            f"{path}: expected a JSON object with version {_VERSION}; delete the file to reset trust"
        )
    strategies_raw = data.get("strategies", {})
    places_raw = data.get("places", {})
    if not isinstance(strategies_raw, dict) or not isinstance(places_raw, dict):
        raise TrustFileError(f"{path}: 'strategies' and 'places' must be JSON objects")
    strategies = {str(k): _pair(v, f"{path}: strategies.{k}") for k, v in strategies_raw.items()}
    places: dict[tuple[str, str], Tally] = {}
    for cls, locs in places_raw.items():
        if not isinstance(locs, dict):
            raise TrustFileError(f"{path}: places.{cls} must map locations to [successes, failures]")
        for loc, v in locs.items():
            places[(str(cls), str(loc))] = _pair(v, f"{path}: places.{cls}.{loc}")
    return strategies, places
