"""Predicate providers on the real dinner memory, and their registry."""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

import numpy as np
import pytest

from domains.errors import DomainError, MissingProvider
from domains.generate import build_model, inputs_from_memory
from domains.providers import (
    PredicateSignature,
    ProviderConfig,
    ProviderContext,
    ProviderRegistry,
    SceneInfo,
    content_class,
    default_registry,
)
from domains.providers.standard import ObjectAtProvider
from knowledge.geometry import Pose


def facts(memory: Any, name: str, scene: SceneInfo | None = None) -> set[tuple[str, ...]]:
    inputs = inputs_from_memory(memory)
    ctx = ProviderContext(inputs.snapshot, inputs.prior, ProviderConfig(), scene or inputs.scene)
    return set(default_registry().get(name).facts(ctx))


def test_robot_at_its_landmark_only(dinner_memory: Any) -> None:
    assert facts(dinner_memory, "robotAt") == {("robot", "sideboard")}


def test_object_at_most_specific_region(dinner_memory: Any) -> None:
    at = dict(facts(dinner_memory, "objectAt"))
    assert at["red_cup"] == "sideboard"
    assert at["salad_bowl"] == "counter"
    assert at["juice"] == "fridge_shelf"
    w = dinner_memory.working
    w.localize("plate_1", Pose.make((0.2, -0.8, 0.8), (1.0, 0.0, 0.0, 0.0)), 1.0, w.time + 1.0)
    assert dict(facts(dinner_memory, "objectAt"))["plate_1"] == "placesetting_1"


def test_in_hand_and_hand_empty_follow_attachment(dinner_memory: Any) -> None:
    assert facts(dinner_memory, "inHand") == set()
    assert facts(dinner_memory, "handEmpty") == {("left_hand",), ("right_hand",), ("human_hand",)}
    w = dinner_memory.working
    w.attach("red_cup", "left_hand", w.time + 1.0)
    assert facts(dinner_memory, "inHand") == {("red_cup", "left_hand")}
    assert ("left_hand",) not in facts(dinner_memory, "handEmpty")
    assert "red_cup" not in dict(facts(dinner_memory, "objectAt"))


def test_graspable_needs_a_grasp_for_the_hand_side(dinner_memory: Any) -> None:
    got = facts(dinner_memory, "graspable")
    assert ("salad_bowl", "left_hand") in got and ("salad_bowl", "right_hand") in got
    assert not any(h == "human_hand" for _, h in got)
    models = dinner_memory.prior.object_models
    for obj, hand in got:
        cls = dinner_memory.working.object(obj).class_name
        assert models.grasp(cls, hand.split("_")[0]) is not None


def test_the_dinner_plates_are_not_graspable(dinner_memory: Any) -> None:
    """The shipped object models list no grasp for a flat 26 cm plate: no hand of this robot
    can take one (the skills benchmark finds the same), while the cups stay graspable."""
    got = facts(dinner_memory, "graspable")
    assert not any(o in ("plate_1", "plate_2") for o, _ in got)
    assert {("green_cup", "left_hand"), ("green_cup", "right_hand")} <= got
    model = build_model(inputs_from_memory(dinner_memory), "(objectAt green_cup sideboard)")
    assert not any(f[0] == "graspable" and f[1] in ("plate_1", "plate_2") for f in model.init)
    assert ("graspable", "green_cup", "left_hand") in model.init


def test_open_comes_from_told_relations(dinner_memory: Any) -> None:
    assert facts(dinner_memory, "open") == set()
    w = dinner_memory.working
    w.tell("open", ("fridge_door",), True, source="person", time=w.time)
    assert facts(dinner_memory, "open") == {("fridge_door",)}


def test_behind_from_the_scene(dinner_memory: Any) -> None:
    assert facts(dinner_memory, "behind") == {("fridge_shelf", "fridge_door")}
    extra = facts(dinner_memory, "behind", SceneInfo(doors={"d": "x"}, behind={"counter": "d"}))
    assert extra == {("counter", "d")}


