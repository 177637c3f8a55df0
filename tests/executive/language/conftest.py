"""Fixtures of the language tests: a small hand-built lexicon, and the dinner scenario's.

The small lexicon makes the unit tests independent of the bddl taxonomy: a few classes
with labels and synonyms, a few instances, two place settings, a fridge with its door.
The dinner lexicon is built from the real memory (``RobotMemory.open`` on the dinner
scenario, once per test session, on a copy of the session's prior-knowledge store).
"""

from __future__ import annotations

import shutil
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pytest

from executive.language import DoorInfo, Lexicon, LocationInfo

#: class -> (parents, labels, synonyms)
SMALL_TAXONOMY: dict[str, tuple[tuple[str, ...], tuple[str, ...], tuple[str, ...]]] = {
    "entity": ((), (), ()),
    "physical_entity": (("entity",), (), ()),
    "graspable": (("physical_entity",), ("graspable object",), ()),
    "container": (("physical_entity",), (), ()),
    "ingredient": (("physical_entity",), (), ()),
    "beverage": (("ingredient",), ("drink",), ()),
    "food": (("physical_entity",), (), ()),
    "cup": (("graspable", "container"), ("cup",), ("mug",)),
    "plate": (("graspable", "container"), ("plate",), ("dish",)),
    "bowl": (("graspable", "container"), ("bowl",), ("salad_bowl",)),
    "carton_of_juice": (("graspable", "container"), ("carton of juice",), ("juice_carton",)),
    "juice": (("beverage",), ("juice",), ()),
    "soda": (("beverage",), ("soda",), ("pop",)),
    "can_of_corn": (("graspable", "container"), ("can of corn",), ("corn",)),
    "corn": (("ingredient", "food"), ("corn",), ()),
    "sponge": (("graspable",), ("sponge",), ()),
    "location": (("physical_entity",), ("location",), ("place",)),
    "table": (("location",), ("table",), ()),
    "placesetting": (("location",), ("place setting",), ("setting",)),
    "refrigerator": (("location", "container"), ("refrigerator",), ("fridge",)),
    "fridge_interior": (("location",), ("fridge interior",), ()),
    "door": (("physical_entity",), ("door",), ()),
    "agent": (("physical_entity",), (), ()),
    "robot": (("agent",), (), ()),
    "human": (("agent",), (), ("person",)),
    "hand": (("physical_entity",), ("hand",), ("gripper",)),
}


class SmallOntology:
    """A real (if tiny) implementation of the lexicon's ontology Protocol."""

    def __init__(self, taxonomy: dict[str, tuple[tuple[str, ...], tuple[str, ...], tuple[str, ...]]]) -> None:
        self._taxonomy = taxonomy

    def class_names(self) -> frozenset[str]:
        return frozenset(self._taxonomy)

    def has_class(self, name: str) -> bool:
        return name in self._taxonomy

    def labels(self, name: str) -> tuple[str, ...]:
        return self._taxonomy[name][1]

    def synonyms(self, name: str) -> tuple[str, ...]:
        return self._taxonomy[name][2]

    def ancestors(self, name: str) -> tuple[str, ...]:
        out: list[str] = []
        frontier = list(self._taxonomy[name][0])
        while frontier:
            nxt = frontier.pop(0)
            if nxt not in out:
                out.append(nxt)
                frontier.extend(self._taxonomy[nxt][0])
        return tuple(out)


@dataclass(frozen=True)
class _Obj:
    class_name: str


@dataclass(frozen=True)
class _Agent:
    kind: str
    hands: tuple[str, ...]


@dataclass(frozen=True)
class SmallSnapshot:
    objects: dict[str, Any] = field(default_factory=dict)
    agents: dict[str, Any] = field(default_factory=dict)


SMALL_OPERATORS = {
    "move": (("?r", "robot"), ("?from", "location"), ("?to", "location")),
    "grasp": (("?r", "robot"), ("?h", "hand"), ("?o", "graspable"), ("?l", "location")),
    "place": (("?r", "robot"), ("?h", "hand"), ("?o", "graspable"), ("?l", "location")),
    "open": (("?r", "robot"), ("?h", "hand"), ("?d", "door"), ("?l", "location")),
    "close": (("?r", "robot"), ("?h", "hand"), ("?d", "door"), ("?l", "location")),
    "handover": (
        ("?r", "robot"),
        ("?h", "hand"),
        ("?o", "graspable"),
        ("?human", "human"),
        ("?hh", "hand"),
        ("?l", "location"),
    ),
}


def build_small_lexicon(objects: dict[str, str] | None = None) -> Lexicon:
    """The small lexicon; ``objects`` (name -> class) replaces the default instances."""
    objects = (
        objects
        if objects is not None
        else {
            "red_cup": "cup",
            "green_cup": "cup",
            "blue_cup": "cup",
            "plate_1": "plate",
            "plate_2": "plate",
            "salad_bowl": "bowl",
            "juice": "carton_of_juice",
            "sponge": "sponge",
        }
    )
    snapshot = SmallSnapshot(
        objects={n: _Obj(c) for n, c in objects.items()},
        agents={
            "robot": _Agent("robot", ("left_hand", "right_hand")),
            "human": _Agent("human", ("human_hand",)),
        },
    )
    locations = [
        LocationInfo("fridge", "refrigerator", placeable=False),
        LocationInfo("fridge_shelf", "fridge_interior", part_of="fridge", landmark="fridge"),
        LocationInfo("dining_table", "table"),
        LocationInfo("placesetting_1", "placesetting", part_of="dining_table", landmark="dining_table"),
        LocationInfo("placesetting_2", "placesetting", part_of="dining_table", landmark="dining_table"),
    ]
    return Lexicon.build(
        SmallOntology(SMALL_TAXONOMY),
        snapshot,
        locations,
        [DoorInfo("fridge_door", "fridge")],
        SMALL_OPERATORS,
    )


@pytest.fixture(scope="session")
def small_lexicon() -> Lexicon:
    """The hand-built lexicon (do not modify)."""
    return build_small_lexicon()


@pytest.fixture(scope="session")
def language_memory(prior_store: Path, tmp_path_factory: pytest.TempPathFactory) -> Iterator[Any]:
    """The robot memory of the dinner scenario, opened once for the language tests."""
    from knowledge.memory import RobotMemory
    from knowledge.prior.paths import PRIOR_STORE_NAME
    from knowledge.scenario import load_scenario

    home = tmp_path_factory.mktemp("language-memory")
    shutil.copy2(prior_store / PRIOR_STORE_NAME, home / PRIOR_STORE_NAME)
    memory = RobotMemory.open(home, load_scenario("dinner"))
    yield memory
    memory.close()


@pytest.fixture(scope="session")
def dinner_lexicon(language_memory: Any) -> Lexicon:
    """The lexicon of the dinner scenario's memory (do not modify)."""
    return Lexicon.from_memory(language_memory)
