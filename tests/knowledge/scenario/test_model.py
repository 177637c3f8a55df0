"""The loaded scenario's queries: what a location offers objects to rest on."""

from __future__ import annotations

import pytest

from knowledge.errors import NoSurface
from knowledge.scenario import load_scenario


def test_a_location_without_a_surface_is_named_with_the_ones_that_have_one() -> None:
    scenario = load_scenario("dinner")
    assert scenario.support_height("counter") > 0
    with pytest.raises(NoSurface, match=r"'fridge' has no surface.*counter, dining_table") as caught:
        scenario.support_height("fridge")
    assert caught.value.location == "fridge"
