"""``taskexec sim render --video`` takes what it moves from the scenario, or from its flags."""

from __future__ import annotations

import argparse

import pytest

from executive.commands.sim import _showcase
from executive.errors import UsageError
from knowledge.scenario import load_scenario


def _args(**given: str | None) -> argparse.Namespace:
    return argparse.Namespace(
        video_object=given.get("video_object"),
        video_to=given.get("video_to"),
        video_hand=given.get("video_hand"),
    )


def test_the_dinner_shows_the_first_object_of_the_robots_surface_going_to_a_place_setting() -> None:
    assert _showcase(load_scenario("dinner"), _args()) == (
        "green_cup",
        "left_hand",
        "sideboard",
        "placesetting_1",
    )


def test_flags_choose_another_object_place_and_hand() -> None:
    got = _showcase(
        load_scenario("dinner"), _args(video_object="blue_cup", video_to="sideboard", video_hand="right_hand")
    )
    assert got == ("blue_cup", "right_hand", "counter", "sideboard")


@pytest.mark.parametrize(
    ("flag", "value", "named"),
    [
        ("video_object", "purple_cup", "green_cup"),
        ("video_to", "roof", "dining_table"),
        ("video_hand", "tail", "left_hand"),
    ],
)
def test_a_name_the_scenario_lacks_is_refused_with_the_valid_ones(flag: str, value: str, named: str) -> None:
    with pytest.raises(UsageError, match=named) as info:
        _showcase(load_scenario("dinner"), _args(**{flag: value}))
    assert value in str(info.value)
