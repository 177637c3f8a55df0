"""The load-time checks of a chart: what :func:`validate_chart` refuses and why.

Unknown states and types, inter-level transitions, exactly one initial substate, cycles
of templates, guards and triggers that do not fit their data, required inputs without a
mapping or default, and mappings between incompatible types. Errors name the chart, the
state, the parameter and where the spec came from (``file:line`` or the builder call).
"""

from __future__ import annotations

import logging
from collections.abc import Mapping
from typing import Any

from skills.statechart.behaviour import Extensions
from skills.statechart.conditions import (
    Expr,
    FieldRef,
    params_of,
    to_text,
    validate_condition,
)
from skills.statechart.errors import (
    ConditionError,
    InvalidTransition,
    ParameterMappingError,
    StatechartError,
    UnknownState,
)
from skills.statechart.model import (
    ChartSpec,
    ConditionSpec,
    MappingSource,
    MappingSpec,
    MappingTarget,
    StateSpec,
    SubstateKind,
    SubstateSpec,
)

__all__ = ["validate_chart"]

logger = logging.getLogger(__name__)


class _Validator:
    def __init__(self, chart: ChartSpec, ext: Extensions) -> None:
        self.chart = chart
        self.ext = ext

    def run(self) -> None:
        chart = self.chart
        if chart.root not in chart.states:
            raise UnknownState(
                chart.root, chart.states, where=f"chart {chart.name!r} (root)", source=chart.origin
            )
        for obs in chart.observers.values():
            for fname, ftype in obs.fields.items():
                self.ext.types.get(ftype, source=f"{chart.origin or chart.name}: observer {obs.name}.{fname}")
        self._check_cycles()
        for name in chart.reachable():
            self._check_state(chart.states[name])
        # remote interfaces and templates only reachable from dynamic states are checked too
        for state in chart.states.values():
            if state.name not in chart.reachable():
                self._check_state(state)

    def fail_mapping(
        self, state: StateSpec, param: str, message: str, origin: str | None
    ) -> ParameterMappingError:
        return ParameterMappingError(
            self.chart.name, state.name, param, message, source=origin or state.origin
        )

    def _check_cycles(self) -> None:
        chart = self.chart
        visiting: list[str] = []
        done: set[str] = set()

        def visit(name: str) -> None:
            if name in done:
                return
            if name in visiting:
                cycle = " -> ".join([*visiting[visiting.index(name) :], name])
                raise InvalidTransition(
                    f"{chart.origin or chart.name}: state {name!r} contains itself ({cycle}); "
                    "entering it would recurse for ever"
                )
            visiting.append(name)
            for sub in chart.states[name].substates:
                if sub.kind is SubstateKind.LOCAL and sub.state is not None and sub.state in chart.states:
                    visit(sub.state)
            visiting.pop()
            done.add(name)

        for n in chart.states:
            visit(n)

    def _check_params(self, state: StateSpec) -> None:
        types = self.ext.types
        for kind, params in (("input", state.inputs), ("local", state.locals), ("output", state.outputs)):
            seen: set[str] = set()
            for p in params:
                where = f"{state.origin or self.chart.name}: state {state.name!r}, {kind} {p.key!r}"
                if p.key in seen:
                    raise StatechartError(f"{where}: declared twice")
                seen.add(p.key)
                types.get(p.type, source=where)
                if p.has_default and p.default is not None and not types.check(p.type, p.default):
                    raise self.fail_mapping(
                        state,
                        p.key,
                        f"default {p.default!r} is not a {p.type} (it fits: {types.describe(p.default)})",
                        state.origin,
                    )

    def _check_state(self, state: StateSpec) -> None:
        chart = self.chart
        self._check_params(state)
        if state.behaviour is not None and self.ext.behaviours.names():
            self.ext.behaviours.get(state.behaviour, source=state.origin)
        names: set[str] = set()
        for sub in state.substates:
            where = sub.origin or state.origin
            if sub.name in names:
                raise StatechartError(f"{where}: state {state.name!r} has two substates named {sub.name!r}")
            if "/" in sub.name or not sub.name:
                raise StatechartError(
                    f"{where}: substate name {sub.name!r} must be non-empty and without '/'"
                )
            names.add(sub.name)
            if sub.kind in (SubstateKind.LOCAL, SubstateKind.REMOTE):
                if not sub.state:
                    raise StatechartError(
                        f"{where}: substate {sub.name!r} ({sub.kind.value}) needs a 'state'"
                    )
                if sub.state not in chart.states:
                    raise UnknownState(
                        sub.state, chart.states, where=f"substate {state.name}/{sub.name}", source=where
                    )
            if sub.kind is SubstateKind.REMOTE and not sub.group:
                raise StatechartError(
                    f"{where}: remote substate {sub.name!r} needs the 'group' that offers it"
                )
            if sub.kind is SubstateKind.DYNAMIC_REMOTE and not sub.state_input:
                raise StatechartError(
                    f"{where}: dynamic remote substate {sub.name!r} needs 'state_input', "
                    "the input naming its state"
                )
            if sub.spread_input is not None:
                if sub.kind is not SubstateKind.DYNAMIC_REMOTE:
                    raise StatechartError(
                        f"{where}: substate {sub.name!r} ({sub.kind.value}) cannot have 'spread_input'; "
                        "only a dynamic remote substate spreads an input into the state it becomes"
                    )
                if sub.spread_input == sub.state_input:
                    raise StatechartError(
                        f"{where}: dynamic remote substate {sub.name!r}: 'spread_input' and "
                        f"'state_input' must be different inputs, both are {sub.state_input!r}"
                    )
            if sub.kind is SubstateKind.END and (sub.state or sub.timers or sub.conditions):
                raise StatechartError(
                    f"{where}: end state {sub.name!r} cannot have a template, timers or conditions"
                )
            self._check_triggers(state, sub)
        if state.substates and state.initial is None:
            raise InvalidTransition(
                f"{state.origin or chart.name}: state {state.name!r} has substates but no initial substate; "
                f"choose one of {', '.join(repr(s.name) for s in state.substates)}"
            )
        if not state.substates and state.initial is not None:
            raise InvalidTransition(
                f"{state.origin or chart.name}: state {state.name!r} has an initial substate but no substates"
            )
        if state.initial is not None:
            init = state.initial
            if init.target not in names:
                raise self._inter_level(state, "initial", init.target, init.origin)
            for m in init.mappings:
                if m.source is MappingSource.OUTPUT:
                    raise self.fail_mapping(
                        state,
                        m.target_key,
                        "the initial transition has no previous state to map outputs from",
                        init.origin,
                    )
            self._check_mappings(state, None, state.substate(init.target), init.mappings, None, init.origin)
        for t in state.transitions:
            where = t.origin or state.origin
            if t.source not in names:
                raise self._inter_level(state, "source", t.source, where)
            if t.target not in names:
                raise self._inter_level(state, "target", t.target, where)
            src = state.substate(t.source)
            if src.kind is SubstateKind.END:
                raise InvalidTransition(
                    f"{where}: end state {t.source!r} of {state.name!r} cannot have transitions"
                )
            if not t.event:
                raise InvalidTransition(f"{where}: transition {t.source} -> {t.target} needs an event")
            fn = self.ext.functions.function(t.function, source=where) if t.function else None
            if t.guard is not None:
                self._check_guard(state, src, t.guard, where)
            self._check_mappings(
                state, src, state.substate(t.target), t.mappings, fn.provides if fn else None, where
            )
        self._warn_unhandled_outcomes(state)

    def _inter_level(self, state: StateSpec, role: str, name: str, origin: str | None) -> InvalidTransition:
        where = origin or state.origin or self.chart.name
        siblings = ", ".join(repr(s.name) for s in state.substates)
        hint = ""
        if "/" in name or name not in state.substate_map:
            hint = (
                " (transitions only connect substates of the same parent; "
                "inter-level transitions are not allowed)"
            )
        return InvalidTransition(
            f"{where}: {role} {name!r} of a transition in state {state.name!r} is not one of its substates "
            f"[{siblings}]{hint}"
        )

    def _template(self, sub: SubstateSpec) -> StateSpec | None:
        return self.chart.states.get(sub.state) if sub.state else None

    def _check_guard(self, parent: StateSpec, src: SubstateSpec, guard: Expr, where: str | None) -> None:
        tpl = self._template(src)
        dynamic = src.kind is SubstateKind.DYNAMIC_REMOTE

        def field_type(f: FieldRef) -> str | None:
            scopes: dict[str, Mapping[str, Any] | None] = {
                "event": None,
                "output": None if dynamic else (tpl.output_map if tpl else {}),
                "input": parent.input_map,
                "local": parent.local_map,
            }
            if f.scope not in scopes:
                raise ConditionError(
                    f"{where}: guard {to_text(guard)!r}: unknown scope {f.scope!r}; guards read "
                    "event.KEY, output.KEY (source outputs), input.KEY and local.KEY (parent)"
                )
            params = scopes[f.scope]
            if params is None:
                return "any"
            if f.key not in params:
                known = ", ".join(sorted(params)) or "none"
                raise ConditionError(
                    f"{where}: guard {to_text(guard)!r}: no {f.scope} parameter {f.key!r}; known: {known}"
                )
            return str(params[f.key].type)

        try:
            validate_condition(guard, field_type, {}, self.ext.checks, what="guard")
        except ConditionError as exc:
            msg = str(exc)
            raise ConditionError(msg if where and msg.startswith(where) else f"{where}: {msg}") from None

    def _check_triggers(self, parent: StateSpec, sub: SubstateSpec) -> None:
        chart = self.chart
        tpl = self._template(sub)
        where = sub.origin or parent.origin
        inputs = {p.key: p.type for p in tpl.inputs} if tpl else {}
        for timer in sub.timers:
            if isinstance(timer.after, str):
                ptype = inputs.get(timer.after)
                if ptype not in ("int", "float"):
                    raise StatechartError(
                        f"{where}: timer {timer.event!r} of {sub.name!r} waits for input {timer.after!r}, "
                        f"which is not an int or float input of {sub.state!r} "
                        f"(inputs: {', '.join(inputs) or 'none'})"
                    )
            elif not (isinstance(timer.after, (int, float)) and timer.after >= 0):
                raise StatechartError(
                    f"{where}: timer {timer.event!r} needs a delay >= 0 [s], got {timer.after!r}"
                )
        for cond in sub.conditions:

            def field_type(f: FieldRef, cond: ConditionSpec = cond) -> str | None:
                obs = chart.observers.get(f.scope)
                if obs is None:
                    raise ConditionError(
                        f"{where}: condition {to_text(cond.when)!r} reads observer {f.scope!r}, "
                        "which the chart "
                        f"does not declare (observers: {', '.join(sorted(chart.observers)) or 'none'})"
                    )
                if f.key not in obs.fields:
                    raise ConditionError(
                        f"{where}: condition {to_text(cond.when)!r}: observer {f.scope!r} "
                        f"has no field {f.key!r} "
                        f"(fields: {', '.join(sorted(obs.fields))})"
                    )
                return obs.fields[f.key]

            missing = params_of(cond.when) - set(inputs)
            if missing:
                raise ConditionError(
                    f"{where}: condition {to_text(cond.when)!r} uses ${sorted(missing)[0]}, not an input of "
                    f"{sub.state!r} (inputs: {', '.join(inputs) or 'none'})"
                )
            validate_condition(cond.when, field_type, inputs, self.ext.checks)

    def _check_mappings(
        self,
        parent: StateSpec,
        src: SubstateSpec | None,
        dst: SubstateSpec,
        mappings: tuple[MappingSpec, ...],
        provided: frozenset[str] | None,
        where: str | None,
    ) -> None:
        types = self.ext.types
        src_tpl = self._template(src) if src is not None else None
        dst_tpl = self._template(dst)
        dst_open = dst.kind is SubstateKind.DYNAMIC_REMOTE
        mapped: set[str] = set()
        for m in mappings:
            # type of the value before conversion
            if m.source is MappingSource.OUTPUT:
                if src is None:
                    raise self.fail_mapping(
                        parent, m.target_key, "no previous state to map an output from", where
                    )
                if src.kind is SubstateKind.DYNAMIC_REMOTE or src_tpl is None:
                    stype = "any"
                else:
                    p = src_tpl.output_map.get(m.key or "")
                    if p is None:
                        raise self.fail_mapping(
                            src_tpl,
                            m.key or "",
                            f"mapping {m.describe()}: {src.name!r} ({src_tpl.name}) has no such "
                            f"output (outputs: {', '.join(src_tpl.output_map) or 'none'})",
                            where,
                        )
                    stype = p.type
            elif m.source in (MappingSource.PARENT_INPUT, MappingSource.PARENT_LOCAL):
                params = parent.input_map if m.source is MappingSource.PARENT_INPUT else parent.local_map
                p = params.get(m.key or "")
                if p is None:
                    raise self.fail_mapping(
                        parent,
                        m.key or "",
                        f"mapping {m.describe()}: the parent has no such "
                        f"{m.source.value.split('.')[1]} parameter (known: {', '.join(params) or 'none'})",
                        where,
                    )
                stype = p.type
            elif m.source is MappingSource.EVENT:
                stype = "any"
            else:
                stype = ""
            if m.via:
                conv = self.ext.functions.converter(m.via, source=where)
                if stype and not types.compatible(stype, conv.from_type):
                    raise self.fail_mapping(
                        dst_tpl or parent,
                        m.target_key,
                        f"mapping {m.describe()}: converter {m.via!r} takes {conv.from_type}, got {stype}",
                        where,
                    )
                stype = conv.to_type
            # type of the target
            if m.target is MappingTarget.INPUT:
                if dst.kind is SubstateKind.END:
                    raise self.fail_mapping(
                        parent,
                        m.target_key,
                        f"mapping {m.describe()}: end state {dst.name!r} has no inputs; "
                        "map into parent.output instead",
                        where,
                    )
                if dst_open:
                    ttype = "any"
                else:
                    assert dst_tpl is not None
                    tp = dst_tpl.input_map.get(m.target_key)
                    if tp is None:
                        raise self.fail_mapping(
                            dst_tpl,
                            m.target_key,
                            f"mapping {m.describe()}: {dst.name!r} ({dst_tpl.name}) has no such "
                            f"input (inputs: {', '.join(dst_tpl.input_map) or 'none'})",
                            where,
                        )
                    ttype = tp.type
                mapped.add(m.target_key)
                owner = dst_tpl or parent
            else:
                params = parent.local_map if m.target is MappingTarget.PARENT_LOCAL else parent.output_map
                tp = params.get(m.target_key)
                if tp is None:
                    raise self.fail_mapping(
                        parent,
                        m.target_key,
                        f"mapping {m.describe()}: the parent has no such "
                        f"{m.target.value.split('.')[1]} parameter (known: {', '.join(params) or 'none'})",
                        where,
                    )
                ttype = tp.type
                owner = parent
            if m.source is MappingSource.VALUE and not m.via:
                if not types.check(ttype, m.value):
                    raise self.fail_mapping(
                        owner,
                        m.target_key,
                        f"mapping {m.describe()}: the value is not a {ttype} "
                        f"(it fits: {types.describe(m.value)})",
                        where,
                    )
            elif stype and not types.compatible(stype, ttype):
                raise self.fail_mapping(
                    owner,
                    m.target_key,
                    f"mapping {m.describe()}: type mismatch, {stype} cannot be mapped into {ttype}"
                    + (
                        "; add a converter with 'via' (e.g. position_of for pose -> vector3)"
                        if stype == "pose"
                        else ""
                    ),
                    where,
                )
        if provided:
            mapped |= provided
        if dst_tpl is not None and dst.kind in (SubstateKind.LOCAL, SubstateKind.REMOTE):
            for p in dst_tpl.inputs:
                if p.required and p.key not in mapped:
                    how = f"the transition from {src.name!r}" if src is not None else "the initial transition"
                    raise self.fail_mapping(
                        dst_tpl,
                        p.key,
                        f"required input ({p.type}) of substate {parent.name}/{dst.name} "
                        f"has no mapping on {how} "
                        "and no default; add a mapping or a default",
                        where,
                    )
        if dst.kind is SubstateKind.DYNAMIC_REMOTE and dst.state_input not in mapped:
            raise self.fail_mapping(
                parent,
                dst.state_input or "",
                f"dynamic remote substate {dst.name!r} needs its state name mapped "
                f"into input {dst.state_input!r}",
                where,
            )

    def _warn_unhandled_outcomes(self, state: StateSpec) -> None:
        handled = {(t.source, t.event) for t in state.transitions}
        for sub in state.substates:
            tpl = self._template(sub)
            if sub.kind is SubstateKind.LOCAL and tpl is not None:
                for outcome in tpl.outcomes:
                    if (sub.name, outcome) not in handled:
                        logger.debug(
                            "chart %s: outcome %r of %s/%s has no transition (it will bubble up)",
                            self.chart.name,
                            outcome,
                            state.name,
                            sub.name,
                        )


def validate_chart(chart: ChartSpec, extensions: Extensions | None = None) -> ChartSpec:
    """Run every load-time check on ``chart``; returns it or raises a :class:`StatechartError`."""
    _Validator(chart, extensions or Extensions.default()).run()
    return chart
