"""Parsed clauses -> goals in the goal language, operator calls, memory updates, answers.

One builder per grammar rule, registered by name in :data:`BUILDERS` (``@builder("put")``),
so a new sentence form is a grammar rule plus one registered function. A builder gets the
clause's parts (tokens and noun phrases, in order) and a :class:`Build` with the grounder
and the lexicon, and returns an :class:`Outcome`.

Goals are PDDL expression text over the vocabulary of ARCHITECTURE.md (``inHand``,
``objectAt``, ``open``, ``contains``, ``mixed``, ``cleaned``); a phrase that means "any
one" (or "two distinct") of several instances becomes an ``exists`` with pairwise
``(not (= ?a ?b))``.
"""

from __future__ import annotations

import itertools
import logging
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace

from executive.language.errors import NotUnderstood
from executive.language.grounding import Grounder, NounPhrase
from executive.language.lemmatizer import verb_lemma as verb_base
from executive.language.lexicon import Lexicon
from executive.language.request import (
    Answer,
    Clarification,
    Clause,
    DirectCommand,
    GroundedNoun,
    Intent,
    MemoryUpdate,
    NounKind,
)
from executive.language.tagger import Tagged
from executive.language.vocabulary import AFFORDANCE_OF_VERB, CLASS_OF_AFFORDANCE, GENERIC_NOUNS, STATES
from knowledge.errors import AlreadyRegistered

__all__ = ["BUILDERS", "DIRECT_ONLY", "EXAMPLES", "Build", "Outcome", "Parts", "assemble_goal", "builder"]

logger = logging.getLogger(__name__)

Part = Tagged | NounPhrase | tuple[NounPhrase, ...]

#: A sentence of each kind that the parser understands (for NotUnderstood messages).
EXAMPLES: dict[str, str] = {
    "V_BRING": "bring me the juice",
    "WANT": "I'd like some juice",
    "V_PUT": "put the green cup on the dining table",
    "V_SET": "set the table for two people",
    "V_MAKE": "make a salad with corn and oil",
    "V_POUR": "pour the corn into the salad bowl",
    "V_STIR": "stir the salad with the whisk",
    "V_CLEAN": "wipe the dining table with the sponge",
    "V_OPEN": "open the fridge",
    "V_CLOSE": "close the fridge",
    "V_GO": "go to the fridge",
    "V_GO_TO": "move to the counter",
    "V_TAKE": "take the corn with your left hand",
    "V_PUTDOWN": "put down the cup",
    "V_HANDOVER": "hand over the juice",
    "V_USE": "use the milk instead",
    "V_STOP": "stop",
    "V_CONSUME": "I'd like to drink some juice",
    "BE": "the corn is in the fridge",
    "FIND": "you can find the corn in the fridge",
    "EACH": "set the table for two people",
}

#: Rules that only exist in direct-command mode; a sentence with one of them runs every
#: clause (open/close included) as an operator call.
DIRECT_ONLY = frozenset({"go", "take", "put_down", "handover"})


@dataclass(frozen=True)
class Parts:
    """The children of one parsed clause: tokens and noun phrases in their order."""

    rule: str
    items: tuple[Part, ...]

    def has(self, *types: str) -> bool:
        """True when a token of one of ``types`` is among the parts."""
        return any(isinstance(p, Tagged) and p.type in types for p in self.items)

    def token(self, *types: str) -> Tagged | None:
        """The first token of one of ``types``."""
        for p in self.items:
            if isinstance(p, Tagged) and p.type in types:
                return p
        return None

    def groups(self) -> list[tuple[NounPhrase, ...]]:
        """Every noun phrase (or list of them), in order, each as a tuple."""
        out: list[tuple[NounPhrase, ...]] = []
        for p in self.items:
            if isinstance(p, NounPhrase):
                out.append((p,))
            elif isinstance(p, tuple):
                out.append(p)
        return out

    def after(self, *types: str) -> tuple[NounPhrase, ...] | None:
        """The noun phrase(s) right after the first token of one of ``types``."""
        for i, p in enumerate(self.items):
            if isinstance(p, Tagged) and p.type in types and i + 1 < len(self.items):
                nxt = self.items[i + 1]
                if isinstance(nxt, NounPhrase):
                    return (nxt,)
                if isinstance(nxt, tuple):
                    return nxt
        return None

    def verb(self) -> Tagged | None:
        """The clause's verb token."""
        for p in self.items:
            if isinstance(p, Tagged) and (p.type.startswith("V_") or p.type in {"WANT", "FIND", "THERE"}):
                return p
        return None


