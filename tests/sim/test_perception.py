"""Simulated perception: view and occlusion by raycasts, the closed fridge, noise, rates, memory updates.

The recognizer reports classes, not identities: tests score detections by ``truth_name``,
which memory never sees."""

from __future__ import annotations

import math

import numpy as np
import pytest

from knowledge.geometry import Pose
from sim.errors import SimError
from sim.observations import PerceptionConfig
from sim.perception import Perception
from sim.scripts import go_to

FRIDGE_ITEMS = {"juice", "milk", "corn", "oil"}


def _seen(perception: Perception, looks: int = 3) -> set[str]:
    names: set[str] = set()
    for _ in range(looks):
        names |= {d.truth_name for d in perception.look() if d.truth_name is not None}
    return names


def test_nothing_behind_the_closed_fridge_door_then_seen_once_open(kitchen) -> None:  # type: ignore[no-untyped-def]
    sim = kitchen
    perception = Perception(sim.world, PerceptionConfig(false_negative=0.0), np.random.default_rng(1))
    assert go_to(sim, "fridge").success
    sim.control.look_at((-2.0, 2.1, 1.05))
    assert perception.in_view(sim.world.object_position("juice"))  # in the frustum, yet hidden
    assert not _seen(perception, looks=10) & FRIDGE_ITEMS
    assert sim.human is not None
    sim.human.open_door("fridge_door")
    sim.world.step(1.5)
    assert _seen(perception) >= FRIDGE_ITEMS


def test_objects_out_of_view_or_occluded_are_not_reported(kitchen) -> None:  # type: ignore[no-untyped-def]
    sim = kitchen
    perception = Perception(sim.world, PerceptionConfig(false_negative=0.0), np.random.default_rng(2))
    sim.control.look_at((0.0, 2.1, 0.9))  # the sideboard, in front of the robot
    seen = _seen(perception)
    assert {"red_cup", "green_cup", "plate_1", "plate_2"} <= seen
    assert "salad_bowl" not in seen  # on the counter, far off to the side
    sim.control.set_head(math.pi / 2 + 0.3, 0.3)  # look away
    assert not _seen(perception) & {"red_cup", "green_cup"}
    # a box held right in front of the camera hides what is behind it
    sim.control.look_at((-0.3, 2.05, 0.95))
    assert "green_cup" in _seen(perception)
    cam, rot = perception.camera_pose()
    blocker = cam + 0.3 * (-rot[:, 2])
    sim.world.set_object_pose("juice", blocker)
    shares = perception.visible_shares()
    assert shares["green_cup"] < 0.25


def test_poses_are_noisy_around_the_truth(kitchen) -> None:  # type: ignore[no-untyped-def]
    sim = kitchen
    perception = Perception(
        sim.world, PerceptionConfig(false_negative=0.0, position_sigma=0.01), np.random.default_rng(3)
    )
    sim.control.look_at((-0.3, 2.05, 0.95))
    true = sim.world.object_position("green_cup")
    errors = [
        np.linalg.norm(d.pose.position - true)
        for _ in range(20)
        for d in perception.look()
        if d.truth_name == "green_cup"
    ]
    assert len(errors) == 20
    assert 0.0 < float(np.median(errors)) < 0.05
    assert all(0.0 < d.confidence <= 1.0 for d in perception.history)


def test_false_negative_and_false_positive_rates(kitchen) -> None:  # type: ignore[no-untyped-def]
    sim = kitchen
    sim.control.look_at((0.0, 2.1, 0.9))
    never = Perception(sim.world, PerceptionConfig(false_negative=1.0), np.random.default_rng(4))
    assert never.look() == []
    ghosts = Perception(
        sim.world, PerceptionConfig(false_negative=0.0, false_positive=1.0), np.random.default_rng(5)
    )
    spurious = [d for d in ghosts.look() if d.spurious]
    assert len(spurious) == 1
    ghost = spurious[0]
    assert ghost.truth_name is None and ghost.class_name in {i.class_name for i in sim.world.objects.values()}
    assert perception_sees(ghosts, ghost.pose.position)
    # a plausible spot: standing on a support surface of the map (the sideboard here)
    top = sim.world.world.location("sideboard").surface
    assert top is not None and abs(ghost.pose.position[1] - top.center[1]) <= top.size[1] / 2 + 0.06
    assert top.height < ghost.pose.position[2] < top.height + 0.2
    with pytest.raises(SimError, match="false_negative"):
        PerceptionConfig(false_negative=1.5)