def test_packaged_groceries_contain_what_they_are_named_after(dinner_memory: Any) -> None:
    onto = dinner_memory.prior.ontology
    assert content_class("can_of_corn", onto.has_class) == "corn"
    assert content_class("cooking_oil_bottle", onto.has_class) == "cooking_oil"
    assert content_class("cup", onto.has_class) is None
    assert {("juice", "juice"), ("milk", "milk")} <= facts(dinner_memory, "contains")
    w = dinner_memory.working
    w.tell("contains", ("juice", "juice"), False, source="poured out", time=w.time)
    w.tell("contains", ("red_cup", "juice"), True, source="effect", time=w.time)
    got = facts(dinner_memory, "contains")
    assert ("juice", "juice") not in got and ("red_cup", "juice") in got


def test_object_at_matches_a_brute_force_reference(dinner_memory: Any) -> None:
    """Random positions: the provider's location is the smallest region containing the point."""
    rng = np.random.default_rng(2026)
    nav = dinner_memory.prior.navigation
    regions = [n for n in nav.nodes() if n.region is not None]
    w = dinner_memory.working
    for k in range(40):
        point = (rng.uniform(-2.5, 3.0), rng.uniform(-1.5, 2.5), rng.uniform(0.7, 1.3))
        w.localize("sponge", Pose.make(point, (1.0, 0.0, 0.0, 0.0)), 1.0, w.time + 1.0 + k)
        inside = [n for n in regions if n.region.contains(point)]
        expected = min(inside, key=lambda n: np.prod(n.region.half_extents)).name if inside else None
        got = dict(facts(dinner_memory, "objectAt")).get("sponge")
        if expected is not None:
            assert got == expected
        else:
            assert got is None or got in {n.name for n in regions}


def test_an_object_on_the_floor_is_at_no_surface_above_it(dinner_memory: Any) -> None:
    """Fallen beside the table (close in x and y, 0.7 m below): not at the table."""
    w = dinner_memory.working
    w.localize("salad_bowl", Pose.make((0.5, -1.45, 0.06), (1.0, 0.0, 0.0, 0.0)), 1.0, w.time + 1.0)
    assert "salad_bowl" not in dict(facts(dinner_memory, "objectAt"))
    w.localize("salad_bowl", Pose.make((0.5, -1.45, 0.81), (1.0, 0.0, 0.0, 0.0)), 1.0, w.time + 2.0)
    assert dict(facts(dinner_memory, "objectAt"))["salad_bowl"] == "dining_table"  # at the edge, on it


NEAR_SINK = PredicateSignature("nearSink", ("graspable",))


@dataclass(frozen=True)
class NearSinkProvider:
    signature: PredicateSignature = NEAR_SINK

    def facts(self, context: ProviderContext) -> list[tuple[str, ...]]:
        return [("sponge",)]


def test_user_provider_and_operator_reach_the_domain(dinner_memory: Any) -> None:
    from knowledge.longterm import EffectSpec, OperatorSpec, Parameter

    registry = default_registry()
    registry.register(NearSinkProvider())
    spec = OperatorSpec(
        "rinse",
        (Parameter("?o", "graspable"),),
        "(nearSink ?o)",
        (EffectSpec("(cleaned counter)", False),),
        "Rinse",
    )
    inputs = inputs_from_memory(dinner_memory, registry=registry)
    inputs = replace(inputs, operators=(*inputs.operators, spec))
    model = build_model(inputs, "(cleaned counter)")
    assert ("nearSink", "sponge") in model.init
    assert "rinse" in {op.name for op in model.operators}


def test_operator_predicate_without_provider_is_a_named_error(dinner_memory: Any) -> None:
    from knowledge.longterm import EffectSpec, OperatorSpec, Parameter

    inputs = inputs_from_memory(dinner_memory)
    spec = OperatorSpec(
        "dry", (Parameter("?o", "graspable"),), "(wet ?o)", (EffectSpec("(not (wet ?o))", True),), "Dry"
    )
    with pytest.raises(MissingProvider) as info:
        build_model(replace(inputs, operators=(*inputs.operators, spec)), "(open fridge_door)")
    assert "'wet'" in str(info.value) and "operator dry" in str(info.value)


def test_registry_refuses_a_second_provider_unless_replacing() -> None:
    registry = ProviderRegistry([ObjectAtProvider()])
    with pytest.raises(DomainError):
        registry.register(ObjectAtProvider())
    registry.register(ObjectAtProvider(), replace=True)
    assert registry.names() == ("objectAt",)