@dataclass
class Outcome:
    """What a builder made: a clause, a memory update, an answer, or "stop"."""

    clause: Clause | None = None
    update: MemoryUpdate | None = None
    answer: Answer | None = None
    stop: bool = False
    rule: str = ""
    roles: dict[str, str | None] = field(default_factory=dict)
    #: the operator call this goal clause becomes in a sequence of direct commands
    as_command: tuple[str, dict[str, str | None]] | None = None


@dataclass
class Build:
    """What builders share: the lexicon and the utterance's grounder."""

    lexicon: Lexicon
    grounder: Grounder
    text: str
    pending: Clarification | None = None

    def not_understood(self, reason: str, example: str) -> NotUnderstood:
        """The error for a clause that parsed but cannot be made into a request."""
        g = self.grounder
        return NotUnderstood(
            self.text, understood=g.understood, not_understood=g.unknown_words, example=example, reason=reason
        )

    @property
    def robot(self) -> str | None:
        """The robot agent's name."""
        return self.lexicon.robot

    @property
    def human_hand(self) -> str:
        """The human's hand (``human_hand``): the target of bring."""
        return self.lexicon.human_hand or "human_hand"

    def location(self, noun: GroundedNoun) -> GroundedNoun:
        """A location phrase where things are put: the fridge means its shelf."""
        if noun.kind is NounKind.INSTANCE:
            placed = self.lexicon.placement_in(noun.symbol)
            if placed != noun.symbol:
                return GroundedNoun(
                    noun.text,
                    noun.kind,
                    (placed,),
                    self.lexicon.entities[placed].class_name,
                    1,
                    (placed,),
                    (),
                    noun.affordance,
                )
        return noun

    def door(self, noun: GroundedNoun) -> GroundedNoun:
        """A door phrase: a location with a door means the door (the fridge -> ``fridge_door``)."""
        if noun.kind is NounKind.INSTANCE:
            entity = self.lexicon.entities.get(noun.symbol)
            if entity is not None and entity.kind == "location":
                door = (
                    self.lexicon.door_of(entity.name)
                    or self.lexicon.door_of(entity.part_of or "")
                    or self.lexicon.door_of(entity.landmark or "")
                )
                if door is None:
                    raise self.not_understood(
                        f"{noun.text!r} has no door to open or close", EXAMPLES["V_OPEN"]
                    )
                return GroundedNoun(noun.text, noun.kind, (door,), "door", 1, (door,), (), noun.affordance)
        return noun


Builder = Callable[[Parts, Build], Outcome]

#: Grammar rule name -> builder. Register with :func:`builder`.
BUILDERS: dict[str, Builder] = {}


def builder(rule: str) -> Callable[[Builder], Builder]:
    """Register ``fn`` as the builder of grammar rule ``rule``."""

    def register(fn: Builder) -> Builder:
        if rule in BUILDERS:
            raise AlreadyRegistered(f"a builder for rule {rule!r} is already registered")
        BUILDERS[rule] = fn
        return fn

    return register


# -- goal text -------------------------------------------------------------------------

Arg = str | GroundedNoun


def _symbols(arg: Arg) -> tuple[str, ...]:
    return (arg,) if isinstance(arg, str) else arg.symbols


