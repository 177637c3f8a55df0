"""The words the robot can ground: ontology classes and the entities memory holds.

A :class:`Lexicon` is built once per memory state from two kinds of source, each seen
through a small Protocol so that tests can hand-build one:

* an ontology (:class:`OntologyLike`, satisfied by :class:`knowledge.prior.Ontology`):
  every class name, label and synonym becomes a phrase that names the class; a label of
  the form "can of corn" also names the class weakly under its content word ("corn");
* the entities of memory: object instances and agents of a working-memory snapshot
  (:class:`SnapshotLike`), plus the locations of the navigation graph and the doors.
  An entity's name is a phrase for it (``green_cup``: "green cup"), its last word is a
  head noun ("cup"), its other words are modifiers that pick it ("green").

Phrases are keyed by their words joined with ``_`` after lower-casing, so "place setting",
"place-setting" and ``place_setting`` are one key.
"""

from __future__ import annotations

import logging
import re
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Protocol

from executive.language.errors import LexiconError
from executive.language.fuzzy import Speller
from executive.language.vocabulary import ADJECTIVES, NUMBERS, ORDINALS, PHRASES, VERBS, WORDS

if TYPE_CHECKING:
    from knowledge.memory import RobotMemory

__all__ = [
    "AgentLike",
    "DoorInfo",
    "Entity",
    "Lexicon",
    "LocationInfo",
    "ObjectLike",
    "OntologyLike",
    "SnapshotLike",
    "phrase_key",
]

logger = logging.getLogger(__name__)


class OntologyLike(Protocol):
    """What the lexicon reads from an ontology (:class:`knowledge.prior.Ontology` has it)."""

    def class_names(self) -> frozenset[str]: ...
    def labels(self, name: str) -> tuple[str, ...]: ...
    def synonyms(self, name: str) -> tuple[str, ...]: ...
    def ancestors(self, name: str) -> tuple[str, ...]: ...
    def has_class(self, name: str) -> bool: ...


class ObjectLike(Protocol):
    """An object instance: only its class is read."""

    @property
    def class_name(self) -> str: ...


class AgentLike(Protocol):
    """An agent instance: its kind (``robot`` / ``human``) and its hands."""

    @property
    def kind(self) -> str: ...
    @property
    def hands(self) -> tuple[str, ...]: ...


class SnapshotLike(Protocol):
    """What the lexicon reads from a working-memory snapshot."""

    @property
    def objects(self) -> Mapping[str, ObjectLike]: ...
    @property
    def agents(self) -> Mapping[str, AgentLike]: ...


@dataclass(frozen=True)
class LocationInfo:
    """A location of the navigation graph.

    ``placeable`` is False for a landmark without a placement region (the fridge: things
    go on its shelf, not on it); ``part_of`` names the enclosing location, ``landmark``
    the landmark a placement is reached from.
    """

    name: str
    class_name: str
    placeable: bool = True
    part_of: str | None = None
    landmark: str | None = None  #: where the robot stands to reach it (placements only)


@dataclass(frozen=True)
class DoorInfo:
    """A door and the location it belongs to (``fridge_door`` of ``fridge``)."""

    name: str
    of: str


@dataclass(frozen=True)
class Entity:
    """One thing memory knows by name.

    ``kind`` is ``object``, ``location``, ``door``, ``agent`` or ``hand``; ``lineage`` is
    the class followed by its ancestors, nearest first.
    """

    name: str
    class_name: str
    kind: str
    tokens: tuple[str, ...]
    lineage: tuple[str, ...]
    placeable: bool = False
    part_of: str | None = None
    door_of: str | None = None
    owner: str | None = None
    landmark: str | None = None

    @property
    def head(self) -> str:
        """The last word of the name that is not a number (``plate_1`` -> ``plate``)."""
        for token in reversed(self.tokens):
            if not token.isdigit():
                return token
        return self.tokens[-1]

    @property
    def modifiers(self) -> tuple[str, ...]:
        """Every other word of the name (``green`` of ``green_cup``, ``1`` of ``plate_1``)."""
        head = self.head
        return tuple(t for t in self.tokens if t != head)


_KEY_RE = re.compile(r"[^a-z0-9]+")


def phrase_key(text: str) -> str:
    """The lookup key of a phrase: lower case, words joined by ``_``."""
    return _KEY_RE.sub("_", text.lower()).strip("_")


