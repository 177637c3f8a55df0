"""Observers: named data sources whose updates evaluate the conditions installed on them.

Conditions are evaluated where the data changes (in the thread that calls
:meth:`Observer.update`), not polled by the chart; a condition fires its event once,
the first time it holds, and is then removed. The interpreter installs a substate's
conditions when the substate is entered and removes them when it is left.
"""

from __future__ import annotations

import logging
import threading
from collections.abc import Callable, Mapping
from typing import Any

from skills.statechart.conditions import MISSING, CheckRegistry, Expr, FieldRef, compile_condition, fields_of
from skills.statechart.datatypes import TypeRegistry
from skills.statechart.errors import ParameterTypeError, UnknownName

__all__ = ["InstalledCondition", "Observer", "ObserverHub"]

logger = logging.getLogger(__name__)


class InstalledCondition:
    """A compiled condition listening to one or more observers; fires once."""

    __slots__ = ("_env", "_fire", "_lock", "_observers", "_test", "done", "fields", "text")

    def __init__(
        self, test: Callable[[Any], bool], fields: frozenset[FieldRef], fire: Callable[[], None], text: str
    ) -> None:
        self._test = test
        self._fire = fire
        self._lock = threading.Lock()
        self._observers: list[Observer] = []
        self._env: dict[str, Observer] = {}
        self.fields = fields
        self.text = text
        self.done = False

    def evaluate(self) -> bool:
        """Evaluate; fire and uninstall the first time it holds. Returns whether it fired."""
        if self.done:
            return False
        if not self._test(self._env):
            return False
        with self._lock:
            if self.done:
                return False
            self.done = True
        self.remove()
        self._fire()
        return True

    def remove(self) -> None:
        """Uninstall from every observer (idempotent)."""
        self.done = True
        for obs in self._observers:
            obs._remove(self)
        self._observers.clear()


class Observer:
    """A data source with declared, typed fields (``hand.pose``, ``ft.force``)."""

    def __init__(self, name: str, fields: Mapping[str, str], types: TypeRegistry | None = None) -> None:
        self.name = name
        self.fields = dict(fields)
        self._types = types or TypeRegistry.default()
        for t in self.fields.values():
            self._types.get(t)
        self._values: dict[str, Any] = {}
        self._conditions: dict[str, list[InstalledCondition]] = {f: [] for f in self.fields}
        self._lock = threading.Lock()

    def get(self, field: str) -> Any:
        """The latest value of ``field`` (:data:`MISSING` before the first update)."""
        return self._values.get(field, MISSING)

    def values(self) -> dict[str, Any]:
        return dict(self._values)

    def update(self, values: Mapping[str, Any] | None = None, **changes: Any) -> None:
        """Set new field values, then evaluate the conditions that read them (here, now)."""
        new = dict(values or {}, **changes)
        for key, value in new.items():
            ftype = self.fields.get(key)
            if ftype is None:
                raise UnknownName(key, f"field of observer {self.name!r}", self.fields)
            if not self._types.check(ftype, value):
                raise ParameterTypeError(
                    f"observer {self.name!r}: field {key!r} needs a {ftype}, got {value!r}"
                )
        with self._lock:
            self._values.update(new)
            todo: list[InstalledCondition] = []
            for key in new:
                for c in self._conditions[key]:
                    if c not in todo:
                        todo.append(c)
        for c in todo:
            c.evaluate()

    def _add(self, cond: InstalledCondition, fields: list[str]) -> None:
        with self._lock:
            for f in fields:
                self._conditions[f].append(cond)

    def _remove(self, cond: InstalledCondition) -> None:
        with self._lock:
            for lst in self._conditions.values():
                if cond in lst:
                    lst.remove(cond)

    def installed(self) -> int:
        """Number of installed conditions (for tests and inspection)."""
        with self._lock:
            return len({id(c) for lst in self._conditions.values() for c in lst})


class ObserverHub:
    """The observers an interpreter reads, by name."""

    def __init__(self, observers: Mapping[str, Observer] | None = None) -> None:
        self.observers: dict[str, Observer] = dict(observers or {})

    def install(
        self,
        expr: Expr,
        fire: Callable[[], None],
        checks: CheckRegistry,
        params: Mapping[str, Any],
        text: str,
    ) -> InstalledCondition:
        """Compile ``expr``, attach it to every observer it reads, and evaluate it once now."""
        fields = fields_of(expr)
        for f in fields:
            if f.scope not in self.observers:
                raise UnknownName(f.scope, "observer", self.observers)

        def getter(f: FieldRef) -> Callable[[Any], Any]:
            scope, key = f.scope, f.key
            return lambda env: env[scope].get(key)

        env = {n: self.observers[n] for n in {f.scope for f in fields}}
        test = compile_condition(expr, getter, checks, params, initial_env=env)
        cond = InstalledCondition(test, fields, fire, text)
        cond._env = env
        by_obs: dict[str, list[str]] = {}
        for f in fields:
            by_obs.setdefault(f.scope, []).append(f.key)
        for name, keys in by_obs.items():
            obs = self.observers[name]
            cond._observers.append(obs)
            obs._add(cond, keys)
        cond.evaluate()
        return cond