@pytest.mark.parametrize("false_negative, false_positive", [(0.3, 0.2), (0.05, 0.5)])
def test_intermediate_miss_and_ghost_rates_match_the_configuration(  # type: ignore[no-untyped-def]
    kitchen, false_negative: float, false_positive: float
) -> None:
    """Over 1000 looks (seeded) the observed rates lie within 3 sigma of the configured ones.

    A visible object is missed with ``false_negative`` independently per look; a look adds
    one ghost with ``false_positive`` (there are hidden objects to take it from here).
    """
    sim = kitchen
    sim.control.look_at((0.0, 2.1, 0.9))
    perception = Perception(
        sim.world,
        PerceptionConfig(false_negative=false_negative, false_positive=false_positive),
        np.random.default_rng(11),
    )
    visible = {n for n, s in perception.visible_shares().items() if s >= perception.config.min_visible}
    assert visible == {"red_cup", "green_cup", "plate_1", "plate_2"}
    looks, misses, ghosts = 1000, 0, 0
    for _ in range(looks):
        found = perception.look()
        seen = {d.truth_name for d in found if d.truth_name is not None}
        assert seen <= visible
        misses += len(visible - seen)
        ghosts += sum(d.spurious for d in found)
    trials = looks * len(visible)
    band_fn = 3 * math.sqrt(false_negative * (1 - false_negative) / trials)
    band_fp = 3 * math.sqrt(false_positive * (1 - false_positive) / looks)
    assert abs(misses / trials - false_negative) <= band_fn, (misses / trials, band_fn)
    assert abs(ghosts / looks - false_positive) <= band_fp, (ghosts / looks, band_fp)


def test_self_localization_is_the_localizer_estimate_near_the_truth(kitchen) -> None:  # type: ignore[no-untyped-def]
    sim = kitchen
    perception = Perception(sim.world, PerceptionConfig(), np.random.default_rng(6))
    assert go_to(sim, "counter").success
    true = np.array(sim.control.base_pose())
    est = np.array(perception.base_pose())
    assert np.hypot(*(est[:2] - true[:2])) < 0.02 and abs(est[2] - true[2]) < 0.02
    # an estimate, not the truth plus fresh noise per question: asked twice, it answers the same
    assert perception.base_pose() == perception.base_pose() == perception.localizer.pose()
    state = perception.joint_state()
    assert state["left_hand_opening"] > 0.1 and "right_elbow" in state


def perception_sees(perception: Perception, point: np.ndarray) -> bool:
    return perception.in_view(point)


def _working(sim):  # type: ignore[no-untyped-def]
    """A real working memory with the ontology's class checks (no robot: perception skips its pose)."""
    working = pytest.importorskip("knowledge.working")
    onto = _ontology()
    return working.WorkingMemory(onto.check_class, is_a=onto.is_a)


_ONTOLOGY: list[object] = []


def _ontology():  # type: ignore[no-untyped-def]
    if not _ONTOLOGY:
        import tempfile

        from knowledge.prior.ontology import Ontology

        _ONTOLOGY.append(Ontology.open(tempfile.mkdtemp()))
    return _ONTOLOGY[0]