def atoms(predicate: str, *args: Arg, negated: bool = False) -> list[str]:
    """``(predicate a b)`` for every combination of the arguments' symbols."""
    out = []
    for combo in itertools.product(*(_symbols(a) for a in args)):
        atom = f"({predicate} {' '.join(combo)})"
        out.append(f"(not {atom})" if negated else atom)
    return out


def _typed_vars(pairs: Sequence[tuple[str, str]]) -> str:
    parts: list[str] = []
    for type_, group in itertools.groupby(pairs, key=lambda p: p[1]):
        parts.append(" ".join(v for v, _ in group) + f" - {type_}")
    return " ".join(parts)


def assemble_goal(body: Sequence[str], nouns: Sequence[GroundedNoun]) -> str:
    """The goal text: the atoms, existentially closed over the nouns' variables.

    Each noun's own variables are pairwise distinct (``two cups`` are two cups); the
    variables are declared in the order of the nouns.
    """
    variables: list[tuple[str, str]] = []
    distinct: list[str] = []
    seen: set[str] = set()
    for noun in nouns:
        if noun.kind is not NounKind.VARIABLE or noun.symbols[0] in seen:
            continue
        seen.update(noun.symbols)
        variables += [(v, noun.class_name or "object") for v in noun.symbols]
        distinct += [f"(not (= {a} {b}))" for a, b in itertools.combinations(noun.symbols, 2)]
    parts = list(dict.fromkeys([*distinct, *body]))
    inner = parts[0] if len(parts) == 1 else f"(and {' '.join(parts)})"
    if not variables:
        return inner
    return f"(exists ({_typed_vars(variables)}) {inner})"


def _default_affordance(lexicon: Lexicon, noun: GroundedNoun) -> str | None:
    """What a brought thing is for when the sentence does not say: a beverage is drunk, food eaten."""
    lineage = lexicon.lineage(noun.class_name) if noun.class_name else ()
    if "beverage" in lineage:
        return "drink"
    if "food" in lineage and "beverage" not in lineage:
        return "eat"
    return None


def _goal_clause(intent: Intent, body: Sequence[str], nouns: Sequence[GroundedNoun]) -> Outcome:
    return Outcome(clause=Clause(intent, goal=assemble_goal(body, nouns), nouns=tuple(nouns)))


def _command(
    build: Build, operator: str, roles: dict[str, str | None], nouns: Sequence[GroundedNoun]
) -> Outcome:
    """A direct command; an ambiguous phrase leaves its argument open (None) with a question."""
    params = build.lexicon.operators.get(operator)
    names = [p for p, _ in params] if params else list(roles)
    for noun in nouns:
        if noun.kind is NounKind.VARIABLE or noun.kind is NounKind.INSTANCES:
            roles = {k: (None if v in noun.symbols else v) for k, v in roles.items()}
            if not any(q.phrase == noun.text for q in build.grounder.questions):
                readable = " or ".join(f"the {c.replace('_', ' ')}" for c in noun.candidates)
                build.grounder.questions.append(
                    Clarification(noun.text, noun.candidates, f"Which one do you mean: {readable}?")
                )
    command = DirectCommand(operator, tuple((n, roles.get(n)) for n in names))
    return Outcome(clause=Clause(Intent.DIRECT, command=command, nouns=tuple(nouns)), roles=roles)


def _one_phrase(group: tuple[NounPhrase, ...] | None) -> NounPhrase | None:
    return group[0] if group else None


# -- requests with a goal ----------------------------------------------------------------


