"""The symbolic state of the current memory, for the monitor's checks (dissertation §6.7).

Before a step the monitor asks whether its preconditions still hold *on the current
memory*; after it, whether the operator's observable effects show in what perception put
into memory. Both questions are answered by the predicate providers of ``domains`` (the
same facts the planner starts from), so a check never disagrees with the next plan.
Unobservable effects (``mixed``, ``cleaned``) are written into working-memory relations,
where the relation providers read them back for the following steps and requests.
"""

from __future__ import annotations

import logging
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

from domains.cleanup import instantiate, simulate
from domains.errors import DomainError
from domains.generate import DomainInputs, build_model, inputs_from_memory
from domains.goal.ast import (
    Atom,
    Const,
    Formula,
    Truth,
    conjuncts,
    substitute,
    substitute_consts,
    to_text,
)
from domains.goal.parser import parse_effects
from domains.ground import holds
from domains.model import DomainModel
from domains.planning import PlanStep
from domains.providers import ProviderRegistry, default_registry
from domains.providers.base import Fact
from knowledge.longterm import OperatorSpec
from knowledge.working.association import colours_agree

if TYPE_CHECKING:
    from knowledge.memory import RobotMemory

__all__ = ["EffectLiteral", "MemoryState", "operator_effects"]

logger = logging.getLogger(__name__)


@dataclass(frozen=True)
class EffectLiteral:
    """One effect literal of an operator schema, with whether a sensor can see it."""

    atom: Atom
    positive: bool
    observable: bool


def operator_effects(spec: OperatorSpec) -> tuple[EffectLiteral, ...]:
    """The operator's effect literals (parameters as variables), each marked observable or not."""
    scope = {p.name.lstrip("?"): p.type for p in spec.parameters}
    out: list[EffectLiteral] = []
    for k, eff in enumerate(spec.effects):
        for e in parse_effects(
            eff.expression, parameters=scope, source=f"operator {spec.name} effect {k + 1}"
        ):
            if e.vars or e.condition != Truth(True):
                logger.debug("operator %s: quantified/conditional effect %s is not checked", spec.name, eff)
                continue
            out.append(EffectLiteral(e.atom, e.positive, eff.observable))
    return tuple(out)


def _literal_text(atom: Atom, positive: bool) -> str:
    text = to_text(atom)
    return text if positive else f"(not {text})"


