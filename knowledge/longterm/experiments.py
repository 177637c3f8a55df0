"""Execution experiments: what the robot expected an operator to do, and what it saw.

Every executed step is kept as an experiment (dissertation §6.6): the ground operator,
the symbolic state before, the state the operator's effects predicted, the state
perception reported afterwards, and the outcome. Comparing predicted with perceived state
over many runs is how an operator's prediction can be corrected later; the success counts
of the operator itself are kept by :func:`knowledge.longterm.operators.increment_trial`.
"""

from __future__ import annotations

import json
import math
import sqlite3
from collections.abc import Iterable
from dataclasses import dataclass

from knowledge.longterm.errors import ExperimentError
from knowledge.longterm.pddl_text import NAME_PATTERN, PddlTextError, check_literal

__all__ = ["Experiment", "insert_experiments", "select_experiments"]


def _ground_literals(what: str, literals: Iterable[str]) -> tuple[str, ...]:
    if isinstance(literals, str):
        raise ExperimentError(
            f"experiment {what}: expected a list of literals, got the single string {literals!r}"
        )
    out = tuple(literals)
    for lit in out:
        if not isinstance(lit, str):
            raise ExperimentError(f"experiment {what}: literal {lit!r} is not text")
        try:
            check_literal(lit, parameters=())
        except PddlTextError as exc:
            raise ExperimentError(f"experiment {what}: {lit!r} is not a ground literal: {exc}") from None
    return out


@dataclass(frozen=True)
class Experiment:
    """One execution of a ground operator.

    Attributes:
        operator: operator name (must be in the library when recorded).
        arguments: the constants the operator was applied to, in parameter order.
        state_before: ground literals that held before execution (``"(robotAt robot sideboard)"``).
        predicted: ground literals the effects predicted afterwards.
        perceived: ground literals perception reported afterwards.
        outcome: ``"success"``, ``"failure"``, ``"object_not_found"``, ... (a short name).
        time: when the execution ended [s].
    """

    operator: str
    arguments: tuple[str, ...]
    state_before: tuple[str, ...]
    predicted: tuple[str, ...]
    perceived: tuple[str, ...]
    outcome: str
    time: float

    def __post_init__(self) -> None:
        if not isinstance(self.operator, str) or not NAME_PATTERN.fullmatch(self.operator):
            raise ExperimentError(f"experiment operator {self.operator!r} is not an operator name")
        if isinstance(self.arguments, str):
            raise ExperimentError(f"experiment arguments must be a list of names, got {self.arguments!r}")
        arguments = tuple(self.arguments)
        for a in arguments:
            if not isinstance(a, str) or not NAME_PATTERN.fullmatch(a):
                raise ExperimentError(f"experiment of {self.operator}: argument {a!r} is not a constant name")
        object.__setattr__(self, "arguments", arguments)
        for what in ("state_before", "predicted", "perceived"):
            object.__setattr__(
                self, what, _ground_literals(f"of {self.operator} {what}", getattr(self, what))
            )
        if not isinstance(self.outcome, str) or not NAME_PATTERN.fullmatch(self.outcome):
            raise ExperimentError(
                f"experiment of {self.operator}: outcome {self.outcome!r} must be a short name"
            )
        try:
            t = float(self.time)
        except (TypeError, ValueError):
            raise ExperimentError(
                f"experiment of {self.operator}: time {self.time!r} is not a number"
            ) from None
        if not math.isfinite(t):
            raise ExperimentError(f"experiment of {self.operator}: time {self.time!r} must be finite")
        object.__setattr__(self, "time", t)

    @property
    def missing(self) -> tuple[str, ...]:
        """Predicted literals that were not perceived."""
        seen = set(self.perceived)
        return tuple(lit for lit in self.predicted if lit not in seen)


def insert_experiments(conn: sqlite3.Connection, experiments: Iterable[Experiment]) -> None:
    """Append experiments inside the caller's transaction."""
    conn.executemany(
        "INSERT INTO experiments (operator, arguments, state_before, predicted, perceived, outcome, time) "
        "VALUES (?, ?, ?, ?, ?, ?, ?)",
        (
            (
                e.operator,
                json.dumps(list(e.arguments)),
                json.dumps(list(e.state_before)),
                json.dumps(list(e.predicted)),
                json.dumps(list(e.perceived)),
                e.outcome,
                e.time,
            )
            for e in experiments
        ),
    )


def select_experiments(conn: sqlite3.Connection, operator: str | None = None) -> list[Experiment]:
    """Experiments in recording order, optionally of one operator only."""
    sql = "SELECT operator, arguments, state_before, predicted, perceived, outcome, time FROM experiments"
    params: tuple[str, ...] = ()
    if operator is not None:
        sql += " WHERE operator = ?"
        params = (operator,)
    sql += " ORDER BY id"
    return [
        Experiment(
            op, tuple(json.loads(a)), tuple(json.loads(b)), tuple(json.loads(p)), tuple(json.loads(q)), o, t
        )
        for op, a, b, p, q, o, t in conn.execute(sql, params)
    ]
