"""Location hypotheses: guessed instances in working memory, tracked until seen or refuted.

A classical planner needs every object of the goal to be somewhere (§6.3). So for an
object the robot has not seen, the manager inserts an instance at a proposed place with a
low existence certainty and a high position uncertainty, marked with the strategy that
proposed it (``hypothesis_source``). The planner treats it like any instance. Perception
confirms it by localising it (working memory then clears ``hypothesis_source``); looking
and not finding it (memory marks it lost) refutes it, which removes the instance,
remembers the place as refuted for that object, and lets the manager propose the next one.
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Iterable
from dataclasses import dataclass, replace
from typing import Literal

import numpy as np

from executive.replacement.errors import ReplacementError, UnknownHypothesis
from executive.replacement.places import NavigationView
from executive.replacement.proposals import Proposal
from knowledge.geometry import Pose
from knowledge.working import WorkingMemory
from knowledge.working.instances import Track

__all__ = ["HYPOTHESIS_EXISTENCE", "MIN_POSITION_STD", "Hypothesis", "HypothesisBook", "HypothesisStatus"]

logger = logging.getLogger(__name__)

HypothesisStatus = Literal["open", "confirmed", "refuted"]

#: Existence certainty of a new hypothesis (low: a guess, not a sighting).
HYPOTHESIS_EXISTENCE = 0.3
#: Lower bound on the position standard deviation of a hypothesis [m] (high: anywhere in the region).
MIN_POSITION_STD = 0.5
#: Spacing of several hypotheses in one region [m], along x.
_SPACING = 0.1


@dataclass(frozen=True)
class Hypothesis:
    """One guessed instance.

    Attributes:
        name: the working-memory instance name (the goal's word when it was free).
        word: the goal word it stands for.
        class_name: the instance's class.
        location: the place it was put at.
        source: the strategy that proposed the place.
        confidence: the proposal's (trust-weighted) confidence.
        explanation: why this place, in words.
        status: open, confirmed (seen) or refuted (looked for and not found).
    """

    name: str
    word: str
    class_name: str
    location: str
    source: str
    confidence: float
    explanation: str
    status: HypothesisStatus = "open"


class HypothesisBook:
    """The hypotheses of one manager: live ones, and the places refuted per goal word."""

    def __init__(self, existence: float = HYPOTHESIS_EXISTENCE, min_std: float = MIN_POSITION_STD) -> None:
        self.existence = existence
        self.min_std = min_std
        self._all: dict[str, Hypothesis] = {}
        self._refuted: dict[str, set[str]] = {}

    # -- queries ------------------------------------------------------------------------

    def find(self, name: str) -> Hypothesis | None:
        """The record of ``name``, or None."""
        return self._all.get(name)

    def mark_refuted(self, word: str, location: str) -> None:
        """Remember that ``word`` is not at ``location`` (an object seen there earlier was missing)."""
        self._refuted.setdefault(word, set()).add(location)

    def get(self, name: str) -> Hypothesis:
        try:
            return self._all[name]
        except KeyError:
            raise UnknownHypothesis(name, self.open_names()) from None

    def open_names(self) -> tuple[str, ...]:
        return tuple(n for n, h in self._all.items() if h.status == "open")

    def open_for(self, word: str) -> tuple[Hypothesis, ...]:
        return tuple(h for h in self._all.values() if h.word == word and h.status == "open")

    def all(self) -> tuple[Hypothesis, ...]:
        return tuple(self._all.values())

    def refuted_places(self, word: str) -> frozenset[str]:
        return frozenset(self._refuted.get(word, ()))

    # -- changes ------------------------------------------------------------------------

    def place(
        self,
        working: WorkingMemory,
        navigation: NavigationView,
        *,
        name: str,
        word: str,
        class_name: str,
        proposal: Proposal,
        confidence: float,
        object_z: Callable[[str, str], float] | None = None,
        slot: int = 0,
    ) -> Hypothesis:
        """Insert a hypothesis instance at the proposal's place and return its record.

        Args:
            object_z: (class, place) -> height of the object's centre [m]; default: the
                bottom of the place's region plus 5 cm.
            slot: index among hypotheses put at the same place (spreads them out along x).
        """
        node = navigation.node(proposal.symbol)
        region = node.region
        if region is None:
            valid = ", ".join(n.name for n in navigation.nodes() if n.region is not None)
            raise ReplacementError(
                f"proposal {proposal.symbol!r} from {proposal.source!r} is a place without a region; "
                f"a hypothesis needs one of: {valid}"
            )
        cx, cy, cz = region.center
        hx, hy, hz = region.half_extents
        step = (slot + 1) // 2  # 0, 1, 1, 2, 2, ...: alternate right and left of the centre
        dx = min(hx, _SPACING * step) * (1.0 if slot % 2 else -1.0)
        z = object_z(class_name, node.name) if object_z is not None else cz - hz + 0.05
        sx, sy = max(hx, self.min_std), max(hy, self.min_std)
        covariance = np.diag([sx**2, sy**2, 0.05**2])
        pose = Pose.make((cx + dx, cy, z), (1.0, 0.0, 0.0, 0.0))
        working.add_object(
            name,
            class_name,
            pose,
            covariance,
            existence=self.existence,
            hypothesis_source=proposal.source,
        )
        hyp = Hypothesis(name, word, class_name, node.name, proposal.source, confidence, proposal.explanation)
        self._all[name] = hyp
        logger.info("hypothesis %s (%s) at %s from %s", name, class_name, node.name, proposal.source)
        return hyp

    def refute(self, name: str, working: WorkingMemory) -> Hypothesis:
        """Mark ``name`` refuted, remove its instance if still there, remember the place."""
        hyp = self.get(name)
        if hyp.status != "open":
            return hyp
        if working.has_object(name):
            obj = working.object(name)
            if obj.hypothesis_source is not None:
                working.remove_object(name)
        self._refuted.setdefault(hyp.word, set()).add(hyp.location)
        done = replace(hyp, status="refuted")
        self._all[name] = done
        return done

    def confirm(self, name: str) -> Hypothesis:
        hyp = self.get(name)
        if hyp.status == "open":
            hyp = replace(hyp, status="confirmed")
            self._all[name] = hyp
        return hyp

    def observe(self, working: WorkingMemory) -> tuple[list[Hypothesis], list[Hypothesis]]:
        """Settle open hypotheses from working memory: seen ones confirm, vanished ones refute.

        Returns:
            (newly confirmed, newly refuted).
        """
        confirmed: list[Hypothesis] = []
        refuted: list[Hypothesis] = []
        for name in self.open_names():
            if not working.has_object(name) or working.object(name).track is Track.LOST:
                refuted.append(self.refute(name, working))
            elif working.object(name).hypothesis_source is None:
                confirmed.append(self.confirm(name))
        return confirmed, refuted

    def forget(self, names: Iterable[str]) -> None:
        """Drop records (not instances) of ``names``."""
        for n in names:
            self._all.pop(n, None)