def test_perception_updates_memory_by_association_not_by_name(kitchen) -> None:  # type: ignore[no-untyped-def]
    """Believed objects are re-found by association; unknown ones become instances named by
    class (tentative first); a believed object taken away loses existence certainty."""
    sim = kitchen
    memory = _working(sim)
    memory.add_object("green_cup", "cup", Pose.make((-0.28, 2.06, 0.95)), np.eye(3) * 0.03**2, time=600.0)
    memory.add_object("red_cup", "cup", Pose.make((-0.5, 2.05, 0.95)), np.eye(3) * 0.03**2, time=600.0)
    sim.world.set_object_pose("red_cup", (30.0, 30.0, 0.05))  # someone has taken it away
    perception = Perception(
        sim.world,
        PerceptionConfig(false_negative=0.0, false_positive=0.0, confusion=0.0),
        np.random.default_rng(7),
    )
    sim.control.look_at((-0.3, 2.05, 0.95))
    truth_of: dict[str, set[str]] = {}
    first_look = perception.update_memory(memory, time_offset=600.0)
    for seen in first_look:
        assert seen.detection.truth_name is not None
        truth_of.setdefault(seen.instance, set()).add(seen.detection.truth_name)
    plates = [s.instance for s in first_look if s.detection.class_name == "plate"]
    assert plates and all(not memory.object(p).plannable for p in plates)  # tentative
    for _ in range(5):
        sim.world.step(0.1)
        for seen in perception.update_memory(memory, time_offset=600.0):
            truth_of.setdefault(seen.instance, set()).add(str(seen.detection.truth_name))
    assert truth_of["green_cup"] == {"green_cup"}
    assert all(len(t) == 1 for t in truth_of.values())  # each instance one object throughout
    assert len({next(iter(t)) for t in truth_of.values()}) == len(truth_of)  # and no object two instances
    for p in plates:
        assert memory.object(p).plannable and memory.object(p).class_name == "plate"
        assert p.startswith("plate_")
    assert memory.object("green_cup").last_seen == pytest.approx(600.0 + sim.world.time, abs=1e-6)
    assert memory.object("red_cup").existence < 0.5  # expected in view six times, never detected
    assert memory.has_object("red_cup")  # kept: lost or not, removal is not perception's
    # the judge's record (never the robot's): which world object each instance was
    aliases = perception.truth_aliases()
    assert "green_cup" not in aliases  # the same name on both sides
    assert {aliases.get(p, p) for p in plates} <= {"plate_1", "plate_2"}
    assert all(aliases.get(i, i) == next(iter(t)) for i, t in truth_of.items())


def test_real_working_memory_takes_the_updates(kitchen) -> None:  # type: ignore[no-untyped-def]
    sim = kitchen
    memory = _working(sim)
    memory.add_object("green_cup", "cup", Pose.make((-0.25, 2.0, 0.95)), time=0.0)
    perception = Perception(sim.world, PerceptionConfig(false_negative=0.0), np.random.default_rng(8))
    sim.control.look_at((-0.3, 2.05, 0.95))
    for _ in range(5):
        perception.update_memory(memory, time_offset=10.0)
        sim.world.step(0.1)
    believed = memory.object("green_cup").pose.position
    assert np.linalg.norm(believed - sim.world.object_position("green_cup")) < 0.03
    (plate,) = [o for o in memory.objects() if o.class_name == "plate"]  # the one in view, made by class
    assert plate.plannable
    assert np.linalg.norm(plate.pose.position - sim.world.object_position("plate_1")) < 0.03


def test_detections_carry_class_colour_covariance_and_noise_about_every_axis(kitchen) -> None:  # type: ignore[no-untyped-def]
    sim = kitchen
    perception = Perception(
        sim.world, PerceptionConfig(false_negative=0.0, false_positive=0.0), np.random.default_rng(21)
    )
    sim.control.look_at((-0.3, 2.05, 0.95))
    dets = [d for _ in range(60) for d in perception.look()]
    colours = {d.truth_name: d.colour for d in dets}
    assert colours["green_cup"] == "green" and colours["red_cup"] == "red" and colours["plate_1"] is None
    cup = [d for d in dets if d.truth_name == "green_cup"]
    true_q = np.array(sim.world.data.xquat[sim.world.objects["green_cup"].body_id])
    tilts = []
    for d in cup:
        rel = np.zeros(3)
        neg = np.array([true_q[0], -true_q[1], -true_q[2], -true_q[3]])
        dq = np.zeros(4)
        import mujoco

        mujoco.mju_mulQuat(dq, d.pose.orientation, neg)
        mujoco.mju_quat2Vel(rel, dq, 1.0)
        tilts.append(rel)
    spread = np.std(np.array(tilts), axis=0)
    assert np.all(spread > 0.02) and np.all(spread < 0.1), spread  # about x, y and z, not only yaw
    sigma = np.sqrt(cup[0].covariance[0, 0])
    assert np.allclose(cup[0].covariance, np.eye(3) * sigma**2) and 0.005 < sigma < 0.05
    sighting = cup[0].sighting()
    assert not hasattr(sighting, "truth_name") and not hasattr(sighting, "name")


