"""Existence certainty: how sure the robot is that an object is still where memory says.

Localizers report false negatives, so an object that was not seen where it should be is
not dropped at once; its certainty decays step by step and the object is marked lost
(kept for a search, no longer planned with) only when the certainty falls below a
threshold. A sighting pulls the certainty back towards 1,
by more for a confident detection.
"""

from __future__ import annotations

__all__ = ["after_missed", "after_seen", "is_lost"]


def after_seen(existence: float, confidence: float, gain: float) -> float:
    """Certainty after a sighting with ``confidence`` in (0, 1]: ``e + gain * c * (1 - e)``.

    Never decreases, stays in [0, 1], and reaches 1 only for ``gain * c == 1``.
    """
    return existence + gain * confidence * (1.0 - existence)


def after_missed(existence: float, decay: float) -> float:
    """Certainty after the object should have been visible but was not: ``e * (1 - decay)``."""
    return existence * (1.0 - decay)


def is_lost(existence: float, threshold: float) -> bool:
    """Whether an object with this certainty counts as lost (not where memory had it)."""
    return existence < threshold