def _generic(build: Build, phrase: NounPhrase, affordance: str | None) -> GroundedNoun | None:
    """ "something to drink": the class of the affordance, for the replacement manager."""
    if [w.read for w in phrase.words] not in ([w] for w in GENERIC_NOUNS):
        return None
    class_name = CLASS_OF_AFFORDANCE.get(affordance or "")
    if class_name is None or not build.lexicon.classes_for(class_name):
        raise build.not_understood(
            f"{phrase.text!r} names nothing; say what, or what it is for", "bring me something to drink"
        )
    noun = GroundedNoun(phrase.text, NounKind.CLASS, (class_name,), class_name, 1, affordance=affordance)
    build.grounder.nouns.append(noun)
    build.grounder.understood.append(phrase.text)
    return noun


def _bring(parts: Parts, build: Build, affordance: str | None = None) -> Outcome:
    groups = parts.groups()
    if not groups:
        raise build.not_understood("nothing to bring was named", EXAMPLES["V_BRING"])
    g = build.grounder
    verb = parts.token("V_CONSUME")
    if verb is not None:
        affordance = AFFORDANCE_OF_VERB.get(verb_base(verb.value), affordance)
    nouns = []
    for phrase in groups[0]:
        generic = _generic(build, phrase, affordance)
        if generic is not None:
            nouns.append(generic)
            continue
        noun = g.ground(phrase, "object", affordance)
        default = _default_affordance(build.lexicon, noun) if noun.affordance is None else None
        if default is not None:
            noun = g.nouns[-1] = replace(noun, affordance=default)
        nouns.append(noun)
    body = [a for n in nouns for a in atoms("inHand", n, build.human_hand)]
    outcome = _goal_clause(Intent.BRING, body, nouns)
    if len(nouns) == 1:
        outcome.as_command = (
            "handover",
            {
                "r": build.robot,
                "h": None,
                "o": nouns[0].symbol,
                "human": build.lexicon.human,
                "hh": build.human_hand,
                "l": None,
            },
        )
    source = _one_phrase(parts.after("FROM"))
    if source is not None and len(nouns) == 1:
        outcome.update = _location_hint(build, nouns[0], source)
    return outcome


def _location_hint(build: Build, noun: GroundedNoun, source: NounPhrase) -> MemoryUpdate | None:
    """ "bring me the milk from the fridge": the person says where the milk is."""
    place = build.location(build.grounder.ground(source, "location"))
    if place.kind is not NounKind.INSTANCE or noun.kind is NounKind.VARIABLE:
        return None
    return MemoryUpdate(
        "location",
        subject=noun.symbol,
        subject_is_class=noun.kind is not NounKind.INSTANCE,
        location=place.symbol,
    )


@builder("need")
def build_need(parts: Parts, build: Build) -> Outcome:
    """I'm thirsty / I'm hungry: something to drink / to eat."""
    token = parts.token("NEED")
    affordance = "drink" if token is not None and "thirsty" in token.value else "eat"
    class_name = CLASS_OF_AFFORDANCE[affordance]
    if not build.lexicon.classes_for(class_name):
        raise build.not_understood(f"the ontology knows no class {class_name!r}", "bring me the juice")
    text = f"something to {affordance}"
    noun = GroundedNoun(text, NounKind.CLASS, (class_name,), class_name, 1, affordance=affordance)
    build.grounder.nouns.append(noun)
    build.grounder.understood.append(text)
    return _goal_clause(Intent.BRING, atoms("inHand", noun, build.human_hand), [noun])


@builder("bring")
def build_bring(parts: Parts, build: Build) -> Outcome:
    """bring / give / fetch / get me X: ``(inHand X human_hand)``."""
    return _bring(parts, build)


@builder("wish")
def build_wish(parts: Parts, build: Build) -> Outcome:
    """I want X / I'd like to drink X: bring X, with the verb's affordance."""
    return _bring(parts, build)


