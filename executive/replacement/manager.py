"""The symbol replacement manager: make every object and place of a goal plannable.

Called for every request and again when execution reports an object not found
(dissertation §6.3.1). For each constant and each quantified type of the goal it asks:
is it an entity in memory? If not, is it a class with an instance? If not, can the robot
handle objects of that class? Then location strategies put a hypothesis instance where
one probably is; otherwise (or when no place is left) object strategies propose a class
with enough instances that affords the same, which the person must confirm. The goal is
rewritten (replace first, plan after) and comes back with the replacements, hypotheses,
questions asked and a map from the planner's symbols back to the person's words.

Strategies of a kind are asked in order of their trust-adjusted confidence; a strategy's
proposals are ranked by their confidence weighted by the trust in that (class, place),
and the first usable one is taken. When nothing fits, :class:`ReplacementFailed` lists
every strategy with what it answered.

One idea: resolving each symbol of a goal through the strategies, in their order.
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any, Protocol

from domains.goal.ast import (
    Formula,
    to_text,
)
from domains.goal.parser import parse_formula
from executive.replacement.classes import OntologyView, candidate_classes, instances_of, package_content
from executive.replacement.context import ReplacementContext, SymbolQuery
from executive.replacement.errors import (
    ReplacementFailed,
    StrategyOutcome,
    TooManyUnseen,
    UnknownHypothesis,
    UnknownSymbol,
)
from executive.replacement.hypotheses import Hypothesis, HypothesisBook
from executive.replacement.places import NavigationView, place_at, places_for_class
from executive.replacement.proposals import Proposal, StrategyResult
from executive.replacement.registry import StrategyRegistry, default_registry
from executive.replacement.responder import Answer, Question, Responder
from executive.replacement.rewrite import (
    Recorder,
    Replacement,
    Rewrite,
    SymbolMap,
    goal_symbols,
    rename_symbols,
)
from executive.replacement.trust import TrustTable
from knowledge.prior.naming import spoken
from knowledge.working import ObjectInstance, WorkingMemory

__all__ = [
    "MemoryView",
    "SymbolReplacementManager",
]

logger = logging.getLogger(__name__)


#: Quantifier types that are not ontology classes and need no instances.
#: The most unseen instances of one class a goal's count makes the robot guess at: each is a
#: hypothesis the plan visits, and the planner's work grows with their number.
MAX_UNSEEN = 5

_PLAIN_TYPES = frozenset({"object", "location", "hand", "robot", "human", "agent", "door"})
#: Classes whose members are no objects to fetch (places, agents, hands, doors).
_NON_OBJECT_ROOTS = ("location", "agent", "hand", "door")


class MemoryView(Protocol):
    """What the manager needs of ``knowledge.memory.RobotMemory``."""

    @property
    def prior(self) -> Any: ...  # .ontology, .navigation, .object_models

    @property
    def working(self) -> WorkingMemory: ...

    @property
    def longterm(self) -> Any: ...

    @property
    def home(self) -> Path: ...


class SymbolReplacementManager:
    """Resolves, hypothesises and replaces goal symbols; learns which proposals to trust.

    Args:
        registry: the strategies (default: :func:`default_registry`).
        trust: the trust table; default: ``<memory home>/replacement_trust.json``, opened
            on first use.
        handleable: whether the robot can fetch objects of a class (default: it has an
            object model for it, or without object models: it is ``graspable``).
        hypotheses: the hypothesis book (one per manager).
    """

    def __init__(
        self,
        registry: StrategyRegistry | None = None,
        *,
        trust: TrustTable | None = None,
        handleable: Callable[[str], bool] | None = None,
        hypotheses: HypothesisBook | None = None,
    ) -> None:
        self.registry = registry if registry is not None else default_registry()
        self._trust = trust
        self._handleable = handleable
        self.hypotheses = hypotheses if hypotheses is not None else HypothesisBook()
        self._declined: dict[str, set[str]] = {}
        self._accepted: dict[str, Replacement] = {}
        self._lost: dict[str, str] = {}
        self._classes: dict[str, tuple[str, ...]] = {}
        self._verbs: dict[str, tuple[str, ...]] = {}

    # -- public API -----------------------------------------------------------------------

    def trust(self, memory: MemoryView | None = None) -> TrustTable:
        """The trust table (opened in ``memory.home`` on first use)."""
        if self._trust is None:
            self._trust = TrustTable.in_home(memory.home) if memory is not None else TrustTable()
        return self._trust

    def rewrite(
        self,
        goal: Formula | str,
        memory: MemoryView,
        responder: Responder,
        *,
        affordances: Mapping[str, Sequence[str]] | None = None,
    ) -> Rewrite:
        """Make every symbol of ``goal`` plannable and return the rewritten goal.

        Args:
            goal: a goal formula, or its text in the goal language.
            memory: the robot memory (hypotheses are written into its working memory).
            responder: answers confirmation and "where is it?" questions.
            affordances: goal word -> verbs the request attached to it (``{"soda": ["drink"]}``).

        Raises:
            UnknownSymbol: a word that is no entity, no class, and has no affordance to go by.
            ReplacementFailed: nothing left for a symbol; lists every strategy and its answer.
            GoalSyntaxError: ``goal`` text that does not parse.
        On any error, hypotheses made during this call are taken back out of memory.
        """
        formula = parse_formula(goal) if isinstance(goal, str) else goal
        verbs = {k: tuple(v.lower() for v in vs) for k, vs in (affordances or {}).items()}
        self.observe(memory)
        log: list[Answer] = []
        ctx = self._context(memory, Recorder(responder, log))
        known = self._entity_names(memory)
        constants, types = goal_symbols(formula)
        pending = [c for c in constants if c not in known]
        self._check_known(pending, verbs, ctx, known)
        made: list[Hypothesis] = []
        replacements: list[Replacement] = []
        outcomes: list[StrategyOutcome] = []
        const_map: dict[str, str] = {}
        type_map: dict[str, str] = {}
        try:
            for word in pending:
                rep, hyps = self._resolve_constant(word, verbs.get(word, ()), memory, ctx, outcomes)
                replacements.append(rep)
                made.extend(hyps)
                const_map[word] = rep.symbol
            for type_name, needed in types:
                if type_name in _PLAIN_TYPES or type_name in type_map or self._not_an_object(ctx, type_name):
                    continue
                got = self._resolve_type(type_name, needed, verbs.get(type_name, ()), memory, ctx, outcomes)
                if got is None:
                    continue
                rep, hyps = got
                replacements.append(rep)
                made.extend(hyps)
                if rep.kind == "type":
                    type_map[type_name] = rep.symbol
        except BaseException:
            self._take_back(made, memory.working)
            raise
        new_goal = rename_symbols(formula, const_map, type_map)
        back = {sym: word for word, sym in {**const_map, **type_map}.items() if sym != word}
        logger.info("rewrote %s -> %s", to_text(formula), to_text(new_goal))
        return Rewrite(
            new_goal, tuple(replacements), tuple(made), tuple(log), SymbolMap(back), formula, tuple(outcomes)
        )

    def refute(self, name: str, memory: MemoryView, responder: Responder) -> Hypothesis:
        """``name`` was looked for and not found: place the next hypothesis and return it.

        ``name`` is an open hypothesis of this manager, or any object instance memory
        believed in (a seen object that is not where memory had it, the dissertation's
        "object not found at any known location"). Either way the instance is taken out
        of working memory, its place is refuted for that name during this request, and a
        hypothesis of the same class is placed under the same name elsewhere, so the
        rewritten goal stays valid. Refuting a hypothesis lowers the trust in its strategy
        and in that (class, place).

        Raises:
            UnknownHypothesis: ``name`` is neither a hypothesis nor an object in memory.
            ReplacementFailed: no place is left; lists every location strategy's answer.
        """
        record = self.hypotheses.find(name)
        if record is not None and record.status == "open":
            hyp = self.hypotheses.refute(name, memory.working)
            self._learn(memory, hyp, success=False)
            word, class_name = hyp.word, hyp.class_name
        elif memory.working.has_object(name):
            obj = memory.working.object(name)
            place = place_at(memory.prior.navigation, obj.pose.position.tolist())
            memory.working.remove_object(name)
            if place is not None:
                self.hypotheses.mark_refuted(name, place)
            word, class_name = name, obj.class_name
            self._lost[name] = class_name
            self._classes[name] = (class_name,)
            logger.info("%s (%s) was not at %s: looking elsewhere", name, class_name, place)
        else:
            raise UnknownHypothesis(name, self.hypotheses.open_names())
        log: list[Answer] = []
        ctx = self._context(memory, Recorder(responder, log))
        classes = self._classes.get(word) or (class_name,)
        made = self._locate(word, classes, class_name, 1, self._verbs.get(word, ()), memory, ctx, [])
        return made[0]

    def confirm(self, name: str, memory: MemoryView) -> Hypothesis:
        """The hypothesis ``name`` was seen where proposed: raise trust in its strategy and place."""
        before = self.hypotheses.get(name)
        hyp = self.hypotheses.confirm(name)
        if before.status == "open":
            self._learn(memory, hyp, success=True)
        return hyp

    def adopt(self, word: str, instance: str, class_name: str) -> Replacement:
        """The guess for ``word`` was superseded by ``instance`` of its class, seen meanwhile
        where no belief had it: ``word`` names that instance for the rest of the request.

        Why: perception names nothing, so an object believed in one place and seen in
        another is a new instance (``bowl_1``) while the goal still names the old one
        (``salad_bowl``); every new guess for the old name would be superseded by the same
        sighting, and the request would end when the replans run out.
        """
        rep = Replacement(
            word,
            instance,
            "instance",
            "memory",
            1.0,
            f"{word} is the {class_name} {instance}, seen where no guess had it",
        )
        self._accepted[word] = rep
        return rep

    def observe(self, memory: MemoryView) -> tuple[list[Hypothesis], list[Hypothesis]]:
        """Settle open hypotheses from working memory (seen: confirmed; gone: refuted) and learn."""
        confirmed, refuted = self.hypotheses.observe(memory.working)
        for h in confirmed:
            self._learn(memory, h, success=True)
        for h in refuted:
            self._learn(memory, h, success=False)
        return confirmed, refuted

    def conclude(self, memory: MemoryView) -> None:
        """End of a request: settle hypotheses, save the trust table, forget per-request choices.

        Hypotheses still open (never looked at) are taken out of working memory without
        counting as refuted: an unchecked guess should not outlive the request it was
        made for.
        """
        self.observe(memory)
        self._take_back([self.hypotheses.get(n) for n in self.hypotheses.open_names()], memory.working)
        self.trust(memory).save()
        self._declined.clear()
        self._accepted.clear()
        self._lost.clear()
        self.hypotheses = HypothesisBook(self.hypotheses.existence, self.hypotheses.min_std)

    # -- resolution -----------------------------------------------------------------------

    def _context(self, memory: MemoryView, responder: Responder) -> ReplacementContext:
        return ReplacementContext(
            ontology=memory.prior.ontology,
            navigation=memory.prior.navigation,
            # tentative and lost instances resolve no word: one may be a ghost, the other
            # is not where memory had it
            objects={n: o for n, o in memory.working.snapshot().objects.items() if o.plannable},
            longterm=memory.longterm,
            responder=responder,
            trust=self.trust(memory),
        )

    @staticmethod
    def _entity_names(memory: MemoryView) -> set[str]:
        snap = memory.working.snapshot()
        # a lost or tentative instance is no entity a goal can name as it stands: the word
        # goes to the search (the lost one's class, its last place refuted) like a vanished one
        names = {n for n, o in snap.objects.items() if o.plannable} | set(snap.agents)
        for agent in snap.agents.values():
            names.update(agent.hands)
        for rel in snap.relations:
            names.update(rel.args)
        names.update(n.name for n in memory.prior.navigation.nodes())
        scenario = getattr(memory, "scenario", None)
        world = getattr(scenario, "world", None)
        for door in getattr(world, "doors", ()) or ():
            names.add(door.name)
        return names

    def _check_known(
        self,
        words: Sequence[str],
        verbs: Mapping[str, tuple[str, ...]],
        ctx: ReplacementContext,
        known: set[str],
    ) -> None:
        """Raise before changing anything when a word can mean nothing at all."""
        for word in words:
            lost = self._lost.get(word)
            classes = (lost,) if lost is not None else candidate_classes(ctx.ontology, word)
            self._classes[word] = classes
            if word in verbs:
                self._verbs[word] = verbs[word]
            if not classes and not verbs.get(word):
                raise UnknownSymbol(word, sorted(known | set(ctx.ontology.class_names())))

    @staticmethod
    def _not_an_object(ctx: ReplacementContext, class_name: str) -> bool:
        """Places, agents, hands and doors are not fetched, so they need no instance search."""
        onto = ctx.ontology
        return onto.has_class(class_name) and any(
            onto.has_class(root) and onto.is_a(class_name, root) for root in _NON_OBJECT_ROOTS
        )

    def handleable(self, memory: MemoryView, class_name: str) -> bool:
        """Whether the robot can fetch an object of ``class_name`` (see the constructor)."""
        if self._handleable is not None:
            return self._handleable(class_name)
        ontology = memory.prior.ontology
        models = getattr(memory.prior, "object_models", None)
        if models is not None:
            return bool(models.has(class_name)) and not bool(ontology.is_a(class_name, "location"))
        return bool(ontology.has_class("graspable") and ontology.is_a(class_name, "graspable"))

    def _hypothesis_class(self, memory: MemoryView, classes: Sequence[str]) -> str | None:
        """The class to put a hypothesis of: a handleable candidate, or a package of one."""
        ontology: OntologyView = memory.prior.ontology
        for cls in classes:
            if ontology.has_class(cls) and self.handleable(memory, cls):
                return cls
        models = getattr(memory.prior, "object_models", None)
        pool: Sequence[str] = models.handleable_classes() if models is not None else ()
        for cls in classes:
            for cand in pool:
                content = package_content(ontology, cand)
                if content is not None and ontology.has_class(cls) and ontology.is_a(content, cls):
                    return str(cand)
        return None

    def _resolve_constant(
        self,
        word: str,
        verbs: tuple[str, ...],
        memory: MemoryView,
        ctx: ReplacementContext,
        outcomes: list[StrategyOutcome],
    ) -> tuple[Replacement, list[Hypothesis]]:
        ontology = ctx.ontology
        accepted = self._accepted.get(word)
        if accepted is not None and accepted.symbol in ctx.objects:
            return accepted, []
        classes = self._classes.get(word) or candidate_classes(ontology, word)
        location_classes = [
            c for c in classes if ontology.has_class("location") and ontology.is_a(c, "location")
        ]
        for cls in location_classes:
            found = places_for_class(ontology, ctx.navigation, cls)
            exact = [p for p in found if ctx.navigation.node(p).location_class == cls] or found
            if exact:
                others = f" (also possible: {', '.join(exact[1:])})" if len(exact) > 1 else ""
                return (
                    Replacement(
                        word, exact[0], "location", "memory", 1.0, f"{word} is the {cls} {exact[0]}{others}"
                    ),
                    [],
                )
        agent_classes = [c for c in classes if ontology.has_class("agent") and ontology.is_a(c, "agent")]
        if agent_classes:
            agents = memory.working.snapshot().agents.values()
            for cls in agent_classes:
                match = [a for a in agents if ontology.has_class(a.kind) and ontology.is_a(a.kind, cls)]
                if match:
                    agent = sorted(match, key=lambda a: a.name)[0]
                    return (
                        Replacement(
                            word, agent.name, "instance", "memory", 1.0, f"{word} is the {cls} {agent.name}"
                        ),
                        [],
                    )
        open_hyps = self.hypotheses.open_for(word)
        if open_hyps and open_hyps[0].name in ctx.objects:
            h = open_hyps[0]
            return Replacement(word, h.name, "hypothesis", h.source, h.confidence, h.explanation), []
        found_instances = [] if word in self._lost else instances_of(ontology, ctx.objects, classes)
        if found_instances:
            inst = found_instances[0]
            also = [o.name for o in found_instances[1:4]]
            extra = f"; others: {', '.join(also)}" if also else ""
            return (
                Replacement(
                    word,
                    inst.name,
                    "instance",
                    "memory",
                    1.0,
                    f"{word} is {inst.name} ({inst.class_name}) in working memory{extra}",
                ),
                [],
            )
        hyp_class = self._hypothesis_class(memory, classes) if classes else None
        failed: list[StrategyOutcome] = []
        if hyp_class is not None:
            try:
                made = self._locate(word, classes, hyp_class, 1, verbs, memory, ctx, failed)
            except ReplacementFailed as exc:
                failed = list(exc.outcomes)
            else:
                outcomes.extend(failed)
                h = made[0]
                return Replacement(word, h.name, "hypothesis", h.source, h.confidence, h.explanation), made
        else:
            why = (
                f"not asked: the robot cannot handle {', '.join(classes[:3])} (no object model)"
                if classes
                else f"not asked: {word} is no known class"
            )
            failed.extend(StrategyOutcome(s.name, word, why) for s in self.registry.ordered("location"))
        rep, _ = self._replace_object(word, classes, verbs, 1, memory, ctx, failed, as_type=False)
        outcomes.extend(failed)
        self._accepted[word] = rep
        return rep, []

    def _resolve_type(
        self,
        type_name: str,
        needed: int,
        verbs: tuple[str, ...],
        memory: MemoryView,
        ctx: ReplacementContext,
        outcomes: list[StrategyOutcome],
    ) -> tuple[Replacement, list[Hypothesis]] | None:
        ontology = ctx.ontology
        if not ontology.has_class(type_name):
            raise UnknownSymbol(type_name, ontology.class_names())
        have = instances_of(ontology, ctx.objects, (type_name,), include_hypotheses=True)
        if len(have) >= needed:
            return None
        if needed - len(have) > MAX_UNSEEN:
            raise TooManyUnseen(type_name, needed, len(have), MAX_UNSEEN)
        classes = (type_name,)
        self._classes.setdefault(type_name, classes)
        failed: list[StrategyOutcome] = []
        if self.handleable(memory, type_name):
            try:
                made = self._locate(
                    type_name, classes, type_name, needed - len(have), verbs, memory, ctx, failed
                )
            except ReplacementFailed as exc:
                failed = list(exc.outcomes)
            else:
                outcomes.extend(failed)
                names = ", ".join(h.name for h in made)
                h = made[0]
                return (
                    Replacement(type_name, names, "hypothesis", h.source, h.confidence, h.explanation),
                    made,
                )
        else:
            why = f"not asked: the robot cannot handle {type_name} (no object model)"
            failed.extend(StrategyOutcome(s.name, type_name, why) for s in self.registry.ordered("location"))
        rep, _ = self._replace_object(type_name, classes, verbs, needed, memory, ctx, failed, as_type=True)
        outcomes.extend(failed)
        return rep, []

    def _locate(
        self,
        word: str,
        classes: Sequence[str],
        class_name: str,
        needed: int,
        verbs: tuple[str, ...],
        memory: MemoryView,
        ctx: ReplacementContext,
        outcomes: list[StrategyOutcome],
    ) -> list[Hypothesis]:
        """Ask location strategies in order; put ``needed`` hypotheses at the best usable place."""
        trust = self.trust(memory)
        navigation: NavigationView = ctx.navigation
        refuted = self.hypotheses.refuted_places(word)
        for strategy in self.registry.ordered("location", trust):
            query = SymbolQuery(word, tuple(classes), verbs, needed, class_name, refuted)
            result = strategy.propose(query, ctx)
            usable: list[tuple[float, Proposal]] = []
            rejected: list[tuple[str, str]] = []
            for p in result.proposals:
                if p.symbol in refuted:
                    rejected.append((p.symbol, "refuted earlier"))
                elif not navigation.has_node(p.symbol) or navigation.node(p.symbol).region is None:
                    rejected.append((p.symbol, "not a place of this scenario"))
                else:
                    usable.append((trust.place_score(class_name, p.symbol, p.confidence), p))
            outcomes.append(
                StrategyOutcome(
                    strategy.name,
                    word,
                    result.note,
                    tuple(p.symbol for p in result.proposals),
                    tuple(rejected),
                )
            )
            if not usable:
                continue
            usable.sort(key=lambda sp: -sp[0])
            score, best = usable[0]
            made: list[Hypothesis] = []
            try:
                for slot in range(needed):
                    name = self._free_name(word if needed == 1 else f"{word}_{slot + 1}", memory.working)
                    made.append(
                        self.hypotheses.place(
                            memory.working,
                            navigation,
                            name=name,
                            word=word,
                            class_name=class_name,
                            proposal=best,
                            confidence=round(score, 4),
                            object_z=_object_z(memory),
                            slot=slot,
                        )
                    )
            except BaseException:
                self._take_back(made, memory.working)
                raise
            return made
        raise ReplacementFailed(word, outcomes, needed=f"{needed} {spoken(class_name)} to look for")

    def _replace_object(
        self,
        word: str,
        classes: Sequence[str],
        verbs: tuple[str, ...],
        needed: int,
        memory: MemoryView,
        ctx: ReplacementContext,
        outcomes: list[StrategyOutcome],
        *,
        as_type: bool,
    ) -> tuple[Replacement, list[ObjectInstance]]:
        """Ask object strategies in order; the person confirms each proposal before it is used."""
        trust = self.trust(memory)
        declined = self._declined.setdefault(word, set())
        asked: list[tuple[str, StrategyResult]] = []
        lost = self._lost.get(word)
        if lost is not None:
            asked.append(("memory", _same_class(word, lost, ctx)))
        for strategy in self.registry.ordered("object", trust):
            asked.append(
                (strategy.name, strategy.propose(SymbolQuery(word, tuple(classes), verbs, needed), ctx))
            )
        for source, result in asked:
            rejected: list[tuple[str, str]] = []
            chosen: tuple[Proposal, list[ObjectInstance]] | None = None
            for p in result.proposals:
                if p.symbol in declined:
                    rejected.append((p.symbol, "declined by the person"))
                    continue
                pool = (
                    [ctx.objects[p.symbol]]
                    if p.symbol in ctx.objects
                    else instances_of(ctx.ontology, ctx.objects, (p.symbol,))
                )
                if len(pool) < needed:
                    rejected.append((p.symbol, f"{len(pool)} instance(s), {needed} needed"))
                    continue
                names = ", ".join(o.name for o in pool[:needed])
                what = f"{needed} {spoken(word)}" if needed > 1 else f"the {spoken(word)}"
                question = Question(
                    "confirm",
                    f"I cannot get {what}. May I use the {spoken(p.symbol)} ({names}) instead?",
                    word,
                    p.symbol,
                )
                accepted = ctx.responder.confirm(question)
                if source in self.registry:
                    trust.record_strategy(source, accepted)
                if accepted:
                    chosen = (p, pool[:needed])
                    break
                declined.add(p.symbol)
                rejected.append((p.symbol, "declined by the person"))
            outcomes.append(
                StrategyOutcome(
                    source,
                    word,
                    result.note,
                    tuple(p.symbol for p in result.proposals),
                    tuple(rejected),
                )
            )
            if chosen is not None:
                trust.save()
                p, pool = chosen
                if as_type:
                    symbol = p.symbol if p.symbol not in ctx.objects else pool[0].class_name
                    return Replacement(word, symbol, "type", p.source, p.confidence, p.explanation), pool
                return Replacement(word, pool[0].name, "object", p.source, p.confidence, p.explanation), pool
        trust.save()
        raise ReplacementFailed(word, outcomes, needed=f"{needed} instance(s) needed" if needed > 1 else "")

    # -- helpers --------------------------------------------------------------------------

    def _learn(self, memory: MemoryView, hyp: Hypothesis, *, success: bool) -> None:
        trust = self.trust(memory)
        trust.record_strategy(hyp.source, success)
        trust.record_place(hyp.class_name, hyp.location, success)
        trust.save()

    @staticmethod
    def _free_name(base: str, working: WorkingMemory) -> str:
        if not working.has_object(base):
            return base
        k = 2
        while working.has_object(f"{base}_{k}"):
            k += 1
        return f"{base}_{k}"

    def _take_back(self, made: Sequence[Hypothesis], working: WorkingMemory) -> None:
        for h in made:
            if working.has_object(h.name) and working.object(h.name).hypothesis_source is not None:
                working.remove_object(h.name)
        self.hypotheses.forget(h.name for h in made)


def _same_class(word: str, class_name: str, ctx: ReplacementContext) -> StrategyResult:
    """Other instances of a lost object's class, offered first (the person still has to agree)."""
    others = instances_of(ctx.ontology, ctx.objects, (class_name,))
    proposals = tuple(
        Proposal(o.name, 0.9, "memory", f"{o.name} is also a {class_name}") for o in others if o.name != word
    )
    note = f"{len(proposals)} other {class_name} instance(s) in memory"
    return StrategyResult(proposals, note)


def _object_z(memory: MemoryView) -> Callable[[str, str], float] | None:
    """Height of an object's centre standing in a place, from the scenario and object models."""
    scenario = getattr(memory, "scenario", None)
    support = getattr(scenario, "support_height", None)
    models = getattr(memory.prior, "object_models", None)
    if support is None or models is None:
        return None
    from knowledge.memory import object_center_height

    def z(class_name: str, place: str) -> float:
        return float(object_center_height(models, class_name, float(support(place))))

    return z
