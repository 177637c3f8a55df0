"""Generate the planning domain and problem from the robot's memory (dissertation §6.5).

Types come from the ontology (see :mod:`domains.types`), constants from working-memory
instances (hypotheses included), the navigation graph and the scene's doors, operators
from the long-term memory's operator library, the initial state from the predicate
providers and the goal from the request. :func:`build_model` makes the typed model;
:func:`to_up` builds the unified-planning ``Problem`` from it directly (no text parsing).
"""

from __future__ import annotations

import functools
import logging
import re
from collections import OrderedDict
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import unified_planning.model as upm
from unified_planning.environment import Environment, get_environment
from unified_planning.model import Problem

from domains.errors import ArityError, DomainError
from domains.goal.ast import (
    And,
    AtLeast,
    Atom,
    Equals,
    Exists,
    Forall,
    Formula,
    Imply,
    Not,
    Or,
    Term,
    Truth,
    TypedVar,
    Var,
    atoms,
    lower_counts,
    walk,
)
from domains.goal.check import Vocabulary, check_goal
from domains.goal.parser import parse_effects, parse_formula
from domains.model import DomainModel, Entity, NameMap, Operator
from domains.providers.base import (
    Fact,
    PredicateSignature,
    ProviderConfig,
    ProviderContext,
    ProviderRegistry,
    SceneInfo,
)
from domains.providers.standard import content_class, default_registry
from domains.types import ROOT_TYPE, build_type_system, class_predicate_name

if TYPE_CHECKING:
    from knowledge.longterm import OperatorSpec
    from knowledge.memory import RobotMemory
    from knowledge.prior import PriorKnowledge
    from knowledge.working import WorkingMemorySnapshot

__all__ = [
    "HYPOTHESIS_COST_FLUENT",
    "LOCATION_TYPE",
    "DomainInputs",
    "GeneratedProblem",
    "build_model",
    "generate",
    "inputs_from_memory",
    "parse_operators",
    "to_up",
    "vocabulary_of",
]

logger = logging.getLogger(__name__)

HYPOTHESIS_COST_FLUENT = "cost"
#: the class every navigation node belongs to, whatever its own class
LOCATION_TYPE = "location"
_PDDL_RESERVED = {
    "object",
    "either",
    "number",
    "define",
    "domain",
    "problem",
    "and",
    "or",
    "not",
    "forall",
    "exists",
    "when",
    "imply",
    "total-cost",
}
_BAD_CHARS = re.compile(r"[^a-z0-9_\-]")


@dataclass(frozen=True)
class DomainInputs:
    """What generation reads: a snapshot, prior knowledge, the operators and the scene."""

    snapshot: WorkingMemorySnapshot
    prior: PriorKnowledge
    operators: tuple[OperatorSpec, ...]
    scene: SceneInfo = field(default_factory=SceneInfo)
    registry: ProviderRegistry = field(default_factory=default_registry)
    config: ProviderConfig = field(default_factory=ProviderConfig)


def inputs_from_memory(
    memory: RobotMemory, registry: ProviderRegistry | None = None, config: ProviderConfig | None = None
) -> DomainInputs:
    """Take a snapshot of ``memory`` and gather what generation needs."""
    world = memory.scenario.world
    scene = SceneInfo(
        doors={d.name: d.of for d in world.doors},
        behind={loc.name: loc.behind for loc in world.locations if loc.behind},
        hinges={d.name: d.hinge for d in world.doors},
    )
    return DomainInputs(
        snapshot=memory.working.snapshot(),
        prior=memory.prior,
        operators=tuple(memory.longterm.operators()),
        scene=scene,
        registry=registry or default_registry(),
        config=config or ProviderConfig(),
    )


def parse_operators(specs: Iterable[OperatorSpec]) -> tuple[Operator, ...]:
    """Parse the operators' PDDL-text preconditions and effects with the goal parser.

    Results are cached per operator spec (specs are frozen), as every replan parses them.
    """
    return tuple(_parse_operator(spec) for spec in specs)


