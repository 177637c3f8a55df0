"""Common-sense affordance strategy: replace an object by one that affords the same action.

The dissertation (§6.3.2, after Kaiser et al. 2014) mined ``<object, verb, role, score>``
from text and replaced *object1* by *object2* when they share an affordance. We derive the
same tuples from the bddl taxonomy and its abilities through a small verb table
(``data/affordances.yaml``), and use the hierarchy both ways, as the original did:

* up: a class without a rule of its own affords what its ancestors afford (``cream_soda``
  is drunk because it is a ``beverage``), and packaged goods afford what their content
  affords (the ``carton_of_orange_juice`` holds ``orange_juice``);
* down: a general class a rule names (``beverage``) becomes the known leaf classes below it
  that have instances in working memory, since only those can be fetched.

Score of a candidate class K for the goal word W::

    share(K) * (0.5 + 0.5 / (1 + d(W, K) / 4))

where ``share`` is the fraction of W's requested (or, without verbs, all) affordances K
also has in the same role, and ``d`` the class distance in the taxonomy (siblings
replace each other more readily than cousins). A class with fewer available instances
than the goal needs is never proposed.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import yaml

from executive.replacement.classes import OntologyView, class_distance, instances_of, package_content
from executive.replacement.context import ReplacementContext, SymbolQuery
from executive.replacement.errors import ReplacementError
from executive.replacement.proposals import Proposal, StrategyResult

__all__ = ["AFFORDANCE_TABLE", "ROLES", "AffordanceRule", "AffordanceStrategy", "load_affordance_table"]

logger = logging.getLogger(__name__)

AFFORDANCE_TABLE = Path(__file__).resolve().parent.parent / "data" / "affordances.yaml"
Role = Literal["patient", "instrument"]
ROLES: tuple[Role, ...] = ("patient", "instrument")


@dataclass(frozen=True)
class AffordanceRule:
    """Which classes afford ``verb`` in ``role``: under these classes, or with these abilities."""

    verb: str
    role: Role
    under: tuple[str, ...] = ()
    abilities: tuple[str, ...] = ()
    not_under: tuple[str, ...] = ()

    def reason(self, ontology: OntologyView, class_name: str) -> str | None:
        """Why ``class_name`` matches (``"is a beverage"``), or None when it does not."""
        if not ontology.has_class(class_name):
            return None
        if any(ontology.has_class(n) and ontology.is_a(class_name, n) for n in self.not_under):
            return None
        for general in self.under:
            if ontology.has_class(general) and ontology.is_a(class_name, general):
                return f"is a {general}" if general != class_name else f"is {general}"
        props = ontology.properties(class_name)
        for ability in self.abilities:
            if ability in props:
                return f"has the ability {ability}"
        return None


def _names(value: Any, where: str) -> tuple[str, ...]:
    if value is None:
        return ()
    if not isinstance(value, list) or not all(isinstance(v, str) and v for v in value):
        raise ReplacementError(f"{where}: expected a list of names, got {value!r}")
    return tuple(value)


def load_affordance_table(path: Path = AFFORDANCE_TABLE) -> tuple[AffordanceRule, ...]:
    """Read the verb table (see the file's header for its form).

    Raises:
        ReplacementError: the file is unreadable or a field has the wrong shape (named).
    """
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except (OSError, yaml.YAMLError) as exc:
        raise ReplacementError(f"{path}: cannot read the affordance table: {exc}") from exc
    verbs = data.get("verbs") if isinstance(data, dict) else None
    if not isinstance(verbs, dict):
        raise ReplacementError(f"{path}: expected a mapping 'verbs: {{verb: {{role: rule}}}}'")
    rules: list[AffordanceRule] = []
    for verb, roles in verbs.items():
        if not isinstance(roles, dict) or not roles:
            raise ReplacementError(f"{path}: verbs.{verb} must map roles (patient, instrument) to rules")
        for role, rule in roles.items():
            where = f"{path}: verbs.{verb}.{role}"
            if role not in ROLES:
                raise ReplacementError(f"{where}: unknown role {role!r}; valid: {', '.join(ROLES)}")
            if not isinstance(rule, dict) or set(rule) - {"under", "abilities", "not_under"}:
                raise ReplacementError(
                    f"{where}: a rule has the keys under, abilities, not_under; got {rule!r}"
                )
            rules.append(
                AffordanceRule(
                    str(verb),
                    role,
                    _names(rule.get("under"), f"{where}.under"),
                    _names(rule.get("abilities"), f"{where}.abilities"),
                    _names(rule.get("not_under"), f"{where}.not_under"),
                )
            )
    return tuple(rules)


Affordance = tuple[str, Role]


class AffordanceStrategy:
    """Object strategy: classes with instances that share the goal word's affordances.

    Args:
        rules: the verb table; default ``data/affordances.yaml``.
        confidence: prior confidence of the strategy.
        min_score: proposals scoring below this are dropped.
    """

    name = "affordance"
    kind: Literal["object"] = "object"

    def __init__(
        self, rules: tuple[AffordanceRule, ...] | None = None, confidence: float = 0.7, min_score: float = 0.2
    ) -> None:
        self.rules = load_affordance_table() if rules is None else rules
        self.confidence = confidence
        self.min_score = min_score
        self.verbs = frozenset(r.verb for r in self.rules)

    def affordances(self, ontology: OntologyView, class_name: str) -> dict[Affordance, str]:
        """Every (verb, role) ``class_name`` affords, with the reason (by class or by content)."""
        out: dict[Affordance, str] = {}
        content = package_content(ontology, class_name)
        for rule in self.rules:
            why = rule.reason(ontology, class_name)
            if why is None and content is not None:
                inner = rule.reason(ontology, content)
                why = None if inner is None else f"holds {content}, which {inner}"
            if why is not None:
                out[(rule.verb, rule.role)] = why
        return out

    def _wanted(self, query: SymbolQuery, ontology: OntologyView) -> tuple[set[Affordance], str]:
        verbs = [v for v in query.affordances if v in self.verbs]
        own: dict[Affordance, str] = {}
        for cls in query.classes:
            for key, why in self.affordances(ontology, cls).items():
                own.setdefault(key, f"{cls} {why}")
        if verbs:
            chosen = {k for k in own if k[0] in verbs}
            if not chosen:  # the word's class says nothing about the verb: any role will do
                chosen = {(r.verb, r.role) for r in self.rules if r.verb in verbs}
            return chosen, "requested " + ", ".join(verbs)
        return set(own), "affordances of " + ", ".join(query.classes)

    def propose(self, query: SymbolQuery, context: ReplacementContext) -> StrategyResult:
        ontology = context.ontology
        unknown = [v for v in query.affordances if v not in self.verbs]
        wanted, basis = self._wanted(query, ontology)
        if not wanted:
            extra = f" (verbs not in the table: {', '.join(unknown)})" if unknown else ""
            return StrategyResult((), f"no affordance known for {query.symbol}{extra}")
        verbs = {v for v, _ in wanted}
        classes = sorted({o.class_name for o in context.objects.values() if o.hypothesis_source is None})
        proposals: list[Proposal] = []
        too_few: list[str] = []
        for cand in classes:
            if cand in query.classes:
                continue
            have = self.affordances(ontology, cand)
            shared = {k: have[k] for k in wanted if k in have}
            if not shared:
                continue
            share = len({v for v, _ in shared}) / len(verbs)
            targets = [t for t in (cand, package_content(ontology, cand)) if t is not None]
            dist = min(
                (
                    class_distance(ontology, c, t)
                    for c in query.classes
                    if ontology.has_class(c)
                    for t in targets
                ),
                default=0,
            )
            score = share * (0.5 + 0.5 / (1.0 + dist / 4.0))
            if score < self.min_score:
                continue
            available = instances_of(ontology, context.objects, (cand,))
            names = ", ".join(o.name for o in available)
            if len(available) < query.needed:
                too_few.append(f"{cand}: {len(available)} instance(s), {query.needed} needed")
                continue
            reasons = "; ".join(
                f"{verb} ({role}): {cand} {why}" for (verb, role), why in sorted(shared.items())
            )
            proposals.append(
                Proposal(
                    cand,
                    round(min(score, 1.0), 4),
                    self.name,
                    f"{cand} ({names}) may stand in for {query.symbol}: {reasons}",
                )
            )
        pairs = ", ".join(f"{v} ({r})" for v, r in sorted(wanted))
        note = f"{basis}: {pairs}; {len(proposals)} class(es) with instances share them"
        if too_few:
            note += "; too few instances: " + "; ".join(too_few)
        return StrategyResult(tuple(proposals), note)
