"""The composite requests' words come from tasks.yaml, and a damaged file says which field."""

from __future__ import annotations

import pytest

from executive.language.errors import LexiconError
from executive.language.tasks import TASKS, load_tasks


def test_the_shipped_tasks() -> None:
    assert TASKS.set_table.setting == "placesetting"
    assert TASKS.set_table.items == (("cup", "drink"), ("plate", "eat"))
    assert (TASKS.salad.container, TASKS.salad.word) == ("salad bowl", "salad")


def test_other_words_make_other_tasks() -> None:
    tasks = load_tasks(
        "set_table:\n  setting: cover\n  items:\n    - {word: mug, affordance: drink}\n"
        "salad:\n  container: mixing bowl\n  word: mix\n"
    )
    assert tasks.set_table.items == (("mug", "drink"),) and tasks.salad.container == "mixing bowl"


@pytest.mark.parametrize(
    ("text", "field"),
    [
        ("salad: {container: bowl, word: salad}\n", "set_table"),
        ("set_table: {setting: s, items: []}\nsalad: {container: b, word: w}\n", "set_table.items"),
        (
            "set_table: {setting: s, items: [{word: cup}]}\nsalad: {container: b, word: w}\n",
            "items[0].affordance",
        ),
        (
            "set_table: {setting: '', items: [{word: c, affordance: d}]}\nsalad: {container: b, word: w}\n",
            "setting",
        ),
        ("set_table: {setting: s, items: [{word: c, affordance: d}]}\nsalad: {container: b}\n", "salad.word"),
        ("set_table: [\n", "tasks.yaml"),
    ],
)
def test_a_damaged_tasks_file_names_the_field(text: str, field: str) -> None:
    with pytest.raises(LexiconError, match=field.replace("[", r"\[").replace("]", r"\]")):
        load_tasks(text)