@functools.lru_cache(maxsize=512)
def _parse_operator(spec: OperatorSpec) -> Operator:
    params = tuple(TypedVar(p.name.lstrip("?"), p.type) for p in spec.parameters)
    scope = {p.name: p.type for p in params}
    where = f"operator {spec.name}"
    pre = parse_formula(spec.precondition or "(and)", parameters=scope, source=f"{where} precondition")
    effects = []
    for k, eff in enumerate(spec.effects):
        effects.extend(parse_effects(eff.expression, parameters=scope, source=f"{where} effect {k + 1}"))
    return Operator(spec.name, params, pre, tuple(effects), float(spec.cost), spec.statechart)


def _sanitize(name: str, taken: set[str]) -> str:
    base = _BAD_CHARS.sub("_", name.lower())
    if not base or not base[0].isalpha():
        base = "e_" + base
    if base in _PDDL_RESERVED:
        base += "_entity"
    candidate, k = base, 2
    while candidate in taken:
        candidate, k = f"{base}_{k}", k + 1
    taken.add(candidate)
    return candidate


def _collect_entities(inputs: DomainInputs) -> list[tuple[str, str, str, float, bool, str]]:
    """(memory name, class, kind, existence, hypothesis, source) of every entity."""
    out: dict[str, tuple[str, str, str, float, bool, str]] = {}
    snap = inputs.snapshot
    for node in inputs.prior.navigation.nodes():
        out.setdefault(
            node.name, (node.name, node.location_class, "location", 1.0, False, "navigation graph")
        )
    for door in inputs.scene.doors:
        out.setdefault(door, (door, "door", "door", 1.0, False, "scene"))
    for agent in snap.agents.values():
        out.setdefault(agent.name, (agent.name, agent.kind, "agent", 1.0, False, "working memory agent"))
        for hand in agent.hands:
            out.setdefault(hand, (hand, "hand", "hand", 1.0, False, f"hand of {agent.name}"))
    limit = inputs.config.min_existence
    for obj in snap.objects.values():
        # a tentative instance (seen once: maybe a recognizer's ghost) and a lost one (not
        # where memory had it) are no objects to plan with; the lost one waits for a search
        if obj.existence < limit or not obj.plannable:
            continue
        hyp = obj.hypothesis_source is not None
        src = f"working-memory instance {obj.name}@t={snap.time:g}"
        out.setdefault(obj.name, (obj.name, obj.class_name, "object", float(obj.existence), hyp, src))
    return list(out.values())


def _used_types(
    operators: Sequence[Operator], signatures: Mapping[str, PredicateSignature], goal: Formula | None
) -> set[str]:
    used: set[str] = set()
    for sig in signatures.values():
        used.update(sig.types)
    for op in operators:
        used.update(p.type for p in op.params)
        for node in walk(op.precondition):
            if isinstance(node, Exists | Forall):
                used.update(v.type for v in node.vars)
        for eff in op.effects:
            used.update(v.type for v in eff.vars)
            for node in walk(eff.condition):
                if isinstance(node, Exists | Forall):
                    used.update(v.type for v in node.vars)
    if goal is not None:
        for node in walk(goal):
            if isinstance(node, Exists | Forall):
                used.update(v.type for v in node.vars)
            elif isinstance(node, AtLeast):
                used.add(node.var.type)
    return used


def vocabulary_of(model: DomainModel, inputs: DomainInputs) -> Vocabulary:
    """The vocabulary a goal is checked against, in memory names."""
    onto = inputs.prior.ontology
    names = model.names
    constants = {names.entity(k): v for k, v in model.types.classes.items()}
    leaf = {names.entity(k): v for k, v in model.types.leaf.items()}

    def is_a(name: str, ancestor: str) -> bool:
        if name in constants:
            return ancestor in constants[name]
        return onto.has_class(name) and onto.is_a(name, ancestor)

    return Vocabulary(
        predicates={n: s.types for n, s in model.predicates.items()},
        constants=constants,
        has_class=onto.has_class,
        is_a=is_a,
        class_names=onto.class_names,
        leaf=leaf,
    )


