"""Rates and thresholds of the working memory, with the defaults a kitchen robot needs.

They are configuration, not constants, because they depend on the robot's localizer and on
how busy its surroundings are: a kitchen where people move things needs a faster growing
position uncertainty than a storeroom.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from knowledge.working.errors import InvalidConfig

__all__ = ["WorkingMemoryConfig"]


@dataclass(frozen=True, slots=True)
class WorkingMemoryConfig:
    """Parameters of fusion, motion prediction and existence certainty.

    Attributes:
        static_process_noise: growth rate of the position variance of a *static* object
            [m^2/s], added isotropically per axis: after ``t`` seconds unseen the standard
            deviation has grown by about ``sqrt(static_process_noise * t)`` (default
            1e-4: 10 cm after 100 s, about 60 cm after an hour).
        max_position_variance: the static prediction stops adding variance once the largest
            diagonal entry reaches this [m^2] (default 4.0, i.e. 2 m standard deviation), so
            a long-unseen object stays a finite, well-conditioned belief.
        measurement_std: position standard deviation of a localization with confidence 1
            [m] (default 0.01). A localization with confidence ``c`` is fused with the
            isotropic measurement noise ``R = (measurement_std / c)^2 * I``, so a detection
            with confidence 0.1 counts like one ten times as noisy.
        initial_position_std: standard deviation per axis of a new object's position when
            no covariance is given [m] (default 0.05).
        existence_gain: how far a sighting moves the existence certainty towards 1:
            ``e <- e + existence_gain * c * (1 - e)`` for confidence ``c`` (default 0.5).
        existence_decay: fraction of the existence certainty lost each time the object
            should have been visible but was not: ``e <- e * (1 - existence_decay)``
            (default 0.25; from 1.0 an object is marked lost at the ninth miss).
        lost_threshold: an object whose existence certainty falls below this after a
            miss is marked lost (:class:`~knowledge.working.instances.Track`): kept for a
            search, no longer planned with (default 0.1).
        association_gate: the squared Mahalanobis distance (3 degrees of freedom) beyond
            which a detection is never associated with an instance (default 16: four
            standard deviations; the chi-square 99.9 % quantile is 16.3).
        association_move_std, association_move_rate, association_move_max_std: what
            association allows for a person moving things: the gate's covariance gets
            ``association_move_std^2 + association_move_rate * t`` per axis [m^2], ``t``
            the time since the instance was last seen, at most
            ``association_move_max_std^2`` (defaults 0.05 m, 0.001 m^2/s, 0.15 m: a cup
            moved 10 cm between two looks stays inside the gate, and so do two cups 20 cm
            apart swapped during five seconds looked away; more would let a belief unseen
            for a minute take any detection of its class within two metres, a confused or
            ghost one included; a stale belief's own covariance widens its gate anyway).
        doubtful_confidence: a detection with less confidence than this (default 0.5: a
            ghost, a confusion, a glimpse of a quarter of an object) is gated without the
            move allowance: a ghost must not pull the belief of an object unseen for a
            while far from where it is, where it would then be missed.
        doubtful_distance: a doubtful detection is taken for no instance believed farther
            than this [m] from it (default 0.5), however vague the belief: a confused
            detection far from a dropped object's guessed spot is no sighting of it.
        confusion_radius: a doubtful detection that no instance took, of another class,
            at most this far [m] (default 0.05) from an instance unseen in its look, is
            taken for that instance misrecognized (the bowl seen as a plate), not for a new
            object; an instance believed only vaguely (released below a hand, 30 cm) is no
            spot to be taken for.
        reidentify_distance, reidentify_after, reidentify_confidence: how far [m]
            (default 1.0) a detection no gate took may lie from an instance the camera looks
            at but did not find near its belief, for the two to be taken as one object
            moved while unseen; only for instances unseen for ``reidentify_after`` [s]
            (default 1.0: what was seen a moment ago has not gone far) and detections with
            at least ``reidentify_confidence`` (default 0.5: not a ghost or a confusion).
        confirm_hits, confirm_looks: a tentative instance (made from a detection no belief
            took) becomes confirmed once detected in ``confirm_hits`` (default 2) of its
            first ``confirm_looks`` (default 3) looks in which the camera should have seen
            it; one that cannot reach that any more is dropped (a recognizer's ghost).
        tentative_timeout: a tentative instance not confirmed within this many seconds
            [s] of its first sighting is dropped (default 5.0: the camera turned away).
        new_existence: existence certainty of a tentative instance (default 0.5).
        jump_distance, jump_gate, jump_confidence: when a localization of a static, unheld
            object lies more than ``jump_distance`` [m] (default 0.10) from the belief,
            beyond the squared Mahalanobis distance ``jump_gate`` (3 degrees of freedom;
            default 16, four standard deviations) and with confidence at least
            ``jump_confidence`` (default 0.5), the object was moved, not measured badly:
            the belief restarts at the measurement instead of averaging it in. A belief
            seen a hundred times hardly moves for one far measurement, and memory lagged
            30 cm behind a bottle that had fallen off the counter. The distance keeps sensor
            noise (a few centimetres) and small pushes on the Kalman path; the confidence
            keeps a stray, doubtful detection from relocating a well-known object.
        late_tolerance: how late an update may be stamped [s] (default 0.0: strictly in
            time order). An update stamped up to this much before the memory's time is
            applied as if it came at the memory's time, for a perception thread whose
            results arrive after the clock moved on; later than that is rejected with
            :class:`~knowledge.working.errors.TimeWentBackwards`.
    """

    static_process_noise: float = 1e-4
    max_position_variance: float = 4.0
    measurement_std: float = 0.01
    initial_position_std: float = 0.05
    existence_gain: float = 0.5
    existence_decay: float = 0.25
    lost_threshold: float = 0.1
    association_gate: float = 16.0
    association_move_std: float = 0.05
    association_move_rate: float = 0.001
    association_move_max_std: float = 0.15
    doubtful_confidence: float = 0.5
    confusion_radius: float = 0.05
    doubtful_distance: float = 0.5
    reidentify_distance: float = 1.0
    reidentify_after: float = 1.0
    reidentify_confidence: float = 0.5
    confirm_hits: int = 2
    confirm_looks: int = 3
    tentative_timeout: float = 5.0
    new_existence: float = 0.5
    jump_distance: float = 0.10
    jump_gate: float = 16.0
    jump_confidence: float = 0.5
    late_tolerance: float = 0.0

    def __post_init__(self) -> None:
        positive = (
            "max_position_variance",
            "measurement_std",
            "initial_position_std",
            "jump_distance",
            "jump_gate",
            "association_gate",
            "tentative_timeout",
            "reidentify_distance",
            "confusion_radius",
            "doubtful_distance",
        )
        for name in positive:
            value = getattr(self, name)
            if not (isinstance(value, int | float) and math.isfinite(value) and value > 0):
                raise InvalidConfig(f"WorkingMemoryConfig.{name}={value!r}: must be a finite number > 0")
        for name in (
            "static_process_noise",
            "late_tolerance",
            "association_move_std",
            "association_move_rate",
            "association_move_max_std",
            "reidentify_after",
        ):
            value = getattr(self, name)
            if not (isinstance(value, int | float) and math.isfinite(value) and value >= 0):
                raise InvalidConfig(f"WorkingMemoryConfig.{name}={value!r}: must be a finite number >= 0")
        for name in (
            "existence_gain",
            "existence_decay",
            "jump_confidence",
            "new_existence",
            "reidentify_confidence",
            "doubtful_confidence",
        ):
            value = getattr(self, name)
            if not (isinstance(value, int | float) and 0 < value <= 1):
                raise InvalidConfig(f"WorkingMemoryConfig.{name}={value!r}: must be a number in (0, 1]")
        value = self.lost_threshold
        if not (isinstance(value, int | float) and 0 <= value < 1):
            raise InvalidConfig(f"WorkingMemoryConfig.lost_threshold={value!r}: must be a number in [0, 1)")
        hits, looks = self.confirm_hits, self.confirm_looks
        if not (
            isinstance(hits, int)
            and isinstance(looks, int)
            and not isinstance(hits, bool)
            and 1 <= hits <= looks
        ):
            raise InvalidConfig(
                f"WorkingMemoryConfig.confirm_hits={hits!r}, confirm_looks={looks!r}: "
                "need integers with 1 <= confirm_hits <= confirm_looks"
            )

    @property
    def initial_variance(self) -> float:
        """Per-axis variance of a new object's position [m^2]."""
        return self.initial_position_std * self.initial_position_std

    def measurement_variance(self, confidence: float) -> float:
        """Per-axis variance [m^2] of a localization with ``confidence`` in (0, 1]."""
        std = self.measurement_std / confidence
        return std * std
