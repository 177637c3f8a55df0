"""What the composite requests mean, read from ``tasks.yaml``: the words of a table's
setting and its items, and of a salad's container. Request builders
(:mod:`executive.language.intents`) ground these words in the lexicon like any other, so
a kitchen with other words changes the data file, not the code.
"""

from __future__ import annotations

from dataclasses import dataclass
from importlib import resources
from typing import Any

from executive.language.errors import LexiconError
from knowledge.prior.yaml_loading import describe_yaml_error, safe_load_unique

__all__ = ["TASKS", "SaladTask", "TableTask", "Tasks", "load_tasks"]


@dataclass(frozen=True)
class TableTask:
    """Setting the table: the class of a place setting, and (word, affordance) per item on it."""

    setting: str
    items: tuple[tuple[str, str], ...]


@dataclass(frozen=True)
class SaladTask:
    """Making a salad: the words of its container, and the word that means the salad."""

    container: str
    word: str


@dataclass(frozen=True)
class Tasks:
    set_table: TableTask
    salad: SaladTask


def _text(data: Any, where: str) -> str:
    if not isinstance(data, str) or not data.strip():
        raise LexiconError(f"tasks.yaml: {where} must be a non-empty text, got {data!r}")
    return data.strip()


def load_tasks(text: str) -> Tasks:
    """The tasks of a ``tasks.yaml`` text; LexiconError naming the field that is wrong."""
    import yaml

    try:
        data = safe_load_unique(text)
    except yaml.YAMLError as exc:
        raise LexiconError(f"tasks.yaml: {describe_yaml_error(exc)}") from None
    if (
        not isinstance(data, dict)
        or not isinstance(data.get("set_table"), dict)
        or not isinstance(data.get("salad"), dict)
    ):
        raise LexiconError("tasks.yaml: needs the mappings set_table and salad")
    table, salad = data["set_table"], data["salad"]
    raw_items = table.get("items")
    if not isinstance(raw_items, list) or not raw_items:
        raise LexiconError("tasks.yaml: set_table.items must be a non-empty list")
    items = []
    for i, item in enumerate(raw_items):
        if not isinstance(item, dict):
            raise LexiconError(f"tasks.yaml: set_table.items[{i}] must be a mapping with word and affordance")
        items.append(
            (
                _text(item.get("word"), f"set_table.items[{i}].word"),
                _text(item.get("affordance"), f"set_table.items[{i}].affordance"),
            )
        )
    return Tasks(
        TableTask(_text(table.get("setting"), "set_table.setting"), tuple(items)),
        SaladTask(_text(salad.get("container"), "salad.container"), _text(salad.get("word"), "salad.word")),
    )


#: The shipped tasks.
TASKS = load_tasks((resources.files("executive.language") / "tasks.yaml").read_text(encoding="utf-8"))
