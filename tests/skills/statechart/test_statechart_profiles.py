"""Profiles: defaults resolve from the selected profile up to the root, then the chart."""

from __future__ import annotations

import pytest

from skills.statechart.builder import ChartBuilder, param
from skills.statechart.errors import ProfileError
from skills.statechart.interpreter import Interpreter
from skills.statechart.profiles import Profile, ProfileTree


def tree() -> ProfileTree:
    return ProfileTree(
        [
            Profile(
                "root", None, {"Move": {"speed": 0.1, "accel": 1.0, "tol": 0.05}}, {"platform": "Generic"}
            ),
            Profile("armar", "root", {"Move": {"speed": 0.3, "accel": 2.0}}, {"platform": "Armar3Platform"}),
            Profile("simulation", "armar", {"Move": {"speed": 0.9}}, {"sim": True}),
        ]
    )


def chart():  # type: ignore[no-untyped-def]
    b = ChartBuilder("P")
    b.state("P").substate("M", "Move").initial("M")
    b.state(
        "Move",
        inputs=[
            param("speed", "float", default=0.0),
            param("accel", "float", default=0.0),
            param("tol", "float", default=0.0),
            param("name", "str", default="move"),
        ],
    )
    return b.build()


@pytest.mark.parametrize(
    ("profile", "expected"),
    [
        ("simulation", {"speed": 0.9, "accel": 2.0, "tol": 0.05, "name": "move"}),
        ("armar", {"speed": 0.3, "accel": 2.0, "tol": 0.05, "name": "move"}),
        ("root", {"speed": 0.1, "accel": 1.0, "tol": 0.05, "name": "move"}),
    ],
)
def test_defaults_resolve_from_the_selected_profile_up_to_the_root_then_the_chart(
    profile: str, expected: dict
) -> None:
    it = Interpreter(chart(), profiles=tree(), profile=profile).start()
    assert dict(it.snapshot().get("P/M").inputs) == expected


def test_group_configuration_merges_along_the_chain() -> None:
    assert tree().config("simulation") == {"platform": "Armar3Platform", "sim": True}
    assert [p.name for p in tree().chain("simulation")] == ["simulation", "armar", "root"]


def test_profile_values_of_the_wrong_type_or_for_unknown_parameters_are_rejected() -> None:
    bad = ProfileTree([Profile("root", None, {"Move": {"speed": "fast"}})])
    with pytest.raises(ProfileError, match="not a float"):
        Interpreter(chart(), profiles=bad)
    unknown = ProfileTree([Profile("root", None, {"Move": {"sped": 1.0}})])
    with pytest.raises(ProfileError, match="sped"):
        Interpreter(chart(), profiles=unknown)


def test_broken_trees_are_rejected() -> None:
    with pytest.raises(ProfileError, match="exactly one root"):
        ProfileTree([Profile("a"), Profile("b")])
    with pytest.raises(ProfileError, match="does not exist"):
        ProfileTree([Profile("root"), Profile("x", "nope")])
