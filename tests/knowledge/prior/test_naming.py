"""Synset ids to class names: PDDL-safe, deterministic, unique, documented collision rule."""

from __future__ import annotations

import random

import pytest
from hypothesis import given
from hypothesis import strategies as st

from knowledge.prior.errors import TaxonomyError
from knowledge.prior.naming import NAME_PATTERN, PDDL_RESERVED, assign_names, lemma, mangle, sense_number

LEMMA_CHARS = "abcxyz019_-'. "
lemmas = st.text(alphabet=LEMMA_CHARS, min_size=1, max_size=12)
synset_ids = st.builds(lambda lem, s: f"{lem}.n.{s:02d}", lemmas, st.integers(min_value=1, max_value=30))


def test_examples() -> None:
    assert mangle("water_glass.n.02") == "water_glass"
    assert mangle("bottle__of__milk.n.01") == "bottle_of_milk"
    assert mangle("low-fat_milk.n.01") == "low_fat_milk"
    assert mangle("7-up.n.01") == "c_7_up"
    assert lemma("water_glass.n.02") == "water_glass"
    assert sense_number("plate.n.14") == 14


@given(st.text(max_size=40))
def test_mangle_is_pddl_safe_and_idempotent(text: str) -> None:
    name = mangle(text)
    assert NAME_PATTERN.match(name)
    assert "__" not in name and not name.endswith("_")
    assert mangle(name) == name


@given(st.lists(synset_ids, max_size=40), st.randoms(use_true_random=False))
def test_assignment_is_unique_safe_and_order_independent(ids: list[str], rnd: random.Random) -> None:
    names = assign_names(ids)
    assert set(names) == set(ids)
    assert len(set(names.values())) == len(names)
    assert all(NAME_PATTERN.match(n) for n in names.values())
    assert not set(names.values()) & PDDL_RESERVED
    shuffled = list(ids)
    rnd.shuffle(shuffled)
    assert assign_names(shuffled) == names


@given(st.lists(synset_ids, min_size=1, max_size=40))
def test_lowest_sense_number_keeps_the_plain_name(ids: list[str]) -> None:
    names = assign_names(ids)
    by_base: dict[str, list[str]] = {}
    for s in set(ids):
        by_base.setdefault(mangle(s), []).append(s)
    for base, group in by_base.items():
        winner = min(group, key=lambda s: (sense_number(s), s))
        assert names[winner] == base
        for other in set(group) - {winner}:
            assert names[other].startswith(f"{base}_n{sense_number(other)}")


def test_collision_rule() -> None:
    names = assign_names(["plate.n.14", "plate.n.04", "plate.n.02"])
    assert names == {"plate.n.02": "plate", "plate.n.04": "plate_n4", "plate.n.14": "plate_n14"}
    bound = assign_names(["plate.n.14", "plate.n.04", "plate.n.02"], bindings={"plate.n.04": "plate"})
    assert bound == {"plate.n.02": "plate_n2", "plate.n.04": "plate", "plate.n.14": "plate_n14"}
    reserved = assign_names(["agent.n.01", "agent.n.03"], reserved={"agent"})
    assert reserved == {"agent.n.01": "agent_n1", "agent.n.03": "agent_n3"}
    keyword = assign_names(["object.n.01", "either.n.01"])
    assert keyword == {"object.n.01": "object_n1", "either.n.01": "either_n1"}


def test_suffix_never_takes_a_plain_name() -> None:
    names = assign_names(["a.n.01", "a.n.02", "a_n2.n.01"])
    assert names["a_n2.n.01"] == "a_n2"
    assert names["a.n.02"] == "a_n2_2"


def test_bad_bindings() -> None:
    with pytest.raises(TaxonomyError, match="Plate"):
        assign_names(["plate.n.04"], bindings={"plate.n.04": "Plate"})
    with pytest.raises(TaxonomyError, match="PDDL keyword"):
        assign_names(["object.n.01"], bindings={"object.n.01": "object"})
    with pytest.raises(TaxonomyError, match="already bound"):
        assign_names(["plate.n.04", "dish.n.01"], bindings={"plate.n.04": "plate", "dish.n.01": "plate"})


@pytest.mark.parametrize(
    ("name", "words"),
    [
        ("can_of_corn", ("corn",)),
        ("cooking_oil_bottle", ("cooking_oil",)),
        ("salt_shaker", ("salt",)),
        ("bottle_of_olive_oil", ("olive_oil",)),
        ("cup", ()),
        ("canteen", ()),
        ("bottle", ()),
    ],
)
def test_package_names_say_what_they_hold(name: str, words: tuple[str, ...]) -> None:
    from knowledge.prior.naming import package_content_words

    assert package_content_words(name) == words


@given(st.from_regex(NAME_PATTERN, fullmatch=True))
def test_spoken_names_have_no_underscores_and_keep_their_words(name: str) -> None:
    from knowledge.prior.naming import spoken

    said = spoken(name)
    assert "_" not in said and said.split() == [w for w in name.split("_") if w]
