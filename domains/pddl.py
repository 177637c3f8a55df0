"""Write the generated problem as ``domain.pddl`` and ``problem.pddl``.

UP's ``PDDLWriter`` walks ``problem.initial_values``, which materialises every possible
ground atom (0.24-1.0 s at 300 objects, MEASURED.md), so this module writes the text
itself, generated from the UP ``Problem`` (types, fluents, actions, explicit initial
values, goals, metric) by walking its expression trees, never by pasting strings from
memory. The ``:requirements`` are the features the walk met. The tests read the files
back with UP's ``PDDLReader`` and parse them with Fast Downward's translator and the
``pddl`` package.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from unified_planning.model import Problem
from unified_planning.model.metrics import MinimizeActionCosts

from domains.errors import DomainError
from domains.generate import GeneratedProblem

__all__ = ["DOMAIN_FILE", "PROBLEM_FILE", "PddlText", "dump", "problem_to_pddl"]

logger = logging.getLogger(__name__)

DOMAIN_FILE = "domain.pddl"
PROBLEM_FILE = "problem.pddl"


@dataclass
class _Features:
    names: set[str] = field(default_factory=set)

    def requirements(self) -> str:
        order = [
            ":strips",
            ":typing",
            ":negative-preconditions",
            ":disjunctive-preconditions",
            ":equality",
            ":existential-preconditions",
            ":universal-preconditions",
            ":conditional-effects",
            ":action-costs",
        ]
        have = {":strips", ":typing"} | self.names
        return " ".join(r for r in order if r in have)


@dataclass(frozen=True)
class PddlText:
    """The two files' text."""

    domain: str
    problem: str


def _type_name(t: Any) -> str:
    return str(t.name) if t is not None and t.is_user_type() else "object"