def test_similar_classes_are_confused_at_the_configured_rate(kitchen) -> None:  # type: ignore[no-untyped-def]
    sim = kitchen
    sim.control.look_at((-0.3, 2.05, 0.95))
    perception = Perception(
        sim.world, PerceptionConfig(false_negative=0.0, confusion=0.2), np.random.default_rng(22)
    )
    dets = [d for _ in range(300) for d in perception.look() if d.truth_name is not None]
    cups = [d for d in dets if d.truth_name in {"red_cup", "green_cup"}]
    mugs = sum(d.class_name == "mug" for d in cups)
    assert all(d.confused == (d.class_name == "mug") for d in cups)
    assert abs(mugs / len(cups) - 0.2) < 3 * math.sqrt(0.2 * 0.8 / len(cups))
    plates = [d for d in dets if d.truth_name in {"plate_1", "plate_2"}]
    assert {d.class_name for d in plates} == {"plate", "bowl"}


def test_not_even_a_false_positive_comes_from_behind_the_closed_door(kitchen) -> None:  # type: ignore[no-untyped-def]
    sim = kitchen
    sim.control.look_at((0.0, 2.1, 0.9))
    ghosts = Perception(sim.world, PerceptionConfig(false_positive=1.0), np.random.default_rng(9))
    spots = [d.pose.position for _ in range(40) for d in ghosts.look() if d.spurious]
    assert spots  # ghosts do appear ...
    shelf = sim.world.regions["fridge_shelf"]
    assert not any(shelf.contains(p, margin=0.05) for p in spots)  # ... but never inside the closed fridge


def test_an_open_door_is_seen_by_its_panel_when_the_handle_is_out_of_view(kitchen) -> None:  # type: ignore[no-untyped-def]
    working = pytest.importorskip("knowledge.working")
    sim = kitchen
    assert go_to(sim, "fridge").success
    assert sim.human is not None
    sim.human.open_door("fridge_door")
    sim.world.step(1.5)
    perception = Perception(sim.world, PerceptionConfig(false_negative=0.0), np.random.default_rng(11))
    sim.control.look_at((-2.0, 2.1, 1.05))  # into the fridge: the door swung wide stands at the image's edge
    m, d = sim.world.model, sim.world.data
    door = sim.world.doors["fridge_door"]
    for g in door.geom_ids:  # neither the handle nor the panel's centre is in the image ...
        assert not perception.in_view(d.geom_xpos[g]), m.geom(g).name
    seen = perception.doors()  # ... yet part of the panel is, and that is enough
    assert [o.name for o in seen] == ["fridge_door"]
    assert seen[0].open
    truth = sim.world.door_angle("fridge_door")
    angles = [perception.doors()[0].angle for _ in range(30)]
    # the hits go onto the map through the base's estimate, a few mm off the truth here;
    # seen at its edge, that much moves the fitted panel by about 1.5 degrees
    assert abs(float(np.mean(angles)) - truth) < 0.05
    assert float(np.std(angles)) > 0.005  # measured with noise, not copied
    memory = working.WorkingMemory(lambda c: c)
    memory.tell("open", ("fridge_door",), False, source="scenario", time=0.0)
    perception.update_memory(memory, time_offset=10.0)
    assert memory.holds("open", ("fridge_door",))
    sim.control.set_head(-math.pi / 2, 0.0)  # looking away: the door is not reported
    assert perception.doors() == []