def _put(parts: Parts, build: Build) -> Outcome:
    groups = parts.groups()
    if len(groups) < 2:
        raise build.not_understood("where to put it was not said", EXAMPLES["V_PUT"])
    g = build.grounder
    objects = [g.ground(p, "object") for p in groups[0]]
    target_phrase = groups[-1][0]
    into = parts.has("IN") and all(_pourable(build.lexicon, o) for o in objects)
    if into:  # "put the corn in the bowl": into a container (an object, not a place) is pouring
        container = g.ground(target_phrase, "place")
        entity = build.lexicon.entities.get(container.symbol) if container.kind is NounKind.INSTANCE else None
        if entity is not None and entity.kind == "object":
            objects = [replace(o, affordance="pour") for o in objects]
            g.nouns[-len(objects) - 1 : -1] = objects
            body = [a for o in objects for a in atoms("contains", container, o)]
            return _goal_clause(Intent.POUR, body, [*objects, container])
        g.nouns.pop()
    target = build.location(g.ground(target_phrase, "location"))
    body = [a for o in objects for a in atoms("objectAt", o, target)]
    outcome = _goal_clause(Intent.PUT, body, [*objects, target])
    if len(objects) == 1:
        outcome.as_command = (
            "place",
            {"r": build.robot, "h": None, "o": objects[0].symbol, "l": target.symbol},
        )
        source = _one_phrase(parts.after("FROM"))
        if source is not None:
            outcome.update = _location_hint(build, objects[0], source)
    return outcome


def _pourable(lexicon: Lexicon, noun: GroundedNoun) -> bool:
    lineage = lexicon.lineage(noun.class_name) if noun.class_name else ()
    return "pourable" in lineage or "ingredient" in lineage


@builder("put")
def build_put(parts: Parts, build: Build) -> Outcome:
    """put / place X on / in / at Y: ``(objectAt X Y)``."""
    return _put(parts, build)


@builder("deliver")
def build_deliver(parts: Parts, build: Build) -> Outcome:
    """bring / take X to Y: ``(objectAt X Y)``."""
    return _put(parts, build)


@builder("set_table")
def build_set_table(parts: Parts, build: Build) -> Outcome:
    """set the table for N people: a cup and a plate at each of N distinct place settings."""
    g = build.grounder
    lexicon = build.lexicon
    groups = parts.groups()
    table = g.ground(groups[0][0], "location") if groups else None
    number = parts.token("NUMBER")
    settings = [e for e in lexicon.entities.values() if e.kind == "location" and "placesetting" in e.lineage]
    if table is not None and table.kind is NounKind.INSTANCE:
        on_table = [e for e in settings if e.part_of == table.symbol]
        settings = on_table or settings
    if number is not None and number.number is not None:
        count = number.number
    elif parts.has("DET_INDEF", "ONE"):
        count = 1
    else:
        count = max(1, len(settings))
        g.notes.append(f"no number of people given: set for {count}, one per place setting")
    g.check_count(count)
    if count > len(settings):
        g.notes.append(f"the table is set for {count} but memory knows {len(settings)} place settings")
    setting_type = lexicon.common_class(settings, ("placesetting",)) if settings else "placesetting"
    cups = g.ground_words("cup", "object", "indefinite", "drink", number=count if count > 1 else None)
    plates = g.ground_words("plate", "object", "indefinite", "eat", number=count if count > 1 else None)
    places = tuple(g.variable(setting_type) for _ in range(count))
    body: list[str] = []
    for i, place in enumerate(places):
        body += [f"(objectAt {_nth(cups, i)} {place})", f"(objectAt {_nth(plates, i)} {place})"]
    place_noun = GroundedNoun(
        "place setting", NounKind.VARIABLE, places, setting_type, count, tuple(e.name for e in settings)
    )
    g.nouns.append(place_noun)
    nouns = [n for n in (table,) if n is not None] + [cups, plates, place_noun]
    return _goal_clause(Intent.SET_TABLE, body, nouns)


def _nth(noun: GroundedNoun, i: int) -> str:
    if noun.kind is NounKind.VARIABLE or len(noun.symbols) > 1:
        return noun.symbols[min(i, len(noun.symbols) - 1)]
    return noun.symbol


