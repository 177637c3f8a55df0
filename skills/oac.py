"""The OAC executor: runs one ground planning operator through its statechart.

An Object-Action Complex links a planning operator (its prediction), a statechart (its
execution) and a success measure (dissertation §6.6, Figures 7.19-7.20). The executor
chart ``OACExecutor`` (``skills/charts/robot/oac_executor.yaml``) has three steps:

1. ``Prepare`` looks the operator up in the long-term memory's operator library, binds
   the step's arguments (memory entities) to its parameters, maps them onto the inputs
   of the operator's chart (the operator's ``inputs``, from its data file, see
   :meth:`~knowledge.longterm.OperatorSpec.chart_inputs`), and records the state before
   and the state its effects predict;
2. ``Action`` is a *dynamic remote state*: on entry it morphs into the root state of the
   operator's chart (``GraspObject``, ``Pour``, ...) and spreads those inputs into it
   (its ``spread_input``), so the executor chart names no input of any operator's chart;
3. ``Report`` perceives the effects, writes unobservable effects into working memory on
   success, updates the operator's trial and success counts and stores the experiment.

The executor's outcome is the skill's: ``Success``, ``Failure`` or ``ObjectNotFound``.
"""

from __future__ import annotations

import logging
from collections.abc import Iterable, Mapping, Sequence

from knowledge.longterm import Experiment, OperatorSpec
from knowledge.longterm.pddl_text import check_literal
from skills.errors import OperatorArgumentError, OperatorChartError, UnknownOperator
from skills.interface import RobotInterface
from skills.literal_observers import atoms_of, ground, observe_literals
from skills.runner import failure_reason
from skills.statechart.behaviour import StateContext
from skills.statechart.model import ChartSpec
from skills.states.base import RobotAction

__all__ = [
    "OAC_BEHAVIOURS",
    "OUTCOMES",
    "OACPrepare",
    "OACReport",
    "bind_arguments",
    "check_operator_chart",
    "find_operator",
    "operator_spec",
    "skill_inputs_for",
]

logger = logging.getLogger(__name__)

#: the executor's outcomes and how experiments name them
OUTCOMES: dict[str, str] = {"Success": "success", "Failure": "failure", "ObjectNotFound": "object_not_found"}


def operator_spec(robot: RobotInterface, name: str) -> OperatorSpec:
    """The operator ``name`` from the long-term memory's operator library."""
    return find_operator(robot.memory.longterm.operators(), name)


def find_operator(library: Iterable[OperatorSpec], name: str) -> OperatorSpec:
    """The operator ``name`` of ``library``; :class:`UnknownOperator` naming the others."""
    specs = {op.name: op for op in library}
    if name not in specs:
        raise UnknownOperator(name, specs)
    return specs[name]


def bind_arguments(spec: OperatorSpec, arguments: Sequence[str]) -> dict[str, str]:
    """Parameter -> constant, checking the count."""
    params = [p.name for p in spec.parameters]
    if len(arguments) != len(params):
        sig = " ".join(f"{p.name} - {p.type}" for p in spec.parameters)
        raise OperatorArgumentError(
            f"operator {spec.name!r} takes {len(params)} arguments ({sig}), "
            f"got {len(arguments)}: {list(arguments)}"
        )
    return dict(zip(params, (str(a) for a in arguments), strict=True))


def skill_inputs_for(spec: OperatorSpec, binding: Mapping[str, str]) -> dict[str, str]:
    """The operator chart's inputs from a binding, through the operator's ``inputs`` mapping."""
    return spec.chart_inputs(binding)


