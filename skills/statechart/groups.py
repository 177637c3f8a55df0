"""Groups: states that share dependencies (named services), offered to other charts.

A :class:`Group` holds chart templates and a :class:`Services` registry. A chart of the
group can start only when the services its states declare in ``requires`` are present;
charts that do not need a missing service start anyway. A group also serves as a
:class:`~skills.statechart.interpreter.RemoteHandle`: a remote substate in another chart
enters one of the group's states through :meth:`Group.enter`, in process, or through
:class:`~skills.statechart.remote.RemoteGroup` when the group runs in its own process.

Files a group loaded can be edited and reloaded with :meth:`Group.reload` while the group
runs: charts already running keep the old version; every later start uses the new one. A
file that fails to load leaves the group unchanged.
"""

from __future__ import annotations

import itertools
import logging
import threading
from collections.abc import Callable, Iterable, Mapping
from pathlib import Path
from typing import Any

from skills.statechart.active import RemoteHandle
from skills.statechart.behaviour import Extensions
from skills.statechart.clock import Clock
from skills.statechart.errors import GroupNotReady, RemoteGroupError, UnknownName
from skills.statechart.interpreter import Interpreter
from skills.statechart.io import load_chart
from skills.statechart.listeners import ChartFinished, MetaEvent
from skills.statechart.model import ChartSpec
from skills.statechart.observers import Observer
from skills.statechart.profiles import ProfileTree
from skills.statechart.validation import validate_chart

__all__ = ["Group", "Services"]

logger = logging.getLogger(__name__)


class Services:
    """Named services (robot interface, memory, ...); waiters wake when one appears."""

    def __init__(self, services: Mapping[str, Any] | None = None) -> None:
        self._services: dict[str, Any] = dict(services or {})
        self._cv = threading.Condition()

    def provide(self, name: str, service: Any) -> None:
        with self._cv:
            self._services[name] = service
            self._cv.notify_all()

    def withdraw(self, name: str) -> None:
        with self._cv:
            self._services.pop(name, None)

    def has(self, name: str) -> bool:
        return name in self._services

    def get(self, name: str) -> Any:
        try:
            return self._services[name]
        except KeyError:
            raise UnknownName(name, "service", self._services) from None

    def names(self) -> tuple[str, ...]:
        return tuple(self._services)

    def wait_for(self, names: Iterable[str], timeout: float | None) -> frozenset[str]:
        """Wait until all ``names`` are provided; returns those still missing."""
        wanted = frozenset(names)
        with self._cv:
            self._cv.wait_for(lambda: wanted <= self._services.keys(), timeout)
            return wanted - self._services.keys()