class _Writer:
    def __init__(
        self, problem: Problem, domain_name: str, problem_name: str, ground_goal: bool = False
    ) -> None:
        self.problem = problem
        self.ground_goal = ground_goal
        self.domain_name = domain_name
        self.problem_name = problem_name
        self.features = _Features()
        self.extra_types: dict[str, Any] = {}

    # expressions -------------------------------------------------------------------------
    def expr(self, e: Any, negated: bool = False) -> str:
        if e.is_bool_constant():
            return "(and)" if e.bool_constant_value() else "(or)"
        if e.is_fluent_exp():
            return "(" + " ".join([e.fluent().name, *(self.term(a) for a in e.args)]) + ")"
        if e.is_not():
            self.features.names.add(":negative-preconditions")
            return f"(not {self.expr(e.arg(0), True)})"
        if e.is_and():
            return "(and " + " ".join(self.expr(a) for a in e.args) + ")"
        if e.is_or():
            self.features.names.add(":disjunctive-preconditions")
            return "(or " + " ".join(self.expr(a) for a in e.args) + ")"
        if e.is_implies():
            self.features.names.add(":disjunctive-preconditions")
            return f"(imply {self.expr(e.arg(0))} {self.expr(e.arg(1))})"
        if e.is_equals():
            self.features.names.add(":equality")
            return f"(= {self.term(e.arg(0))} {self.term(e.arg(1))})"
        if e.is_exists() or e.is_forall():
            word = "exists" if e.is_exists() else "forall"
            self.features.names.add(
                ":existential-preconditions" if e.is_exists() else ":universal-preconditions"
            )
            for v in e.variables():
                self.note_type(v.type)
            vs = " ".join(f"?{v.name} - {_type_name(v.type)}" for v in e.variables())
            return f"({word} ({vs}) {self.expr(e.arg(0))})"
        raise DomainError(f"cannot write {e} as PDDL")

    def expand(self, e: Any) -> Any:
        """``e`` with every quantifier expanded over the problem's objects (same meaning)."""
        em = self.problem.environment.expression_manager
        if e.is_exists() or e.is_forall():
            import itertools

            vs = e.variables()
            domains = [[o for o in self.problem.all_objects if v.type.is_compatible(o.type)] for v in vs]
            parts = [
                self.expand(
                    e.arg(0).substitute(
                        {em.VariableExp(v): em.ObjectExp(o) for v, o in zip(vs, objs, strict=True)}
                    )
                )
                for objs in itertools.product(*domains)
            ]
            return em.Or(*parts) if e.is_exists() else em.And(*parts)
        if e.args and not e.is_fluent_exp():
            return e.environment.expression_manager.create_node(
                e.node_type, tuple(self.expand(a) for a in e.args)
            )
        return e

    def term(self, e: Any) -> str:
        if e.is_parameter_exp():
            return f"?{e.parameter().name}"
        if e.is_variable_exp():
            return f"?{e.variable().name}"
        if e.is_object_exp():
            return str(e.object().name)
        raise DomainError(f"cannot write term {e} as PDDL")

    def num(self, e: Any) -> str:
        if e.is_int_constant() or e.is_real_constant():
            return str(e.constant_value())
        if e.is_plus():
            return "(+ " + " ".join(self.num(a) for a in e.args) + ")"
        if e.is_fluent_exp():
            return "(" + " ".join([e.fluent().name, *(self.term(a) for a in e.args)]) + ")"
        raise DomainError(f"cannot write cost {e} as PDDL")

    def note_type(self, t: Any) -> None:
        """Remember a type met in an expression (UP lists only types of objects and signatures)."""
        while t is not None and t.is_user_type() and t.name not in self.extra_types:
            self.extra_types[t.name] = t
            t = t.father

    # sections ----------------------------------------------------------------------------
    def types(self) -> list[str]:
        by_father: dict[str, list[str]] = {}
        known = {t.name: t for t in self.problem.user_types}
        for name, t in self.extra_types.items():
            known.setdefault(name, t)
        for t in known.values():
            father = t.father
            by_father.setdefault(_type_name(father) if father is not None else "object", []).append(t.name)
        lines = []
        for father, children in by_father.items():
            lines.append(f"    {' '.join(children)} - {father}")
        return lines

    def domain(self) -> str:
        p = self.problem
        metric = next((m for m in p.quality_metrics if isinstance(m, MinimizeActionCosts)), None)
        preds: list[str] = []
        functions: list[str] = []
        for f in p.fluents:
            params = " ".join(f"?{s.name} - {_type_name(s.type)}" for s in f.signature)
            text = f"({f.name}{' ' + params if params else ''})"
            (preds if f.type.is_bool_type() else functions).append(text)
        actions = [self.action(a, metric) for a in p.actions]
        if metric is not None:
            self.features.names.add(":action-costs")
            functions.append("(total-cost) - number")
        out = [
            f"(define (domain {self.domain_name})",
            f"  (:requirements {self.features.requirements()})",
            "  (:types",
            *self.types(),
            "  )",
            "  (:predicates",
            *(f"    {x}" for x in preds),
            "  )",
        ]
        if functions:
            out += ["  (:functions", *(f"    {x}" for x in functions), "  )"]
        out += [*actions, ")"]
        return "\n".join(out) + "\n"

    def action(self, a: Any, metric: MinimizeActionCosts | None) -> str:
        params = " ".join(f"?{x.name} - {_type_name(x.type)}" for x in a.parameters)
        pre = [self.expr(c) for c in a.preconditions]
        effects = []
        for e in a.effects:
            lit = self.expr(e.fluent) if e.value.bool_constant_value() else f"(not {self.expr(e.fluent)})"
            if e.is_conditional():
                self.features.names.add(":conditional-effects")
                lit = f"(when {self.expr(e.condition)} {lit})"
            if e.is_forall():
                self.features.names.add(":conditional-effects")
                for v in e.forall:
                    self.note_type(v.type)
                vs = " ".join(f"?{v.name} - {_type_name(v.type)}" for v in e.forall)
                lit = f"(forall ({vs}) {lit})"
            effects.append(lit)
        if metric is not None:
            cost = metric.get_action_cost(a)
            if cost is not None:
                effects.append(f"(increase (total-cost) {self.num(cost)})")
        pre_text = pre[0] if len(pre) == 1 else "(and " + " ".join(pre) + ")"
        return (
            f"  (:action {a.name}\n    :parameters ({params})\n    :precondition {pre_text}\n"
            f"    :effect (and {' '.join(effects)}))"
        )

    def problem_text(self) -> str:
        p = self.problem
        by_type: dict[str, list[str]] = {}
        for o in p.all_objects:
            by_type.setdefault(_type_name(o.type), []).append(o.name)
        init = []
        numeric = set()
        for fl, value in p.explicit_initial_values.items():
            if value.is_bool_constant():
                if value.bool_constant_value():
                    init.append(self.expr(fl))
            else:
                numeric.add(fl)
                init.append(f"(= {self.expr(fl)} {self.num(value)})")
        for f in p.fluents:  # numeric functions need a value for every argument (defaults)
            if f.type.is_bool_type() or f.arity != 1:
                continue
            default = p.fluents_defaults.get(f)
            if default is None:
                continue
            for obj in p.objects(f.signature[0].type):
                atom = f(obj)
                if atom not in numeric:
                    init.append(f"(= ({f.name} {obj.name}) {self.num(default)})")
        metric = next((m for m in p.quality_metrics if isinstance(m, MinimizeActionCosts)), None)
        if metric is not None:
            init.append("(= (total-cost) 0)")
        goal_features = _Features()
        saved, self.features = self.features, goal_features
        goals = [self.expr(self.expand(g) if self.ground_goal else g) for g in p.goals]
        self.features = saved
        self.features.names |= goal_features.names
        goal = goals[0] if len(goals) == 1 else "(and " + " ".join(goals) + ")"
        out = [
            f"(define (problem {self.problem_name})",
            f"  (:domain {self.domain_name})",
            f"  (:requirements {goal_features.requirements()})",
            "  (:objects",
            *(f"    {' '.join(sorted(names))} - {t}" for t, names in sorted(by_type.items())),
            "  )",
            "  (:init",
            *(f"    {x}" for x in init),
            "  )",
            f"  (:goal {goal})",
        ]
        if metric is not None:
            out.append("  (:metric minimize (total-cost))")
        return "\n".join(out) + "\n)\n"


