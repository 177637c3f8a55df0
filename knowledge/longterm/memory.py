"""The long-term memory: what the robot learned itself, kept across restarts.

One object over one SQLite file (:class:`~knowledge.longterm.store.Store`): observations
and the common places clustered from them, the operator library with its success counts,
and the execution experiments. Every method is one transaction: it either happens
completely or, on bad input or a crash, not at all.
"""

from __future__ import annotations

import logging
from collections import Counter
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import Any

from knowledge.errors import UnknownEntity, WrongType
from knowledge.longterm.common_places import CommonPlace, PlaceClustering, PlacementLookup, cluster_places
from knowledge.longterm.errors import ExperimentError
from knowledge.longterm.experiments import Experiment, insert_experiments, select_experiments
from knowledge.longterm.observations import (
    Observation,
    insert_observations,
    make_observation,
    select_observations,
)
from knowledge.longterm.operators import (
    OperatorSpec,
    increment_trial,
    select_operator,
    select_operators,
    upsert_operator,
)
from knowledge.longterm.store import Store, Synchronous

__all__ = ["LONGTERM_FILE", "LongTermMemory"]

logger = logging.getLogger(__name__)

#: File name of the long-term store inside the memory folder (``$TASKEXEC_HOME``).
LONGTERM_FILE = "longterm.sqlite3"