class Group:
    """A statechart group ``G = (S, O, C)``: states, services and configuration.

    Args:
        name: the group's name (remote substates refer to it).
        charts: the charts whose templates the group offers.
        services: the services its states may use.
        extensions, profiles, profile, clock, observers: passed to every interpreter.
        remote_groups: groups this group's charts use through remote substates.
    """

    def __init__(
        self,
        name: str,
        charts: Iterable[ChartSpec] = (),
        *,
        services: Services | None = None,
        extensions: Extensions | None = None,
        profiles: ProfileTree | None = None,
        profile: str | None = None,
        clock: Clock | None = None,
        observers: Iterable[Observer] = (),
        remote_groups: Mapping[str, RemoteHandle] | None = None,
    ) -> None:
        self.name = name
        self.services = services or Services()
        self.extensions = extensions or Extensions.default()
        self.profiles = profiles or ProfileTree()
        self.profile = profile
        self.clock = clock
        self.observers = list(observers)
        self.remote_groups: dict[str, RemoteHandle] = dict(remote_groups or {})
        self._charts: dict[str, ChartSpec] = {}
        self._files: dict[str, Path] = {}
        self._lock = threading.Lock()
        self._calls: dict[int, Interpreter] = {}
        self._ids = itertools.count(1)
        for c in charts:
            self.add(c)

    # -- contents
    def add(self, chart: ChartSpec) -> None:
        """Offer ``chart`` (validated with the group's extensions) and its templates."""
        validate_chart(chart, self.extensions)
        with self._lock:
            self._charts[chart.name] = chart

    def load(self, path: str | Path) -> ChartSpec:
        """Load a chart file into the group and remember it for :meth:`reload`."""
        p = Path(path).resolve()
        chart = load_chart(p, extensions=self.extensions)
        with self._lock:
            self._charts[chart.name] = chart
            self._files[chart.name] = p
        return chart

    def reload(self, name_or_path: str | Path) -> ChartSpec:
        """Load an edited chart file again; the group keeps the old version on error."""
        p = self._files.get(str(name_or_path)) or Path(name_or_path).resolve()
        chart = load_chart(p, extensions=self.extensions)
        with self._lock:
            old = next((n for n, f in self._files.items() if f == p), None)
            if old is not None and old != chart.name:
                self._charts.pop(old, None)
                self._files.pop(old, None)
            self._charts[chart.name] = chart
            self._files[chart.name] = p
        logger.info("group %s: reloaded chart %s from %s", self.name, chart.name, p)
        return chart

    def charts(self) -> tuple[str, ...]:
        return tuple(self._charts)

    def offered(self) -> tuple[str, ...]:
        """Every state template the group can run (chart roots and their templates)."""
        names: list[str] = []
        for c in self._charts.values():
            for n in c.states:
                if n not in names:
                    names.append(n)
        return tuple(names)

    def chart(self, name: str) -> ChartSpec:
        """The chart ``name``, or a chart rooted at the template ``name``."""
        with self._lock:
            if name in self._charts:
                return self._charts[name]
            for c in self._charts.values():
                if name in c.states:
                    return c.rooted_at(name)
        raise UnknownName(name, f"chart or state of group {self.name!r}", self.offered())

    # -- readiness
    def missing(self, chart: str | None = None) -> frozenset[str]:
        """Services missing for ``chart`` (default: for the whole group)."""
        if chart is None:
            need = frozenset(s for c in self._charts.values() for s in c.requires())
        else:
            need = self.chart(chart).requires()
        return frozenset(s for s in need if not self.services.has(s))

    @property
    def ready(self) -> bool:
        """Whether every service any of the group's charts needs is present."""
        return not self.missing()

    def interpreter(self, chart: str, *, wait: float | None = 0.0) -> Interpreter:
        """A new interpreter for ``chart``; waits up to ``wait`` [s] for missing services.

        Raises:
            GroupNotReady: naming the services still missing.
        """
        spec = self.chart(chart)
        need = spec.requires()
        missing = (
            self.services.wait_for(need, wait)
            if wait
            else frozenset(s for s in need if not self.services.has(s))
        )
        if missing:
            raise GroupNotReady(self.name, chart, missing)
        return Interpreter(
            spec,
            extensions=self.extensions,
            clock=self.clock,
            profiles=self.profiles,
            profile=self.profile,
            observers=self.observers,
            services=self.services,
            remote_groups=self.remote_groups,
        )

    def start(
        self, chart: str, inputs: Mapping[str, Any] | None = None, *, wait: float | None = 0.0
    ) -> Interpreter:
        """Start ``chart`` with ``inputs``; see :meth:`interpreter`."""
        return self.interpreter(chart, wait=wait).start(inputs)

    # -- RemoteHandle
    def enter(
        self,
        state: str,
        inputs: Mapping[str, Any],
        on_done: Callable[[str, Mapping[str, Any]], None],
        on_failure: Callable[[str], None],
    ) -> int:
        """Run ``state`` for a remote substate; report its outcome through the callbacks."""
        try:
            interp = self.interpreter(state)
        except (GroupNotReady, UnknownName) as exc:
            raise RemoteGroupError(str(exc)) from exc
        call = next(self._ids)

        def listener(ev: MetaEvent) -> None:
            if isinstance(ev, ChartFinished):
                with self._lock:
                    self._calls.pop(call, None)
                if interp.error is not None:
                    on_failure(interp.error)
                else:
                    on_done(ev.outcome, ev.outputs)

        interp.attach(listener)
        with self._lock:
            self._calls[call] = interp
        interp.start(inputs)
        return call

    def cancel(self, call: int) -> None:
        """Break a state started through :meth:`enter`."""
        with self._lock:
            interp = self._calls.pop(call, None)
        if interp is not None:
            interp.stop()

    def active_calls(self) -> int:
        with self._lock:
            return len(self._calls)