def problem_to_pddl(
    problem: Problem | GeneratedProblem,
    domain_name: str = "taskexec-kitchen",
    problem_name: str = "taskexec-request",
    *,
    ground_goal: bool = False,
) -> PddlText:
    """The PDDL text of a UP problem built by :func:`domains.generate.to_up`.

    Args:
        ground_goal: expand the goal's quantifiers over the objects (an equivalent goal for
            tools whose problem parser reads no quantified goals, such as ``pddl`` 0.5).
    """
    up_problem = problem.problem if isinstance(problem, GeneratedProblem) else problem
    writer = _Writer(up_problem, domain_name, problem_name, ground_goal)
    problem_text = writer.problem_text()
    domain_text = writer.domain()  # after the problem: the goal's features count too
    return PddlText(domain_text, problem_text)


def dump(
    problem: Problem | GeneratedProblem, out_dir: Path, *, ground_goal: bool = False
) -> tuple[Path, Path]:
    """Write ``out_dir/domain.pddl`` and ``out_dir/problem.pddl``; returns their paths."""
    text = problem_to_pddl(problem, ground_goal=ground_goal)
    try:
        out_dir.mkdir(parents=True, exist_ok=True)
        d, p = out_dir / DOMAIN_FILE, out_dir / PROBLEM_FILE
        d.write_text(text.domain, encoding="utf-8")
        p.write_text(text.problem, encoding="utf-8")
    except OSError as exc:
        raise DomainError(f"cannot write the PDDL files to {out_dir}: {exc}") from exc
    return d, p