def check_operator_chart(spec: OperatorSpec, chart: ChartSpec) -> None:
    """Check that ``chart`` (the executor chart) can run ``spec``: its statechart is one of the
    chart's templates, every input the operator maps is an input of that statechart, and
    every input the statechart requires is mapped.

    Raises:
        OperatorChartError: naming the operator, the field and what would be valid.
    """
    where = f"operator {spec.name!r}"
    if spec.statechart not in chart.states:
        raise OperatorChartError(
            f"{where}: statechart {spec.statechart!r} is not a state of chart {chart.name!r} "
            f"(add its file to the chart's include); states: {', '.join(sorted(chart.states))}"
        )
    state = chart.state(spec.statechart)
    declared = state.input_map
    for param, key in spec.inputs:
        if key not in declared:
            raise OperatorChartError(
                f"{where}: inputs maps {param} onto {key!r}, which {spec.statechart} does not "
                f"declare; its inputs: {', '.join(declared) or 'none'}"
            )
    mapped = {key for _, key in spec.inputs}
    missing = [p.key for p in state.inputs if p.required and p.key not in mapped]
    if missing:
        raise OperatorChartError(
            f"{where}: inputs maps no parameter onto {', '.join(repr(k) for k in missing)}, "
            f"required by {spec.statechart}; parameters: {', '.join(p.name for p in spec.parameters)}"
        )


class OACPrepare(RobotAction):
    """Inputs: ``operator``, ``arguments``. Outputs: ``statechart``, ``skill_inputs`` (the
    chart's inputs, by the operator's ``inputs`` mapping), ``state_before``, ``predicted``.
    Events: ``Prepared``, ``Invalid`` (output ``reason``)."""

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        try:
            spec = operator_spec(robot, str(ctx.input["operator"]))
            binding = bind_arguments(spec, [str(a) for a in ctx.input["arguments"]])
            inputs = skill_inputs_for(spec, binding)
        except (UnknownOperator, OperatorArgumentError) as exc:
            ctx.set_output("reason", str(exc))
            return "Invalid"
        effects = [ground(e.expression, binding) for e in spec.effects]
        atoms = atoms_of(ground(spec.precondition, binding))
        for e in effects:
            for atom in atoms_of(e):
                if atom not in atoms:
                    atoms.append(atom)
        ctx.set_output("statechart", spec.statechart)
        ctx.set_output("skill_inputs", inputs)
        ctx.set_output("state_before", list(observe_literals(robot, atoms)))
        ctx.set_output("predicted", effects)
        return "Prepared"


class OACReport(RobotAction):
    """Inputs: ``operator``, ``arguments``, ``outcome``, ``state_before``, ``predicted`` and,
    when the operator's chart could not run, ``error`` (the engine's failure message).

    Perceives the predicted literals, writes unobservable effects into working memory
    after a success, updates trial/success counts and records the experiment. Emits the
    outcome (``Success``, ``Failure``, ``ObjectNotFound``); outputs ``perceived`` and, for
    an outcome other than success, ``reason``: which state of the operator's chart failed
    and why (:func:`failure_reason` of the run's notes).
    """

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        outcome = str(ctx.input["outcome"])
        spec = operator_spec(robot, str(ctx.input["operator"]))
        arguments = [str(a) for a in ctx.input["arguments"]]
        binding = bind_arguments(spec, arguments)
        if outcome == "Success":
            for effect in spec.effects:
                if effect.observable:
                    continue
                positive, predicate, terms = check_literal(
                    ground(effect.expression, binding), parameters=None
                )
                robot.memory.working.tell(
                    predicate,
                    tuple(terms),
                    positive,
                    source=f"operator {spec.name}",
                    time=robot.memory_time(),
                )
        atoms = []
        for lit in ctx.input["predicted"]:
            for atom in atoms_of(str(lit)):
                if atom not in atoms:
                    atoms.append(atom)
        perceived = observe_literals(robot, atoms)
        ctx.set_output("perceived", list(perceived))
        if outcome != "Success":
            why = failure_reason(ctx.notes) or str(ctx.input.get("error") or f"the chart ended in {outcome}")
            ctx.set_output("reason", f"{spec.statechart}: {why}")
        robot.memory.longterm.record_execution(
            Experiment(
                operator=spec.name,
                arguments=tuple(arguments),
                state_before=tuple(str(s) for s in ctx.input["state_before"]),
                predicted=tuple(str(s) for s in ctx.input["predicted"]),
                perceived=perceived,
                outcome=OUTCOMES.get(outcome, "failure"),
                time=robot.memory_time(),
            )
        )
        return outcome if outcome in OUTCOMES else "Failure"


OAC_BEHAVIOURS = {"OACPrepare": OACPrepare, "OACReport": OACReport}