def _map_constants(formula: Formula, mapping: Mapping[str, str]) -> Formula:
    from domains.goal.ast import substitute_consts

    return substitute_consts(formula, mapping)


def build_model(
    inputs: DomainInputs, goal: Formula | str | None = None, *, source: str = "<goal>"
) -> DomainModel:
    """Build the typed planning model of the memory in ``inputs`` for ``goal``.

    Raises:
        GoalSyntaxError, UnknownPredicate, ArityError, UnknownConstant, UnknownType,
        TypeMismatch: the goal is malformed.
        NoInstance: the goal names a class with no instance in memory.
        MissingProvider: an operator uses a predicate no provider computes.
    """
    if isinstance(goal, str):
        goal = parse_formula(goal, source=source)
    operators = parse_operators(inputs.operators)
    registry = inputs.registry
    used_predicates: set[str] = set()
    for op in operators:
        for a in atoms(op.precondition):
            used_predicates.add(a.predicate)
            _check_operator_atom(a, registry, op.name)
        for eff in op.effects:
            for a in (eff.atom, *atoms(eff.condition)):
                used_predicates.add(a.predicate)
                _check_operator_atom(a, registry, op.name)
    signatures = {n: registry.get(n).signature for n in registry.names()}

    taken: set[str] = set()
    entity_rows = _collect_entities(inputs)
    to_pddl: dict[str, str] = {}
    entities: dict[str, Entity] = {}
    onto = inputs.prior.ontology
    extra: dict[str, list[str]] = {}
    for name, cls, kind, existence, hyp, src in entity_rows:
        pddl = _sanitize(name, taken)
        to_pddl[name] = pddl
        entities[pddl] = Entity(name, pddl, cls, kind, existence, hyp, src)
        content = content_class(cls, onto.has_class) if kind == "object" else None
        if content is not None:
            extra[pddl] = [content]
        elif kind == "location" and not (onto.has_class(cls) and onto.is_a(cls, LOCATION_TYPE)):
            # a landmark named after its furniture (the fridge, an electric_refrigerator) is
            # still a place the robot stands at: every navigation node is a location
            extra[pddl] = [LOCATION_TYPE]
    names = NameMap(to_pddl, {v: k for k, v in to_pddl.items()})

    used = _used_types(operators, signatures, goal)
    types = build_type_system({k: e.class_name for k, e in entities.items()}, used, onto, extra)

    goal_predicates = {a.predicate for a in atoms(goal)} if goal is not None else set()
    context = ProviderContext(inputs.snapshot, inputs.prior, inputs.config, inputs.scene, goal)
    wanted = [n for n in registry.names() if n in used_predicates or n in goal_predicates]
    raw = registry.compute(wanted, context)
    init: set[Fact] = set()
    for fact in raw:
        mapped = tuple(to_pddl.get(a) for a in fact[1:])
        if all(m is not None for m in mapped):
            init.add((fact[0], *(m for m in mapped if m is not None)))
    predicates = {n: signatures[n] for n in wanted}
    model = DomainModel(entities, types, predicates, operators, frozenset(init), Truth(True), names)
    if goal is not None:
        check_goal(goal, vocabulary_of(model, inputs))
        model = model.with_goal(_map_constants(goal, to_pddl))
    return model


def _check_operator_atom(atom: Atom, registry: ProviderRegistry, op: str) -> None:
    provider = registry.get(atom.predicate, where=f"operator {op}")
    if provider.signature.arity != len(atom.args):
        raise ArityError(atom.predicate, provider.signature.arity, len(atom.args))


# -- the UP problem ------------------------------------------------------------------------


@dataclass
class GeneratedProblem:
    """A UP problem with the model it came from and the maps between the two.

    Attributes:
        problem: the unified-planning problem.
        model: the typed model it was built from (PDDL names).
        actions: UP action name -> operator name.
        has_costs: whether the problem minimizes hypothesis-aware action costs.
    """

    problem: Problem
    model: DomainModel
    actions: dict[str, str]
    has_costs: bool = False

    @property
    def names(self) -> NameMap:
        return self.model.names

    @property
    def goal(self) -> Formula:
        return lower_counts(self.model.goal)