def _salad(
    parts: Parts, build: Build, ingredients: tuple[NounPhrase, ...] | None, bowl_phrase: NounPhrase | None
) -> Outcome:
    g = build.grounder
    if not ingredients:
        raise build.not_understood("the salad's ingredients were not named", EXAMPLES["V_MAKE"])
    items = [g.ground(p, "ingredient", "pour") for p in ingredients]
    if bowl_phrase is not None:
        bowl = g.ground(bowl_phrase, "container")
    else:
        bowl = g.ground_words("salad bowl", "container", "definite")
    body = [a for item in items for a in atoms("contains", bowl, item)] + atoms("mixed", bowl)
    return _goal_clause(Intent.MAKE_SALAD, body, [*items, bowl])


@builder("salad")
def build_salad(parts: Parts, build: Build) -> Outcome:
    """make a salad with A and B: ``(contains salad_bowl A)``, ... then ``(mixed salad_bowl)``."""
    return _salad(parts, build, parts.after("WITH", "FROM", "OF"), _one_phrase(parts.after("IN", "AT")))


@builder("pour")
def build_pour(parts: Parts, build: Build) -> Outcome:
    """pour A into B: ``(contains B A)``."""
    g = build.grounder
    groups = parts.groups()
    items = [g.ground(p, "ingredient", "pour") for p in groups[0]]
    target = g.ground(groups[-1][0], "container")
    body = [a for item in items for a in atoms("contains", target, item)]
    return _goal_clause(Intent.POUR, body, [*items, target])


def _is_salad(phrase: NounPhrase) -> bool:
    return [w.read for w in phrase.words] == ["salad"]


@builder("stir")
def build_stir(parts: Parts, build: Build) -> Outcome:
    """stir the salad (with the whisk): ``(mixed salad_bowl)``; mix A and B: a salad."""
    g = build.grounder
    groups = parts.groups()
    first = groups[0]
    container_phrase = _one_phrase(parts.after("IN", "AT"))
    tool_phrase = _one_phrase(parts.after("WITH"))
    if len(first) == 1 and container_phrase is None:
        phrase = first[0]
        if _is_salad(phrase):
            container = g.ground_words("salad bowl", "container", "definite")
        else:
            container = g.ground(phrase, "container")
        if container.kind is NounKind.INSTANCE and not build.lexicon.is_a(
            container.class_name or "", "container"
        ):
            return _salad(parts, build, first, None)
        nouns = [container]
        if tool_phrase is not None:
            nouns.append(g.ground(tool_phrase, "object", "stir"))
        return _goal_clause(Intent.STIR, atoms("mixed", container), nouns)
    outcome = _salad(parts, build, first, container_phrase)
    if tool_phrase is not None:
        g.ground(tool_phrase, "object", "stir")
    return outcome


@builder("clean")
def build_clean(parts: Parts, build: Build) -> Outcome:
    """clean / wipe Y (with the sponge): ``(cleaned Y)``."""
    g = build.grounder
    groups = parts.groups()
    before = g.last_object
    surface = g.ground(groups[0][0], "location", "wipe")
    nouns = [surface]
    tool_phrase = _one_phrase(parts.after("WITH"))
    tool = g.ground(tool_phrase, "object", "wipe") if tool_phrase is not None else None
    if tool is not None:
        nouns.append(tool)
    elif before is not None and before.kind is NounKind.INSTANCE:
        tool = before  # "take the sponge and wipe the table"
    outcome = _goal_clause(Intent.CLEAN, atoms("cleaned", surface), nouns)
    outcome.as_command = (
        "wipe",
        {"r": build.robot, "h": None, "sponge": tool.symbol if tool else None, "l": surface.symbol},
    )
    return outcome