def _memory_holding(sim, name: str, hand: str):  # type: ignore[no-untyped-def]
    """A real working memory that knows the robot and has ``name`` in ``hand`` (as a grasp leaves it)."""
    working = pytest.importorskip("knowledge.working")
    memory = working.WorkingMemory(lambda c: c)
    x, y, yaw = sim.control.base_pose()
    memory.add_agent("robot", "robot", Pose.from_xyz_yaw(x, y, 0.0, yaw), hands=("left_hand", "right_hand"))
    pos, quat = sim.control.hand_pose(hand)  # where the arm's forward kinematics puts the hand
    memory.set_hand_pose("robot", hand, Pose.make(pos, quat), 0.0)
    memory.add_object(name, "cup", Pose.make(sim.world.object_position(name)), time=0.0)
    memory.attach(name, hand, 0.0)
    return memory


def test_grippers_are_sensed_by_command_and_finger_gap(kitchen) -> None:  # type: ignore[no-untyped-def]
    sim = kitchen
    perception = Perception(sim.world, PerceptionConfig(false_negative=0.0), np.random.default_rng(12))
    assert {g.hand: g.holding for g in perception.grippers()} == {"left_hand": False, "right_hand": False}
    sim.control.close_gripper("right_hand", 30.0)  # on nothing: the fingers meet
    sim.world.step(0.3)
    right = next(g for g in perception.grippers() if g.hand == "right_hand")
    assert right.closing and not right.holding and right.opening < 0.006
    assert go_to(sim, "sideboard").success
    assert sim.manipulation.pick("left_hand", sim.world.object_position("green_cup")).success
    left = next(g for g in perception.grippers() if g.hand == "left_hand")
    assert left.closing and left.holding and left.opening > 0.05  # stopped by the 8 cm cup
    hand_pos, _ = sim.control.hand_pose("left_hand")
    # on the robot's map: the arm's forward kinematics through the base's estimate
    on_map = perception.localizer.frame().to_map(np.asarray(hand_pos, dtype=float))
    assert np.linalg.norm(np.array(left.position) - on_map) < 1e-9
    assert np.linalg.norm(np.array(left.position) - hand_pos) < 0.05  # and the estimate is good


def test_memory_lets_go_of_an_object_that_dropped_from_the_hand(kitchen) -> None:  # type: ignore[no-untyped-def]
    sim = kitchen
    assert go_to(sim, "sideboard").success
    assert sim.manipulation.pick("left_hand", sim.world.object_position("green_cup")).success
    memory = _memory_holding(sim, "green_cup", "left_hand")
    perception = Perception(sim.world, PerceptionConfig(false_negative=0.0), np.random.default_rng(13))
    remove = perception.attach(memory, time_offset=1.0)
    sim.world.step(1.0)  # held: memory keeps it in the hand
    assert memory.object("green_cup").attached_to == "left_hand"
    sim.faults.fire("drop_held")
    sim.world.step(0.15)  # one or two sensor readings later
    obj = memory.object("green_cup")
    assert obj.attached_to is None
    assert memory.attached_to("left_hand") == ()
    hand = perception.grippers()[0]
    assert hand.hand == "left_hand" and not hand.holding
    # released to where it would land below the hand (the sideboard top), as a belief with a wide spread
    assert np.linalg.norm(obj.pose.position[:2] - np.array(hand.position[:2])) < 0.05
    assert obj.pose.position[2] < hand.position[2] - 0.05
    assert obj.covariance[0, 0] > 0.05**2
    sim.control.look_at(sim.world.object_position("green_cup"))
    sim.world.step(1.0)  # then seen where it fell, and fused there
    remove()
    assert memory.object("green_cup").attached_to is None
    truth = sim.truth().objects["green_cup"]
    assert truth.held_by is None
    believed = memory.object("green_cup").pose.position
    assert np.linalg.norm(believed - sim.world.object_position("green_cup")) < 0.05