class MemoryState:
    """:class:`~executive.monitor.protocols.SymbolicState` over a :class:`RobotMemory`.

    Args:
        memory: the robot memory the checks read (and unobservable effects are written to).
    """

    def __init__(self, memory: RobotMemory, registry: ProviderRegistry | None = None) -> None:
        self.memory = memory
        self.registry = registry if registry is not None else default_registry()
        self._specs: dict[str, OperatorSpec] = {op.name: op for op in memory.longterm.operators()}
        self._effects: dict[str, tuple[EffectLiteral, ...]] = {}
        self._model: DomainModel | None = None

    def _inputs(self) -> DomainInputs:
        return inputs_from_memory(self.memory, registry=self.registry)

    # -- state -----------------------------------------------------------------------------

    def refresh(self) -> None:
        self._model = build_model(self._inputs())

    @property
    def model(self) -> DomainModel:
        if self._model is None:
            self.refresh()
        assert self._model is not None
        return self._model

    def _pddl_args(self, step: PlanStep) -> tuple[str, ...] | None:
        names = self.model.names.entity_to_pddl
        if not all(a in names for a in step.args):
            return None
        return tuple(names[a] for a in step.args)

    def _to_memory_names(self, f: Formula) -> str:
        return to_text(substitute_consts(f, self.model.names.pddl_to_entity))

    def _spec(self, step: PlanStep) -> OperatorSpec:
        return self._specs[step.operator]

    def _binding(self, step: PlanStep) -> dict[str, str]:
        spec = self._spec(step)
        return {p.name.lstrip("?"): a for p, a in zip(spec.parameters, step.args, strict=True)}

    def effects_of(self, step: PlanStep) -> tuple[tuple[Atom, bool, bool], ...]:
        """``step``'s ground effect literals (memory names): (atom, positive, observable)."""
        if step.operator not in self._effects:
            self._effects[step.operator] = operator_effects(self._spec(step))
        binding = self._binding(step)
        out = []
        for eff in self._effects[step.operator]:
            atom = substitute(eff.atom, binding)
            assert isinstance(atom, Atom)
            out.append((atom, eff.positive, eff.observable))
        return tuple(out)

    # -- checks ----------------------------------------------------------------------------

    def unmet_preconditions(self, step: PlanStep) -> tuple[str, ...]:
        model = self.model
        args = self._pddl_args(step)
        if args is None:
            gone = [a for a in step.args if a not in model.names.entity_to_pddl]
            return tuple(f"{a} is no longer in memory" for a in gone)
        ga = instantiate(model, step.operator, args)
        if holds(ga.precondition, model, model.init):
            return ()
        failing = [c for c in conjuncts(ga.precondition) if not holds(c, model, model.init)]
        return tuple(self._to_memory_names(c) for c in failing) or (self._to_memory_names(ga.precondition),)

    def missing_effects(self, step: PlanStep) -> tuple[str, ...]:
        model = self.model
        names = model.names.entity_to_pddl
        missing: list[str] = []
        for atom, positive, observable in self.effects_of(step):
            if not observable:
                continue
            args = [t.name for t in atom.args if isinstance(t, Const)]
            if not all(a in names for a in args):
                if positive:
                    missing.append(_literal_text(atom, positive))
                continue
            fact: Fact = (atom.predicate, *(names[a] for a in args))
            if (fact in model.init) != positive:
                missing.append(_literal_text(atom, positive))
        return tuple(missing)

    def write_unobservable(self, step: PlanStep) -> tuple[str, ...]:
        working = self.memory.working
        written: list[str] = []
        for atom, positive, observable in self.effects_of(step):
            if observable:
                continue
            args = tuple(t.name for t in atom.args if isinstance(t, Const))
            working.tell(atom.predicate, args, positive, source=f"effect:{step.operator}", time=working.time)
            written.append(_literal_text(atom, positive))
        return tuple(written)

    def unmet_goal(self, goal: Formula) -> tuple[str, ...]:
        try:
            model = build_model(self._inputs(), goal)
        except DomainError as exc:
            return (str(exc),)
        self._model = model
        if holds(model.goal, model, model.init):
            return ()
        failing = [c for c in conjuncts(model.goal) if not holds(c, model, model.init)]
        return tuple(self._to_memory_names(c) for c in failing)

    def told(self, literal: Formula) -> bool:
        if not isinstance(literal, Atom) or not all(isinstance(a, Const) for a in literal.args):
            return False
        return self.memory.working.holds(literal.predicate, [a.name for a in literal.args]) is True

    def plan_reaches(self, steps: Sequence[PlanStep], goal: Formula) -> bool:
        try:
            model = build_model(self._inputs(), goal)
        except DomainError:
            return False
        names = model.names.entity_to_pddl
        if not all(a in names for s in steps for a in s.args):
            return False
        states = simulate(model, [(s.operator, tuple(names[a] for a in s.args)) for s in steps])
        return states is not None and holds(model.goal, model, states[-1])

    def robot_hands(self) -> tuple[str, ...]:
        snap = self.memory.working.snapshot()
        return tuple(h for a in snap.agents.values() if a.kind == "robot" for h in a.hands)

    def guesses(self) -> frozenset[str]:
        return frozenset(o.name for o in self.memory.working.objects() if o.hypothesis_source is not None)

    def knows(self, name: str) -> bool:
        return name in self.model.names.entity_to_pddl

    def superseded(self, name: str, used: Sequence[str]) -> str | None:
        """A seen instance that may be what the guess ``name`` stands for, else None.

        ``name`` is a location hypothesis, and perception has since confirmed an instance of
        its class that ``used`` (the goal's and the plan's names) does not mention: the oil
        guessed on the counter while the robot, opening the fridge for the corn, saw a
        cooking-oil bottle inside. Perception names nothing, so the sighting became an
        instance of its own (``cooking_oil_bottle_1``), not the guess; the replacement
        manager decides whether it supersedes the guess.
        """
        working = self.memory.working
        if not working.has_object(name):
            return None
        guess = working.object(name)
        if guess.hypothesis_source is None:
            return None
        onto = self.memory.prior.ontology
        taken = set(used)
        for o in working.objects():
            if (
                o.plannable
                and o.hypothesis_source is None
                and o.name not in taken
                and onto.has_class(o.class_name)
                and onto.is_a(o.class_name, guess.class_name)
                # a red cup seen is not the green cup guessed: where both have a colour, it agrees
                and colours_agree(o.colour, guess.colour)
            ):
                return o.name
        return None

    def stranded(self, names: Sequence[str]) -> tuple[str, ...]:
        """Of ``names``, the objects memory has on no placement and in no hand (fallen to the floor)."""
        working = self.memory.working
        nav = self.memory.prior.navigation
        out = []
        for name in dict.fromkeys(names):
            if not working.has_object(name):
                continue
            obj = working.object(name)
            if obj.attached_to is not None or obj.hypothesis_source is not None:
                continue
            x, y, z = (float(v) for v in obj.pose.position)
            if nav.placement_containing((x, y, z)) is None:
                out.append(name)
        return tuple(out)

    def literal_holds(self, literal: Formula) -> bool:
        """Whether a ground literal (memory names) holds now; False if it names an unknown entity."""
        try:
            model = build_model(self._inputs(), literal)
        except DomainError:
            return False
        return holds(model.goal, model, model.init)