def _door_clause(parts: Parts, build: Build, opening: bool) -> Outcome:
    g = build.grounder
    door = build.door(g.ground(parts.groups()[0][0], "door"))
    intent = Intent.OPEN if opening else Intent.CLOSE
    outcome = _goal_clause(intent, atoms("open", door, negated=not opening), [door])
    outcome.as_command = (
        "open" if opening else "close",
        {"r": build.robot, "h": None, "d": door.symbol, "l": None},
    )
    return outcome


@builder("open")
def build_open(parts: Parts, build: Build) -> Outcome:
    """open Z: ``(open Z)`` (the door of Z when Z is a location with a door)."""
    return _door_clause(parts, build, True)


@builder("close")
def build_close(parts: Parts, build: Build) -> Outcome:
    """close Z: ``(not (open Z))``."""
    return _door_clause(parts, build, False)


# -- direct commands -------------------------------------------------------------------------


@builder("go")
def build_go(parts: Parts, build: Build) -> Outcome:
    """go to L: the ``move`` operator; the start location is the robot's current one."""
    g = build.grounder
    groups = parts.groups()
    if not groups:
        g.notes.append("'to me': the executive fills in the location of the person")
        return _command(build, "move", {"r": build.robot, "from": None, "to": None}, [])
    target = g.ground(groups[0][0], "location")
    return _command(build, "move", {"r": build.robot, "from": None, "to": target.symbol}, [target])


def _hand(build: Build, phrase: NounPhrase | None) -> tuple[str | None, list[GroundedNoun]]:
    if phrase is None:
        return None, []
    hand = build.grounder.ground(phrase, "hand")
    if hand.kind is not NounKind.INSTANCE or hand.symbol not in build.lexicon.robot_hands:
        raise build.not_understood(
            f"{hand.text!r} is not one of the robot's hands "
            f"({', '.join(build.lexicon.robot_hands) or 'none known'})",
            EXAMPLES["V_TAKE"],
        )
    return hand.symbol, [hand]


@builder("take")
def build_take(parts: Parts, build: Build) -> Outcome:
    """take / grasp X (with the left hand) (from L): the ``grasp`` operator."""
    g = build.grounder
    obj = g.ground(parts.groups()[0][0], "object")
    hand, hand_nouns = _hand(build, _one_phrase(parts.after("WITH", "IN")))
    source = _one_phrase(parts.after("FROM"))
    where = build.location(g.ground(source, "location")) if source is not None else None
    nouns = [obj, *hand_nouns, *([where] if where else [])]
    roles = {"r": build.robot, "h": hand, "o": obj.symbol, "l": where.symbol if where else None}
    return _command(build, "grasp", roles, [n for n in nouns if n is not None])


@builder("put_down")
def build_put_down(parts: Parts, build: Build) -> Outcome:
    """put down X: the ``place`` operator at the robot's current location."""
    obj = build.grounder.ground(parts.groups()[0][0], "object")
    return _command(build, "place", {"r": build.robot, "h": None, "o": obj.symbol, "l": None}, [obj])


@builder("handover")
def build_handover(parts: Parts, build: Build) -> Outcome:
    """hand over X (to me): the ``handover`` operator."""
    g = build.grounder
    groups = parts.groups()
    if groups:
        obj = g.ground(groups[0][0], "object")
    elif g.last_object is not None:
        obj = g.last_object
    else:
        raise build.not_understood("what to hand over was not said", EXAMPLES["V_HANDOVER"])
    roles = {
        "r": build.robot,
        "h": None,
        "o": obj.symbol,
        "human": build.lexicon.human,
        "hh": build.human_hand,
        "l": None,
    }
    return _command(build, "handover", roles, [obj])


# -- statements ------------------------------------------------------------------------------