def test_one_pad_pressed_at_a_gap_is_no_evidence_of_an_empty_hand(kitchen, monkeypatch) -> None:  # type: ignore[no-untyped-def]
    """Closed, stopped apart, one pad at 22 N and the other at noise: neither a grip nor an
    empty hand (a rim-held bowl pressed onto a table read so), so memory keeps the object in
    the hand; once neither pad presses, it lets go."""
    from sim.sensors import GripSense

    sim = kitchen
    assert go_to(sim, "sideboard").success
    assert sim.manipulation.pick("left_hand", sim.world.object_position("green_cup")).success
    memory = _memory_holding(sim, "green_cup", "left_hand")
    perception = Perception(sim.world, PerceptionConfig(false_negative=0.0), np.random.default_rng(13))
    pads = {"now": (21.7, 0.1)}
    real = perception.sensors.grip

    def reading(hand: str) -> GripSense:
        sense = real(hand)
        if hand != "left_hand":
            return sense
        return GripSense(hand, 0.116, True, sense.command, sense.motor_force, pads["now"])

    monkeypatch.setattr(perception.sensors, "grip", reading)
    perception.update_memory(memory, 1.0)
    left = next(g for g in perception.grippers() if g.hand == "left_hand")
    assert not left.holding and not left.empty
    assert memory.object("green_cup").attached_to == "left_hand"
    pads["now"] = (0.1, 0.05)
    perception.update_memory(memory, 1.1)
    assert memory.object("green_cup").attached_to is None


def test_a_let_go_object_lands_on_the_surface_below_or_the_floor(kitchen) -> None:  # type: ignore[no-untyped-def]
    perception = Perception(kitchen.world, PerceptionConfig(), np.random.default_rng(14))
    half = kitchen.world.object_info("green_cup").geometry.rest_half_height()
    sideboard = kitchen.world.world.location("sideboard").surface
    assert sideboard is not None
    above = (sideboard.center[0], sideboard.center[1], sideboard.height + 0.3)
    assert perception.landing_point("green_cup", above)[2] == pytest.approx(sideboard.height + half)
    assert perception.landing_point("green_cup", (5.0, -3.0, 1.0)) == pytest.approx((5.0, -3.0, half))
    below = (sideboard.center[0], sideboard.center[1], sideboard.height - 0.2)  # under the top: the floor
    assert perception.landing_point("green_cup", below)[2] == pytest.approx(half)


def test_an_object_glimpsed_through_a_gap_is_neither_seen_nor_counted_missing(kitchen) -> None:  # type: ignore[no-untyped-def]
    """Two cartons in front of the green cup leave a gap on the line to its centre: the cup
    is hidden (a fifth of it shows), so memory must not be told it is missing. Judged by the
    centre ray alone, it was (the salad bowl behind a carried bottle was dropped that way)."""
    sim = kitchen
    perception = Perception(sim.world, PerceptionConfig(false_negative=0.0), np.random.default_rng(7))
    sim.control.look_at((-0.3, 2.05, 0.95))
    sim.world.step(0.5)
    cup = sim.world.object_position("green_cup")
    cam, _ = perception.camera_pose()
    ahead = (cup - cam)[:2] / np.linalg.norm((cup - cam)[:2])
    across = np.array([-ahead[1], ahead[0], 0.0])
    front = np.array([*(cup[:2] - 0.1 * ahead), 1.0])  # the cartons stand 10 cm in front of it
    sim.world.set_object_pose("juice", front + 0.05 * across)
    sim.world.set_object_pose("milk", front - 0.05 * across)
    sim.world.step(0.05)
    assert perception.visible_shares()["green_cup"] < perception.config.min_visible
    memory = _working(sim)
    memory.add_object("green_cup", "cup", Pose.make(tuple(cup)), existence=0.9, time=600.0)
    for _ in range(5):
        perception.update_memory(memory, time_offset=600.0)
    belief = memory.object("green_cup")
    assert belief.existence == 0.9  # not counted missing ...
    assert belief.last_seen is None  # ... nor seen