@dataclass
class Lexicon:
    """Phrases for classes and entities, built from an ontology and memory's entities.

    Build with :meth:`build` (any sources fitting the Protocols) or :meth:`from_memory`.
    """

    entities: dict[str, Entity]
    class_phrases: dict[str, tuple[str, ...]]
    weak_class_phrases: dict[str, tuple[str, ...]]
    lineages: dict[str, tuple[str, ...]]
    operators: dict[str, tuple[tuple[str, str], ...]]
    speller: Speller
    robot: str | None = None
    human: str | None = None
    human_hand: str | None = None
    robot_hands: tuple[str, ...] = ()
    by_head: dict[str, tuple[str, ...]] = field(default_factory=dict)
    modifiers: frozenset[str] = frozenset()
    class_words: frozenset[str] = frozenset()
    ontology: OntologyLike | None = field(default=None, repr=False, compare=False)

    # -- construction -----------------------------------------------------------------

    @classmethod
    def build(
        cls,
        ontology: OntologyLike,
        snapshot: SnapshotLike,
        locations: Iterable[LocationInfo] = (),
        doors: Iterable[DoorInfo] = (),
        operators: Mapping[str, Sequence[tuple[str, str]]] | None = None,
    ) -> Lexicon:
        """Build the lexicon.

        Args:
            ontology: the class taxonomy with labels and synonyms.
            snapshot: object instances and agents.
            locations: the navigation graph's locations.
            doors: doors and the location each belongs to.
            operators: operator name -> ``(parameter, type)`` list (direct commands).

        Raises:
            LexiconError: an entity's class is not in the ontology.
        """
        class_phrases: dict[str, list[str]] = {}
        weak: dict[str, list[str]] = {}
        for name in sorted(ontology.class_names()):
            keys = {name, *(phrase_key(x) for x in ontology.labels(name))}
            keys |= {phrase_key(x) for x in ontology.synonyms(name)}
            for key in keys:
                if not key:
                    continue
                class_phrases.setdefault(key, []).append(name)
                if "_of_" in key:
                    weak.setdefault(key.rsplit("_of_", 1)[1], []).append(name)
        lineages: dict[str, tuple[str, ...]] = {}

        def lineage(class_name: str, what: str) -> tuple[str, ...]:
            if class_name not in lineages:
                if not ontology.has_class(class_name):
                    raise LexiconError(f"{what} has class {class_name!r}, which the ontology does not know")
                lineages[class_name] = (class_name, *ontology.ancestors(class_name))
            return lineages[class_name]

        entities: dict[str, Entity] = {}

        def add(entity: Entity) -> None:
            entities.setdefault(entity.name, entity)

        for name, obj in sorted(snapshot.objects.items()):
            add(
                Entity(
                    name, obj.class_name, "object", _tokens(name), lineage(obj.class_name, f"object {name!r}")
                )
            )
        robot = human = human_hand = None
        robot_hands: tuple[str, ...] = ()
        for name, agent in sorted(snapshot.agents.items()):
            agent_class = agent.kind if ontology.has_class(agent.kind) else "agent"
            agent_lineage = (
                lineage(agent_class, f"agent {name!r}") if ontology.has_class(agent_class) else (agent_class,)
            )
            add(Entity(name, agent_class, "agent", _tokens(name), agent_lineage))
            hand_lineage = lineage("hand", "hand") if ontology.has_class("hand") else ("hand",)
            for hand in agent.hands:
                add(Entity(hand, "hand", "hand", _tokens(hand), hand_lineage, owner=name))
            if agent.kind == "robot" and robot is None:
                robot, robot_hands = name, tuple(agent.hands)
            elif agent.kind == "human" and human is None:
                human, human_hand = name, (agent.hands[0] if agent.hands else None)
        for loc in locations:
            add(
                Entity(
                    loc.name,
                    loc.class_name,
                    "location",
                    _tokens(loc.name),
                    lineage(loc.class_name, f"location {loc.name!r}"),
                    placeable=loc.placeable,
                    part_of=loc.part_of,
                    landmark=loc.landmark,
                )
            )
        for door in doors:
            door_lineage = lineage("door", "door") if ontology.has_class("door") else ("door",)
            add(Entity(door.name, "door", "door", _tokens(door.name), door_lineage, door_of=door.of))
        by_head: dict[str, list[str]] = {}
        modifiers: set[str] = set()
        for entity in entities.values():
            by_head.setdefault(entity.head, []).append(entity.name)
            modifiers |= {m for m in entity.modifiers if not m.isdigit()}
        class_words = {w for key in class_phrases for w in key.split("_") if w.isalpha()}
        names = {t for e in entities.values() for t in e.tokens if t.isalpha()}
        closed = (
            set(VERBS)
            | set(WORDS)
            | {w for p in PHRASES for w in p}
            | ADJECTIVES
            | set(NUMBERS)
            | set(ORDINALS)
        )
        ops = {
            name: tuple((p.lstrip("?"), t) for p, t in params) for name, params in (operators or {}).items()
        }
        lexicon = cls(
            entities=entities,
            class_phrases={k: tuple(v) for k, v in class_phrases.items()},
            weak_class_phrases={k: tuple(v) for k, v in weak.items() if k not in class_phrases},
            lineages=lineages,
            operators=ops,
            speller=Speller(names, closed, class_words),
            robot=robot,
            human=human,
            human_hand=human_hand,
            robot_hands=robot_hands,
            by_head={k: tuple(sorted(v)) for k, v in by_head.items()},
            modifiers=frozenset(modifiers),
            class_words=frozenset(class_words),
            ontology=ontology,
        )
        logger.debug("lexicon: %d entities, %d class phrases", len(entities), len(class_phrases))
        return lexicon

    @classmethod
    def from_memory(cls, memory: RobotMemory, snapshot: SnapshotLike | None = None) -> Lexicon:
        """The lexicon of a robot memory: its ontology, instances, locations, doors and operators.

        ``snapshot`` replaces the working memory's instances (the benchmark adds objects this way).
        """
        nav = memory.prior.navigation
        locations = [
            LocationInfo(
                n.name,
                n.location_class,
                placeable=n.region is not None,
                part_of=n.parent_location,
                landmark=n.landmark if n.node_type == "placement" else None,
            )
            for n in nav.nodes()
        ]
        doors = [DoorInfo(d.name, d.of) for d in memory.scenario.world.doors]
        operators = {
            op.name: tuple((p.name, p.type) for p in op.parameters) for op in memory.longterm.operators()
        }
        if snapshot is None:
            snapshot = memory.working.snapshot()
        return cls.build(memory.prior.ontology, snapshot, locations, doors, operators)

    # -- lookups ----------------------------------------------------------------------

    def lineage(self, class_name: str) -> tuple[str, ...]:
        """``class_name`` and its ancestors, nearest first (unknown class: just itself)."""
        found = self.lineages.get(class_name)
        if found is None:
            onto = self.ontology
            found = (
                (class_name, *onto.ancestors(class_name))
                if onto and onto.has_class(class_name)
                else (class_name,)
            )
            self.lineages[class_name] = found
        return found

    def is_a(self, class_name: str, ancestor: str) -> bool:
        """True when ``class_name`` is ``ancestor`` or descends from it."""
        return ancestor in self.lineage(class_name)

    def classes_for(self, key: str) -> tuple[str, ...]:
        """Classes a phrase names, strong matches (name, label, synonym) first, else weak ones."""
        return self.class_phrases.get(key) or self.weak_class_phrases.get(key, ())

    def entities_for(self, key: str) -> tuple[Entity, ...]:
        """Entities a phrase names: by full name, else by head noun, else by class."""
        exact = self.entities.get(key)
        if exact is not None:
            return (exact,)
        heads = self.by_head.get(key)
        if heads:
            return tuple(self.entities[n] for n in heads)
        classes = self.classes_for(key)
        if not classes:
            return ()
        return tuple(e for e in self.entities.values() if any(c in e.lineage for c in classes))

    def knows_phrase(self, key: str) -> bool:
        """True when ``key`` names an entity or a class."""
        return key in self.entities or key in self.by_head or bool(self.classes_for(key))

    def door_of(self, location: str) -> str | None:
        """The door belonging to ``location`` (``fridge`` -> ``fridge_door``), or None."""
        for entity in self.entities.values():
            if entity.kind == "door" and entity.door_of == location:
                return entity.name
        return None

    def placement_in(self, location: str) -> str:
        """Where things put "in"/"on" ``location`` go: itself, or its only placeable part.

        The fridge is a landmark without a surface; its one placement region (the one that
        is part of it or reached from it) is the shelf.
        """
        entity = self.entities.get(location)
        if entity is None or entity.kind != "location" or entity.placeable:
            return location
        parts = [
            e.name
            for e in self.entities.values()
            if e.kind == "location" and e.placeable and location in (e.part_of, e.landmark)
        ]
        return parts[0] if len(parts) == 1 else location

    def common_class(self, entities: Sequence[Entity], preferred: Sequence[str] = ()) -> str:
        """The most specific class all ``entities`` belong to (a variable's type).

        A class from ``preferred`` (the classes the person's words named) wins when it
        covers them all.
        """
        for c in preferred:
            if all(c in e.lineage for e in entities):
                return c
        first = entities[0].lineage
        for c in first:
            if all(c in e.lineage for e in entities[1:]):
                return c
        return "object"


def _tokens(name: str) -> tuple[str, ...]:
    return tuple(t for t in phrase_key(name).split("_") if t)