class _Builder:
    def __init__(self, model: DomainModel, env: Environment | None) -> None:
        self.model = model
        self.env = env or get_environment()
        self.tm = self.env.type_manager
        self.em = self.env.expression_manager
        self.ts = model.types
        self.problem = Problem("taskexec", environment=self.env)
        self.type_names: dict[str, str] = {}
        self.up_types: dict[str, Any] = {}
        self.fluents: dict[str, Any] = {}
        self.objects: dict[str, Any] = {}
        self.guards: dict[str, Any] = {}

    # names
    def _type_name(self, cls: str) -> str:
        if cls not in self.type_names:
            name = _BAD_CHARS.sub("_", cls.lower())
            clash = name in self.model.entities or name in self.model.predicates or name in _PDDL_RESERVED
            self.type_names[cls] = f"{name}_class" if clash else name
        return self.type_names[cls]

    def up_type(self, cls: str) -> Any:
        if cls == ROOT_TYPE:
            return self.root()
        if cls not in self.up_types:
            parent = self.ts.parent.get(cls, ROOT_TYPE)
            if parent in (None, ROOT_TYPE):
                father = None if cls == self._single_top() else self.root()
            else:
                father = self.up_type(parent)
            self.up_types[cls] = self.tm.UserType(self._type_name(cls), father)
        return self.up_types[cls]

    def _single_top(self) -> str | None:
        if not hasattr(self, "_top"):
            tops = [t for t, p in self.ts.parent.items() if p == ROOT_TYPE and t != ROOT_TYPE]
            self._top = tops[0] if len(tops) == 1 else None
        return self._top

    def root(self) -> Any:
        """UP has no supertype of all user types: use the tree's single top type, or add one."""
        if ROOT_TYPE not in self.up_types:
            top = self._single_top()
            if top is not None:
                self.up_types[ROOT_TYPE] = self.up_type(top)
            else:
                self.up_types[ROOT_TYPE] = self.tm.UserType("taskexec_root")
        return self.up_types[ROOT_TYPE]

    def param_type(self, cls: str) -> Any:
        """UP type of a parameter or variable declared ``cls`` (its tree type)."""
        t = self.ts.declared_type(cls)
        return self.up_type(t) if t != ROOT_TYPE else self.root()

    def build(self, with_costs: bool) -> GeneratedProblem:
        model = self.model
        # fluents: parameter types are the lowest tree types covering every use
        position_types = self._position_types()
        for name in model.predicates:
            params = OrderedDict((f"p{i}", self._tree_up(t)) for i, t in enumerate(position_types[name]))
            f = upm.Fluent(name, self.tm.BoolType(), params, self.env)
            self.fluents[name] = f
            self.problem.add_fluent(f, default_initial_value=False)
        for cls in sorted(self.ts.guarded):
            cover = self.ts.guarded[cls]
            f = upm.Fluent(
                class_predicate_name(cls), self.tm.BoolType(), OrderedDict(x=self._tree_up(cover)), self.env
            )
            self.guards[cls] = f
            self.problem.add_fluent(f, default_initial_value=False)
        for pddl, leaf in sorted(self.ts.leaf.items()):
            obj = upm.Object(pddl, self._tree_up(leaf), self.env)
            self.objects[pddl] = obj
            self.problem.add_object(obj)
        for fact in sorted(model.init):
            self.problem.set_initial_value(self.fluents[fact[0]](*(self.objects[a] for a in fact[1:])), True)
        for cls, f in self.guards.items():
            for c in self.ts.members(cls):
                self.problem.set_initial_value(f(self.objects[c]), True)
        hyps = model.hypotheses()
        with_costs = with_costs and bool(hyps)
        actions: dict[str, str] = {}
        costs: dict[Any, Any] = {}
        for op in model.operators:
            name = (
                op.name
                if op.name not in model.predicates and op.name not in self.ts.leaf
                else f"{op.name}_op"
            )
            params = OrderedDict((p.name, self.param_type(p.type)) for p in op.params)
            action = upm.InstantaneousAction(name, params, self.env)
            scope = {p.name: action.parameter(p.name) for p in op.params}
            pre = [self.expr(op.precondition, scope)]
            pre += [self.guards[p.type](scope[p.name]) for p in op.params if p.type in self.guards]
            for c in pre:
                if not (c.is_bool_constant() and c.bool_constant_value()):
                    action.add_precondition(c)
            for eff in op.effects:
                inner = dict(scope)
                vs = []
                for v in eff.vars:
                    var = upm.Variable(v.name, self.param_type(v.type), self.env)
                    inner[v.name] = var
                    vs.append(var)
                cond = self.expr(eff.condition, inner)
                extra = [self.guards[v.type](inner[v.name]) for v in eff.vars if v.type in self.guards]
                if extra:
                    cond = self.em.And(cond, *extra)
                target = self.fluents[eff.atom.predicate](*(self.term(t, inner) for t in eff.atom.args))
                action.add_effect(target, self.em.TRUE() if eff.positive else self.em.FALSE(), cond, vs)
            self.problem.add_action(action)
            actions[name] = op.name
            if with_costs:
                costs[action] = self._action_cost(op, action, scope, hyps)
        goal = lower_counts(model.goal)
        self.problem.add_goal(self.expr(goal, {}))
        if with_costs:
            self.problem.add_quality_metric(upm.metrics.MinimizeActionCosts(costs, environment=self.env))
        return GeneratedProblem(self.problem, model, actions, with_costs)

    def _action_cost(
        self, op: Operator, action: Any, scope: Mapping[str, Any], hyps: Mapping[str, float]
    ) -> Any:
        """Cost of ``op``: base cost, plus the penalty of the hypothesis it acts on.

        Fast Downward accepts one number or one function term per action cost, so an
        operator that may act on a hypothesis gets its own unary cost function over its
        first such parameter, ``<op>Cost(?o)`` = base + penalty(?o) (base by default).
        """
        from domains.costs import hypothesis_penalty

        base = max(1, round(op.cost * 10))
        param = next((p for p in op.params if self._may_be_hypothesis(p.type, hyps)), None)
        if param is None:
            return self.em.Int(base)
        fluent = upm.Fluent(
            f"{HYPOTHESIS_COST_FLUENT}_{action.name}",
            self.tm.IntType(0, None),
            OrderedDict(x=self.param_type(param.type)),
            self.env,
        )
        self.problem.add_fluent(fluent, default_initial_value=base)
        for c, existence in sorted(hyps.items()):
            if param.type == ROOT_TYPE or param.type in self.ts.classes.get(c, frozenset()):
                self.problem.set_initial_value(
                    fluent(self.objects[c]), self.em.Int(base + hypothesis_penalty(existence))
                )
        return fluent(scope[param.name])

    def _may_be_hypothesis(self, cls: str, hyps: Mapping[str, float]) -> bool:
        return any(cls == ROOT_TYPE or cls in self.ts.classes.get(h, frozenset()) for h in hyps)

    def _tree_up(self, t: str) -> Any:
        return self.up_type(t) if t != ROOT_TYPE else self.root()

    def _position_types(self) -> dict[str, list[str]]:
        ts = self.ts
        out: dict[str, list[str]] = {
            n: [ts.declared_type(t) for t in s.types] for n, s in self.model.predicates.items()
        }

        def visit(formula: Formula, scope: Mapping[str, str]) -> None:
            stack: list[tuple[Formula, Mapping[str, str]]] = [(formula, scope)]
            while stack:
                node, sc = stack.pop()
                if isinstance(node, Atom):
                    slots = out[node.predicate]
                    for i, t in enumerate(node.args):
                        if isinstance(t, Var):
                            tt = ts.declared_type(sc.get(t.name, ROOT_TYPE))
                        else:
                            tt = ts.leaf.get(t.name, ROOT_TYPE)
                        if not ts.is_subtype(tt, slots[i]):
                            slots[i] = ts.lca(slots[i], tt)
                elif isinstance(node, Not):
                    stack.append((node.arg, sc))
                elif isinstance(node, And | Or):
                    stack.extend((a, sc) for a in node.args)
                elif isinstance(node, Imply):
                    stack.extend(((node.left, sc), (node.right, sc)))
                elif isinstance(node, Exists | Forall):
                    stack.append((node.body, {**sc, **{v.name: v.type for v in node.vars}}))
                elif isinstance(node, AtLeast):
                    stack.append((node.body, {**sc, node.var.name: node.var.type}))

        for op in self.model.operators:
            scope = {p.name: p.type for p in op.params}
            visit(op.precondition, scope)
            for eff in op.effects:
                inner = {**scope, **{v.name: v.type for v in eff.vars}}
                visit(eff.atom, inner)
                visit(eff.condition, inner)
        visit(self.model.goal, {})
        for fact in self.model.init:
            slots = out[fact[0]]
            for i, a in enumerate(fact[1:]):
                tt = ts.leaf.get(a, ROOT_TYPE)
                if not ts.is_subtype(tt, slots[i]):
                    slots[i] = ts.lca(slots[i], tt)
        return out

    def term(self, t: Term, scope: Mapping[str, Any]) -> Any:
        if isinstance(t, Var):
            return scope[t.name]
        return self.objects[t.name]

    def expr(self, f: Formula, scope: Mapping[str, Any]) -> Any:
        em = self.em
        if isinstance(f, Truth):
            return em.TRUE() if f.value else em.FALSE()
        if isinstance(f, Atom):
            return self.fluents[f.predicate](*(self.term(t, scope) for t in f.args))
        if isinstance(f, Equals):
            return em.Equals(self.term(f.left, scope), self.term(f.right, scope))
        if isinstance(f, Not):
            return em.Not(self.expr(f.arg, scope))
        if isinstance(f, And):
            return em.And(*(self.expr(a, scope) for a in f.args)) if f.args else em.TRUE()
        if isinstance(f, Or):
            return em.Or(*(self.expr(a, scope) for a in f.args)) if f.args else em.FALSE()
        if isinstance(f, Imply):
            return em.Implies(self.expr(f.left, scope), self.expr(f.right, scope))
        if isinstance(f, Exists | Forall):
            inner = dict(scope)
            vs = []
            for v in f.vars:
                var = upm.Variable(v.name, self.param_type(v.type), self.env)
                inner[v.name] = var
                vs.append(var)
            body = self.expr(f.body, inner)
            guards = [self.guards[v.type](inner[v.name]) for v in f.vars if v.type in self.guards]
            if isinstance(f, Exists):
                return em.Exists(em.And(*guards, body) if guards else body, *vs)
            return em.Forall(em.Implies(em.And(*guards), body) if guards else body, *vs)
        if isinstance(f, AtLeast):
            return self.expr(lower_counts(f), scope)
        raise DomainError(f"cannot translate {f!r}")


def to_up(
    model: DomainModel, *, costs: bool = False, environment: Environment | None = None
) -> GeneratedProblem:
    """Build the unified-planning problem of ``model`` directly (no PDDL text in between).

    Args:
        model: the typed model.
        costs: minimize hypothesis-aware action costs (see :mod:`domains.costs`).
        environment: the UP environment (default: UP's global one; UP's plan validator and
            grounder create actions in the global environment, so other ones break them).
    """
    return _Builder(model, environment).build(costs)


def generate(memory: RobotMemory, goal: Formula | str, *, costs: bool = False) -> GeneratedProblem:
    """Memory + goal -> UP problem over the whole memory (no pruning)."""
    model = build_model(inputs_from_memory(memory), goal)
    return to_up(model, costs=costs)