@builder("tell_state")
def build_tell_state(parts: Parts, build: Build) -> Outcome:
    """the fridge is closed / the table is clean: a relation told by the person."""
    g = build.grounder
    state = parts.token("STATE")
    assert state is not None
    predicate, value = STATES[state.value]
    if parts.has("NOT"):
        value = not value
    phrase = parts.groups()[0][0]
    if predicate == "open":
        subject = build.door(g.ground(phrase, "door"))
    elif predicate == "mixed":
        subject = (
            g.ground_words("salad bowl", "container", "definite")
            if _is_salad(phrase)
            else g.ground(phrase, "container")
        )
    else:
        subject = g.ground(phrase, "location")
    if subject.kind is not NounKind.INSTANCE:
        raise build.not_understood(f"{subject.text!r} is not one thing memory knows", EXAMPLES["BE"])
    update = MemoryUpdate("relation", predicate=predicate, args=(subject.symbol,), value=value)
    return Outcome(update=update)


def _tell_location(parts: Parts, build: Build) -> Outcome:
    g = build.grounder
    groups = parts.groups()
    subject = g.ground(groups[0][0], "object")
    place = build.location(g.ground(groups[-1][0], "location"))
    if place.kind is not NounKind.INSTANCE:
        raise build.not_understood(f"{place.text!r} is not a place memory knows", EXAMPLES["BE"])
    if subject.kind in {NounKind.VARIABLE, NounKind.INSTANCES} and subject.candidates:
        subject_name, is_class = subject.class_name, True
    else:
        subject_name, is_class = subject.symbol, subject.kind in {NounKind.CLASS, NounKind.UNKNOWN}
    update = MemoryUpdate(
        "location",
        subject=subject_name,
        subject_is_class=is_class,
        location=place.symbol,
        value=not parts.has("NOT"),
    )
    return Outcome(update=update)


@builder("tell_location")
def build_tell_location(parts: Parts, build: Build) -> Outcome:
    """the corn is in the fridge: a location told by a person (human-feedback strategy input)."""
    return _tell_location(parts, build)


@builder("tell_location_find")
def build_tell_location_find(parts: Parts, build: Build) -> Outcome:
    """you can find the corn in the fridge."""
    return _tell_location(parts, build)


@builder("tell_location_there")
def build_tell_location_there(parts: Parts, build: Build) -> Outcome:
    """there is corn in the fridge."""
    return _tell_location(parts, build)


# -- answers and stop --------------------------------------------------------------------------


@builder("answer_yes")
def build_yes(parts: Parts, build: Build) -> Outcome:
    """yes / ok / sure."""
    return Outcome(answer=Answer("yes"))


@builder("answer_no")
def build_no(parts: Parts, build: Build) -> Outcome:
    """no / nope."""
    return Outcome(answer=Answer("no"))


@builder("answer_replace")
def build_replace(parts: Parts, build: Build) -> Outcome:
    """use the juice instead: a replacement the person proposes."""
    noun = build.grounder.ground(parts.groups()[0][0], "object")
    return Outcome(answer=Answer("replace", noun))


@builder("answer_choose")
def build_choose(parts: Parts, build: Build) -> Outcome:
    """A bare noun phrase: the answer to an open question ("the green one"), else a wish ("some juice")."""
    if build.pending is None:
        phrase = parts.groups()[0][0]
        if any(w.text != w.read for w in phrase.words) or (phrase.determiner is None and not phrase.pronoun):
            raise build.not_understood(
                "a noun alone is read as a wish only with 'a', 'some' or 'the' and no misspelling",
                EXAMPLES["WANT"],
            )
        outcome = _bring(parts, build)
        if any(n.kind is NounKind.UNKNOWN for n in build.grounder.nouns):
            raise build.not_understood(
                "a noun alone is read as a wish only when memory or the ontology knows it", EXAMPLES["WANT"]
            )
        outcome.rule = "bring"
        return outcome
    noun = build.grounder.ground(parts.groups()[0][0], "any")
    return Outcome(answer=Answer("choose", noun))


@builder("stop")
def build_stop(parts: Parts, build: Build) -> Outcome:
    """stop / halt / cancel."""
    return Outcome(stop=True)