class LongTermMemory:
    """Persistent memory of observations, operators and experiments.

    Args:
        path: the SQLite file (conventionally ``store_dir / LONGTERM_FILE``); created if absent.
        synchronous: SQLite durability, ``"NORMAL"`` or ``"FULL"`` (see :mod:`knowledge.longterm.store`).
        read_only: read an existing store without writing anything (:class:`Store`).
        clustering: parameters for :meth:`common_places`.

    Raises:
        StoreError: the file is not a taskexec long-term store, is damaged, or is newer.
    """

    def __init__(
        self,
        path: Path,
        *,
        synchronous: Synchronous = "NORMAL",
        clustering: PlaceClustering | None = None,
        read_only: bool = False,
    ) -> None:
        self._store = Store(Path(path), synchronous=synchronous, read_only=read_only)
        self.clustering = clustering or PlaceClustering()
        #: what this object has written since it was opened (committed), by kind: for the
        #: line that says what an interrupted run kept
        self.recorded: Counter[str] = Counter()

    def recorded_summary(self) -> str:
        """What this object wrote since it was opened, in words."""
        parts = [
            f"{n} {what if n != 1 else what[:-1]}"
            for what, n in (
                ("executions", self.recorded["executions"]),
                ("observations", self.recorded["observations"]),
            )
            if n
        ]
        if not parts:
            return "nothing was written to long-term memory"
        return "long-term memory kept what ended before: " + ", ".join(parts)

    @property
    def path(self) -> Path:
        """The SQLite file."""
        return self._store.path

    @property
    def schema_version(self) -> int:
        """Schema version of the file."""
        return self._store.schema_version

    # --- observations and common places ---------------------------------------------------

    def record_observation(self, class_name: str, instance: str, position: Any, time: float) -> None:
        """Keep one sighting of ``instance`` (of ``class_name``) at ``position`` [m] at ``time`` [s].

        Raises:
            ObservationError, InvalidPose: bad names, time or position; nothing is written.
        """
        obs = make_observation(class_name, instance, position, time)
        with self._store.transaction() as conn:
            insert_observations(conn, (obs,))
        self.recorded["observations"] += 1

    def record_observations(self, observations: Iterable[Observation | tuple[str, str, Any, float]]) -> int:
        """Keep many sightings in one transaction (all or none); returns how many.

        Each item is an :class:`Observation` or a ``(class_name, instance, position, time)``
        tuple. Items are validated as they are written; a bad one rolls back the whole batch.
        """

        def checked() -> Iterable[Observation]:
            for item in observations:
                if isinstance(item, Observation):
                    yield make_observation(item.class_name, item.instance, item.position, item.time)
                else:
                    yield make_observation(*item)

        with self._store.transaction() as conn:
            n = insert_observations(conn, checked())
        self.recorded["observations"] += n
        return n

    def observations(
        self, class_name: str | None = None, *, descendants: Callable[[str], Iterable[str]] | None = None
    ) -> list[Observation]:
        """Sightings in recording order: all, those of ``class_name``, or of it and its descendants.

        Args:
            class_name: restrict to this class; None for every observation.
            descendants: a function listing the subclasses of a class (``Ontology.descendants``);
                with it, observations of those classes are included.
        """
        with self._store.reading() as conn:
            if class_name is None:
                return select_observations(conn)
            return select_observations(conn, self._classes(class_name, descendants))

    @staticmethod
    def _classes(class_name: str, descendants: Callable[[str], Iterable[str]] | None) -> list[str]:
        names = [class_name]
        if descendants is not None:
            names.extend(descendants(class_name))
        return names

    def common_places(
        self,
        class_name: str,
        navigation: PlacementLookup | None = None,
        *,
        descendants: Callable[[str], Iterable[str]] | None = None,
        clustering: PlaceClustering | None = None,
    ) -> list[CommonPlace]:
        """Places where ``class_name`` (and, with ``descendants``, its subclasses) was seen.

        Args:
            class_name: the class.
            navigation: the navigation graph (anything with ``placement_containing(point)``);
                names each place's symbolic location.
            descendants: function listing the subclasses of a class.
            clustering: overrides this memory's clustering parameters.

        Returns:
            Places, most frequent first (see :func:`~knowledge.longterm.common_places.cluster_places`).
        """
        obs = self.observations(class_name, descendants=descendants)
        return cluster_places(class_name, obs, navigation, clustering or self.clustering)

    # --- operators --------------------------------------------------------------------

    def put_operator(self, spec: OperatorSpec, *, keep_statistics: bool = True) -> None:
        """Add or replace an operator.

        With ``keep_statistics`` (default) an operator already stored keeps its trial and
        success counts, so loading the operator file again does not forget what was learned;
        pass False to store the counts of ``spec`` (restoring an export).
        """
        if not isinstance(spec, OperatorSpec):
            raise WrongType(f"put_operator needs an OperatorSpec, got {type(spec).__name__}")
        with self._store.transaction() as conn:
            upsert_operator(conn, spec, keep_statistics=keep_statistics)

    def put_operators(self, specs: Iterable[OperatorSpec], *, keep_statistics: bool = True) -> None:
        """Add or replace several operators in one transaction."""
        specs = tuple(specs)
        for spec in specs:
            if not isinstance(spec, OperatorSpec):
                raise WrongType(f"put_operators needs OperatorSpec records, got {type(spec).__name__}")
        with self._store.transaction() as conn:
            for spec in specs:
                upsert_operator(conn, spec, keep_statistics=keep_statistics)

    def operators(self) -> tuple[OperatorSpec, ...]:
        """Every operator, by name."""
        with self._store.reading() as conn:
            return select_operators(conn)

    def operator(self, name: str) -> OperatorSpec:
        """The operator ``name``.

        Raises:
            UnknownEntity: no such operator (the message lists close matches).
        """
        with self._store.reading() as conn:
            spec = select_operator(conn, name)
            if spec is None:
                known = [r[0] for r in conn.execute("SELECT name FROM operators")]
                raise UnknownEntity(name, "operator", known)
        return spec

    def record_trial(self, operator: str, success: bool) -> None:
        """Count one execution of ``operator`` (atomic increment of trials and successes).

        Raises:
            UnknownEntity: no such operator; nothing is changed.
        """
        with self._store.transaction() as conn:
            if not increment_trial(conn, operator, bool(success)):
                known = [r[0] for r in conn.execute("SELECT name FROM operators")]
                raise UnknownEntity(operator, "operator", known)

    # --- experiments ------------------------------------------------------------------

    def record_execution(self, experiment: Experiment) -> None:
        """Count one execution of the experiment's operator (a success when its outcome is
        ``success``) and keep the experiment, in one transaction: the trial counts and the
        experiment rows never disagree, whenever the process stops.

        Raises:
            UnknownEntity: its operator is not in the library; nothing is changed.
            ExperimentError: not an :class:`Experiment`.
        """
        if not isinstance(experiment, Experiment):
            raise ExperimentError(
                f"record_execution needs an Experiment record, got {type(experiment).__name__}"
            )
        with self._store.transaction() as conn:
            if not increment_trial(conn, experiment.operator, experiment.outcome == "success"):
                known = [r[0] for r in conn.execute("SELECT name FROM operators")]
                raise UnknownEntity(experiment.operator, "operator", known)
            insert_experiments(conn, (experiment,))
        self.recorded["executions"] += 1

    def record_experiment(self, experiment: Experiment) -> None:
        """Keep one execution experiment.

        Raises:
            UnknownEntity: its operator is not in the library.
            ExperimentError: not an :class:`Experiment`.
        """
        self.record_experiments((experiment,))

    def record_experiments(self, experiments: Iterable[Experiment]) -> None:
        """Keep several experiments in one transaction (all or none)."""
        batch = tuple(experiments)
        for e in batch:
            if not isinstance(e, Experiment):
                raise ExperimentError(f"record_experiment needs an Experiment record, got {type(e).__name__}")
        with self._store.transaction() as conn:
            known = {r[0] for r in conn.execute("SELECT name FROM operators")}
            for e in batch:
                if e.operator not in known:
                    raise UnknownEntity(e.operator, "operator", known)
            insert_experiments(conn, batch)

    def experiments(self, operator: str | None = None) -> list[Experiment]:
        """Experiments in recording order, optionally of one operator."""
        with self._store.reading() as conn:
            return select_experiments(conn, operator)

    # --- whole-memory operations ----------------------------------------------------------

    def restore(
        self,
        observations: Iterable[Observation],
        operators: Iterable[OperatorSpec],
        experiments: Iterable[Experiment],
    ) -> None:
        """Write an imported memory (observations, operators with their counts, experiments) at once.

        All of it is one transaction: a bad record leaves the store as it was. Operators
        already present are overwritten, counts included.
        """
        obs = tuple(make_observation(o.class_name, o.instance, o.position, o.time) for o in observations)
        ops = tuple(operators)
        exps = tuple(experiments)
        with self._store.transaction() as conn:
            for spec in ops:
                upsert_operator(conn, spec, keep_statistics=False)
            known = {r[0] for r in conn.execute("SELECT name FROM operators")}
            for e in exps:
                if e.operator not in known:
                    raise UnknownEntity(e.operator, "operator", known)
            insert_observations(conn, obs)
            insert_experiments(conn, exps)

    def close(self) -> None:
        """Flush and close the file; later calls raise StoreError."""
        self._store.close()

    def __enter__(self) -> LongTermMemory:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
