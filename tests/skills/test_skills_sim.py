"""Every skill in the simulated kitchen: success and its failure outcomes, judged by ground truth."""

from __future__ import annotations

import math
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import numpy as np
import pytest

from knowledge.memory import RobotMemory
from sim.ground_truth import ground_truth, particles_inside
from sim.robot_interface import SimRobot
from sim.world import KitchenWorld
from skills.library import SIM_PROFILE, load_skill, run_chart, run_skill, skill_extensions, skill_profiles
from skills.statechart.profiles import Profile, ProfileTree

CUP = "green_cup"


def grasp(robot: SimRobot, obj: str = CUP) -> str:
    res = run_skill(robot, "GraspObject", {"object": obj})
    assert res.outcome == "Success", (res.states, res.error)
    return str(res.outputs["hand"])


def told_about(robot: SimRobot, obj: str, where: tuple[float, float, float], sigma: float = 0.1) -> None:
    """Set-up: the person tells the robot that ``obj`` is about at ``where``: memory gets a
    vague belief under that name, which the robot's sightings (named by nobody) are then
    associated with. Perception never names what it sees."""
    from knowledge.geometry import Pose

    working = robot.memory.working
    if not working.has_object(obj):
        cls = robot.world.object_info(obj).class_name
        working.add_object(obj, cls, Pose.make(where), np.eye(3) * sigma**2, existence=0.5)


@contextmanager
def robot_on_seed(
    world: KitchenWorld, root: Path, prior_store: Path, scenario: str, seed: int
) -> Iterator[SimRobot]:
    """A robot on ``seed`` with ``scenario``'s beliefs in a fresh memory under ``root``,
    closed after use: for tests that judge a skill at its margin on several seeds."""
    import shutil

    from knowledge.prior.paths import PRIOR_STORE_NAME
    from knowledge.scenario import load_scenario

    home = root / f"{scenario}-{seed}"
    home.mkdir()
    shutil.copy2(prior_store / PRIOR_STORE_NAME, home / PRIOR_STORE_NAME)
    memory = RobotMemory.open(home, load_scenario(scenario))
    robot = SimRobot(world, memory, seed=seed)
    try:
        yield robot
    finally:
        robot.close()
        memory.close()


def grasp_from_the_counter(robot: SimRobot, obj: str, z: float) -> str:
    """Set-up: ``obj`` stands on the counter (centre at height ``z``), the robot is told so,
    drives there, sees it and grasps it; returns the hand."""
    robot.world.set_object_pose(obj, (1.6, 2.05, z))
    robot.world.step(0.3)
    told_about(robot, obj, (1.6, 2.05, z))
    assert run_skill(robot, "MovePlatformToLandmark", {"target": "counter"}).outcome == "Success"
    robot.look_at(robot.world.object_position(obj).tolist())
    robot.perceive(0.5)
    return grasp(robot, obj)


def touches(world: KitchenWorld, obj: str, support: str) -> bool:
    """Whether a geom of object ``obj`` is in contact with support surface ``support`` now."""
    m, d = world.model, world.data
    for c in d.contact[: d.ncon]:
        for mine, other in ((int(c.geom1), int(c.geom2)), (int(c.geom2), int(c.geom1))):
            if world.body_owner(int(m.geom_bodyid[mine])) == obj and world.surfaces.get(other) == support:
                return True
    return False


def test_grasp_lifts_the_cup_and_ground_truth_agrees(sim_robot: SimRobot) -> None:
    res = run_skill(sim_robot, "GraspObject", {"object": CUP})
    assert res.outcome == "Success"
    truth = ground_truth(sim_robot.world).objects[CUP]
    assert truth.held_by == res.outputs["hand"] and truth.upright
    assert 3.0 < res.sim_seconds < 30.0
    assert res.wall_seconds * 5 < res.sim_seconds  # the benchmark checks the 20x target


def test_grasp_of_an_absent_object_is_object_not_found(sim_robot: SimRobot) -> None:
    sim_robot.faults.fire(f"remove_object:object={CUP}")
    res = run_skill(sim_robot, "GraspObject", {"object": CUP})
    assert res.outcome == "ObjectNotFound"
    assert all(o.held_by is None for o in ground_truth(sim_robot.world).objects.values())


def test_object_knocked_away_during_approach_fails(sim_robot: SimRobot) -> None:
    world: KitchenWorld = sim_robot.world
    knocked = {"done": False}

    def knock(_w: KitchenWorld) -> None:
        hand = np.array(sim_robot.control.hand_pose("left_hand")[0])
        if not knocked["done"] and float(np.linalg.norm(hand - world.object_position(CUP))) < 0.2:
            sim_robot.human.move_object(CUP, "sideboard", (-0.05, 1.95))
            knocked["done"] = True

    world.add_ticker(knock, 0.05, "knock")
    res = run_skill(sim_robot, "GraspObject", {"object": CUP})
    assert knocked["done"]
    assert res.outcome == "Failure"
    assert ground_truth(sim_robot.world).objects[CUP].held_by is None


def test_place_puts_the_cup_on_the_place_setting(sim_robot: SimRobot) -> None:
    hand = grasp(sim_robot)
    assert run_skill(sim_robot, "MovePlatformToLandmark", {"target": "dining_table"}).outcome == "Success"
    res = run_skill(sim_robot, "PlaceObject", {"hand": hand, "object": CUP, "location": "placesetting_1"})
    assert res.outcome == "Success"
    truth = ground_truth(sim_robot.world).objects[CUP]
    assert truth.region == "placesetting_1" and truth.held_by is None and truth.upright


def test_place_with_an_empty_hand_fails(sim_robot: SimRobot) -> None:
    res = run_skill(sim_robot, "PlaceObject", {"hand": "left_hand", "object": CUP, "location": "sideboard"})
    assert res.outcome == "Failure"
    assert res.states[-2].endswith("CheckHolding")
    assert "did not hold" in res.reason


def test_place_of_a_cup_knocked_out_of_the_hand_fails(sim_robot: SimRobot) -> None:
    hand = grasp(sim_robot)
    assert run_skill(sim_robot, "MovePlatformToLandmark", {"target": "dining_table"}).outcome == "Success"
    sim_robot.faults.fire(f"drop_held:hand={hand}")  # set-up: the gripper opens, the cup falls
    sim_robot.wait(0.5)
    assert ground_truth(sim_robot.world).objects[CUP].held_by is None
    res = run_skill(sim_robot, "PlaceObject", {"hand": hand, "object": CUP, "location": "placesetting_1"})
    assert res.outcome == "Failure"
    assert res.states[-2].endswith("CheckHolding")  # noticed before any motion
    assert res.reason.startswith("CheckHolding: gripper_holding")  # and said so
    truth = ground_truth(sim_robot.world).objects[CUP]
    assert truth.held_by is None and truth.region != "placesetting_1"


def test_move_ends_within_5_cm_and_5_degrees(sim_robot: SimRobot) -> None:
    res = run_skill(sim_robot, "MovePlatformToLandmark", {"target": "counter"})
    assert res.outcome == "Success"
    x, y, yaw = ground_truth(sim_robot.world).robot_pose
    node = sim_robot.memory.prior.navigation.node("counter")
    assert math.hypot(x - node.x, y - node.y) < 0.05
    assert abs(math.atan2(math.sin(yaw - node.yaw), math.cos(yaw - node.yaw))) < math.radians(5)


def test_move_with_a_blocked_path_fails(sim_robot: SimRobot) -> None:
    world = sim_robot.world
    acts = [world.actuator_id(j) for j in ("base_x", "base_y")]
    hold = [float(world.data.qpos[world.joint_qpos_adr(j)]) for j in ("base_x", "base_y")]

    def obstacle(_w: KitchenWorld) -> None:  # something the base cannot push away
        for a, v in zip(acts, hold, strict=True):
            world.data.ctrl[a] = v

    world.add_ticker(obstacle, 0.02, "obstacle")
    res = run_skill(sim_robot, "MovePlatformToLandmark", {"target": "counter"})
    assert res.outcome == "Failure"
    # the segment gives up 3 s after its trajectory ends, long before the 90 s path budget
    assert res.outputs.get("reason") == "path blocked", res.reason
    x, y, _ = ground_truth(sim_robot.world).robot_pose
    assert math.hypot(x - hold[0], y - hold[1]) < 0.05  # the base never got away


def test_move_past_its_timeout_fails_and_stops_short(sim_robot: SimRobot) -> None:
    res = run_skill(sim_robot, "MovePlatformToLandmark", {"target": "counter", "timeout": 2.0})
    assert res.outcome == "Failure"
    assert res.outputs.get("reason") == "timeout" and "timeout" in res.reason, res.reason
    x, y, _ = ground_truth(sim_robot.world).robot_pose
    node = sim_robot.memory.prior.navigation.node("counter")
    assert math.hypot(x - node.x, y - node.y) > 0.5  # 2 s at 0.5 m/s does not get there
    sim_robot.wait(1.0)
    x2, y2, _ = ground_truth(sim_robot.world).robot_pose
    assert math.hypot(x2 - x, y2 - y) < 0.01  # and the base was stopped, not left driving


def test_open_door_blocked_fails(sim_robot: SimRobot) -> None:
    assert run_skill(sim_robot, "MovePlatformToLandmark", {"target": "fridge"}).outcome == "Success"

    def stuck(w: KitchenWorld) -> None:
        w.set_door_angle("fridge_door", 0.0)

    sim_robot.world.add_ticker(stuck, 0.002, "stuck_door")
    res = run_skill(sim_robot, "OpenDoor", {"hand": "left_hand", "door": "fridge_door"})
    assert res.outcome == "Failure"
    assert not ground_truth(sim_robot.world).doors["fridge_door"].open


def _with_defaults(state: str, **values: float) -> tuple[str, ProfileTree]:
    """The simulated robot's profile with some of ``state``'s defaults changed: (name, tree)."""
    tree = skill_profiles()
    changed = Profile("changed", SIM_PROFILE, {state: values})
    return "changed", ProfileTree([*(tree.get(n) for n in tree.names()), changed])


@pytest.mark.parametrize(("skill", "drive"), [("OpenDoor", "DriveTo"), ("CloseDoor", "DriveAround")])
def test_a_door_skill_whose_drive_gives_up_leaves_the_base_standing(
    sim_robot: SimRobot, skill: str, drive: str
) -> None:
    """Sent off from the sideboard with 1 s for the 2 m drive to the fridge door, the base is
    still moving when the drive gives up: the skill fails and the base stands where it was
    (StopRobot), instead of driving on to the door with no skill watching."""
    if skill == "CloseDoor":
        sim_robot.world.set_door_angle("fridge_door", 1.75)  # set-up: the door stands open
        sim_robot.perceive_door("fridge_door")
    profile, tree = _with_defaults(drive, timeout=1.0)
    ext = skill_extensions()
    res = run_chart(
        sim_robot,
        load_skill(skill, ext),
        {"hand": "left_hand", "door": "fridge_door"},
        extensions=ext,
        profile=profile,
        profiles=tree,
    )
    assert res.outcome == "Failure" and f"{skill}/Stop" in res.states, (res.outcome, res.states)
    x, y, _ = ground_truth(sim_robot.world).robot_pose
    assert math.hypot(x, y - 1.3) > 0.1  # it had set off
    sim_robot.wait(1.5)
    x2, y2, _ = ground_truth(sim_robot.world).robot_pose
    assert math.hypot(x2 - x, y2 - y) < 0.01


@pytest.mark.slow
def test_open_and_close_the_fridge(sim_robot: SimRobot) -> None:
    assert run_skill(sim_robot, "MovePlatformToLandmark", {"target": "fridge"}).outcome == "Success"
    res = run_skill(sim_robot, "OpenDoor", {"hand": "left_hand", "door": "fridge_door"})
    assert res.outcome == "Success"
    assert ground_truth(sim_robot.world).doors["fridge_door"].angle > 1.4
    sim_robot.world.set_door_angle("fridge_door", sim_robot.world.door_angle("fridge_door"))
    res = run_skill(sim_robot, "CloseDoor", {"hand": "left_hand", "door": "fridge_door"})
    assert res.outcome == "Success", res.reason  # reliable on seeds 0, 1 and 2
    assert not ground_truth(sim_robot.world).doors["fridge_door"].open


@pytest.mark.slow
@pytest.mark.parametrize("seed", [4, 8])
def test_opening_the_fridge_leaves_the_door_where_the_swing_put_it(
    skill_world: KitchenWorld, dinner_memory: RobotMemory, seed: int
) -> None:
    """Letting go of the handle does not swing the door back. On these seeds the hand used
    to be drawn back 2-3 cm only, the tuck dragged a fingertip across the bar, and the door
    fell from 1.8 to 1.2 and 1.0 rad (the open failed, the drive back ran into the panel)."""
    from skills.statechart.listeners import StateExited

    robot = SimRobot(skill_world, dinner_memory, seed=seed)
    try:
        swung: list[float] = []

        def after_swing(event: object) -> None:
            if isinstance(event, StateExited) and event.path == "OpenDoor/Swing":
                swung.append(skill_world.door_angle("fridge_door"))

        assert run_skill(robot, "MovePlatformToLandmark", {"target": "fridge"}).outcome == "Success"
        door = {"hand": "left_hand", "door": "fridge_door"}
        res = run_skill(robot, "OpenDoor", door, listeners=[after_swing])
        assert res.outcome == "Success", res.reason
        assert skill_world.door_angle("fridge_door") > swung[0] - 0.05, swung
        assert res.sim_seconds < 30.0
    finally:
        robot.close()


@pytest.mark.slow
def test_hand_over_into_the_human_hand(skill_world: KitchenWorld, tmp_path: Path, prior_store: Path) -> None:
    """The cup goes into the person's hand on two of three seeds, and the skill's verdict is
    the simulator's on every one. On seed 0 the person's rising cradle strikes the robot's
    palm and pushes the cup out of the fingers (docs/skills.md, known limits); the skills
    bench measures the rate."""
    taken: list[int] = []
    for seed in (0, 1, 2):
        with robot_on_seed(skill_world, tmp_path, prior_store, "dinner", seed) as robot:
            hand = grasp(robot)
            assert run_skill(robot, "MovePlatformToLandmark", {"target": "dining_table"}).success, seed
            res = run_skill(robot, "HandOver", {"hand": hand, "object": CUP, "receiver": "human_hand"})
            held = ground_truth(robot.world).objects[CUP].held_by == "human_hand"
            assert (res.outcome == "Success") == held, (seed, res.reason)  # the verdict is the truth's
            if held:
                taken.append(seed)
    assert len(taken) >= 2, taken


@pytest.mark.slow
def test_pour_corn_into_the_salad_bowl(sim_robot: SimRobot) -> None:
    """The corn ends in the bowl, and the emptied can ends raised clear of the bowl's rim
    (left low beside it, the next skill's first base step dragged it through the bowl)."""
    hand = grasp_from_the_counter(sim_robot, "corn", 0.956)
    res = run_skill(
        sim_robot, "Pour", {"hand": hand, "source": "corn", "target": "salad_bowl", "ingredient": "corn"}
    )
    assert res.outcome == "Success", (res.states, res.reason)
    assert "corn" in ground_truth(sim_robot.world).objects["salad_bowl"].contains
    assert sim_robot.memory.working.holds("contains", ("salad_bowl", "corn"))
    told = sim_robot.memory.working.snapshot().relation_index[("contains", ("salad_bowl", "corn"))]
    assert told.estimate is not None and told.estimate >= 3  # the portions judged in, at least min_contained
    assert told.confidence is not None and 0.0 < told.confidence <= 1.0
    assert "weight" in told.source  # what the estimate rests on
    can, bowl = sim_robot.world.object_position("corn"), sim_robot.world.object_position("salad_bowl")
    assert can[2] - 0.055 > bowl[2] + 0.06 + 0.05, (can, bowl)  # its bottom 5 cm over the rim


@pytest.mark.slow
def test_placing_the_emptied_can_after_the_pour_leaves_the_bowl_standing(sim_robot: SimRobot) -> None:
    """The can comes back from over the bowl before the base steps to the place spot
    (stepping with the hand still reaching out over the bowl hooked the bowl off the
    sideboard on demo seed 0), and the fingers let go no wider than the grasp's opening
    (fully open, the finger on the bowl's side pushed the bowl 2.8 cm here)."""
    hand = grasp_from_the_counter(sim_robot, "corn", 0.956)
    pour = {"hand": hand, "source": "corn", "target": "salad_bowl", "ingredient": "corn"}
    assert run_skill(sim_robot, "Pour", pour).outcome == "Success"
    bowl = sim_robot.world.object_position("salad_bowl").copy()
    res = run_skill(sim_robot, "PlaceObject", {"hand": hand, "object": "corn", "location": "counter"})
    assert res.outcome == "Success", res.reason
    truth = ground_truth(sim_robot.world).objects
    assert truth["corn"].on == "counter" and truth["corn"].upright
    assert truth["salad_bowl"].upright
    shift = float(np.linalg.norm(sim_robot.world.object_position("salad_bowl")[:2] - bowl[:2]))
    assert shift < 0.02, shift


def _push_when_over(world: KitchenWorld, source: str, target: str, push: float) -> list[float]:
    """Set-up: once ``source`` is carried within 0.25 m of ``target`` with its bottom above
    the rim, ``target`` is pushed ``push`` m along +x (once, as an arm crossing over it
    would). Returns where it went (filled in when it happens)."""
    pushed: list[float] = []

    def tick(w: KitchenWorld) -> None:
        if pushed:
            return
        s, t = w.object_position(source), w.object_position(target)
        if math.hypot(s[0] - t[0], s[1] - t[1]) < 0.25 and s[2] - 0.055 > t[2] + 0.06:
            pushed.extend((float(t[0] + push), float(t[1]), float(t[2])))
            w.set_object_pose(target, pushed, w.object_quat(target))

    world.add_ticker(tick, 0.02, "push")
    return pushed


@pytest.mark.slow
def test_pour_stops_before_tilting_when_the_bowl_was_pushed_too_far(sim_robot: SimRobot) -> None:
    """The bowl is pushed 10 cm while the can crosses over it, more than the lowering's
    servo corrects: the pour fails before the can is tilted, and the corn is still in it
    for another try (poured where the bowl had stood, it would land beside it)."""
    hand = grasp_from_the_counter(sim_robot, "corn", 0.956)
    pushed = _push_when_over(sim_robot.world, "corn", "salad_bowl", 0.10)
    res = run_skill(sim_robot, "Pour", {"hand": hand, "source": "corn", "target": "salad_bowl"})
    assert pushed, "the set-up never pushed the bowl"
    assert res.outcome == "Failure" and "moved" in res.reason, res.reason
    assert "Pour/Tilt" not in res.states
    grains = sim_robot.memory.scenario.world.object("corn").particles
    assert particles_inside(sim_robot.world, "corn").get("corn", 0) == grains
    assert ground_truth(sim_robot.world).objects["salad_bowl"].contains == ()


def test_pour_into_an_absent_target_is_object_not_found(sim_robot: SimRobot) -> None:
    hand = grasp(sim_robot)
    sim_robot.faults.fire("remove_object:object=salad_bowl")
    res = run_skill(sim_robot, "Pour", {"hand": hand, "source": CUP, "target": "salad_bowl"})
    assert res.outcome == "ObjectNotFound"
    assert ground_truth(sim_robot.world).objects[CUP].held_by == hand


def test_pour_with_the_hand_that_holds_nothing_fails(sim_robot: SimRobot) -> None:
    hand = grasp(sim_robot)
    other = "right_hand" if hand == "left_hand" else "left_hand"
    res = run_skill(sim_robot, "Pour", {"hand": other, "source": CUP, "target": "salad_bowl"})
    assert res.outcome == "Failure"
    assert res.states[-2].endswith("CheckHolding")
    assert "did not hold" in res.reason
    truth = ground_truth(sim_robot.world).objects
    assert truth[CUP].held_by == hand and truth[CUP].upright
    assert truth["salad_bowl"].contains == ()


@pytest.mark.slow
def test_stir_keeps_its_tool_and_the_bowl_upright(sim_robot: SimRobot) -> None:
    """The whisk's end goes down in the bowl, not at its far rim, and crosses over the near
    rim: the bowl stays where it stood (it was pushed 8-15 cm back by every stir)."""
    assert run_skill(sim_robot, "MovePlatformToLandmark", {"target": "counter"}).outcome == "Success"
    hand = grasp(sim_robot, "whisk")
    bowl = sim_robot.world.object_position("salad_bowl").copy()
    assert (
        run_skill(sim_robot, "Stir", {"hand": hand, "tool": "whisk", "container": "salad_bowl"}).outcome
        == "Success"
    )
    assert ground_truth(sim_robot.world).objects["whisk"].held_by == hand
    assert ground_truth(sim_robot.world).objects["salad_bowl"].upright
    shift = float(np.linalg.norm(sim_robot.world.object_position("salad_bowl")[:2] - bowl[:2]))
    print(f"bowl shift {shift:.3f}")
    assert shift < 0.03, shift


@pytest.mark.slow
def test_stir_in_an_absent_container_is_object_not_found(sim_robot: SimRobot) -> None:
    assert run_skill(sim_robot, "MovePlatformToLandmark", {"target": "counter"}).outcome == "Success"
    hand = grasp(sim_robot, "whisk")
    sim_robot.faults.fire("remove_object:object=salad_bowl")
    res = run_skill(sim_robot, "Stir", {"hand": hand, "tool": "whisk", "container": "salad_bowl"})
    assert res.outcome == "ObjectNotFound", res.reason
    assert "Stir/Localize" in res.states and "Stir/Above" not in res.states
    truth = ground_truth(sim_robot.world).objects
    assert truth["whisk"].held_by == hand
    assert truth["salad_bowl"].region is None  # really gone from the kitchen


@pytest.mark.slow
def test_wipe_the_counter_keeps_the_sponge_in_hand(sim_robot: SimRobot) -> None:
    assert run_skill(sim_robot, "MovePlatformToLandmark", {"target": "counter"}).success
    hand = grasp(sim_robot, "sponge")
    res = run_skill(sim_robot, "Wipe", {"hand": hand, "tool": "sponge", "location": "counter"})
    assert res.outcome == "Success", res.reason
    assert "Wipe/Strokes" in res.states
    assert ground_truth(sim_robot.world).objects["sponge"].held_by == hand


@pytest.mark.slow
def test_wipe_strokes_the_sponge_over_the_counter(sim_robot: SimRobot) -> None:
    world = sim_robot.world
    assert run_skill(sim_robot, "MovePlatformToLandmark", {"target": "counter"}).success
    hand = grasp(sim_robot, "sponge")
    rubbed: list[np.ndarray] = []

    def record(w: KitchenWorld) -> None:
        if touches(w, "sponge", "counter"):
            rubbed.append(w.object_position("sponge").copy())

    world.add_ticker(record, 0.05, "rubbed")
    res = run_skill(sim_robot, "Wipe", {"hand": hand, "tool": "sponge", "location": "counter"})
    assert res.outcome == "Success", res.reason
    assert ground_truth(sim_robot.world).objects["sponge"].held_by == hand
    assert rubbed, "the sponge never touched the counter"
    # in contact along most of a 20 cm stroke
    assert float(np.ptp(np.array(rubbed)[:, :2], axis=0).max()) > 0.15


@pytest.mark.slow
def test_a_wipe_is_judged_by_what_the_camera_sees_on_the_counter(sim_robot: SimRobot) -> None:
    """On a dirty counter the strokes leave a band the camera reads clean; a wipe whose
    sponge strokes the air (pressed 6 cm above the counter) leaves it stained and fails."""
    from sim.dirt import spread_dirt

    assert run_skill(sim_robot, "MovePlatformToLandmark", {"target": "counter"}).success
    hand = grasp(sim_robot, "sponge")
    dirt = spread_dirt(sim_robot.world, "counter")
    air = run_skill(sim_robot, "Wipe", {"hand": hand, "tool": "sponge", "location": "counter", "press": 0.06})
    assert dirt.removed == 0
    assert air.outcome == "Failure" and "reads clean" in air.reason, air.reason
    res = run_skill(sim_robot, "Wipe", {"hand": hand, "tool": "sponge", "location": "counter"})
    assert res.outcome == "Success", res.reason
    assert dirt.area_removed >= 0.8 * 0.2 * 0.07  # the judge agrees: most of a stroke's strip


def test_wipe_with_an_empty_hand_fails(sim_robot: SimRobot) -> None:
    res = run_skill(sim_robot, "Wipe", {"hand": "right_hand", "tool": "sponge", "location": "counter"})
    assert res.outcome == "Failure"


@pytest.mark.slow
def test_grasp_juice_from_the_open_fridge(sim_robot: SimRobot) -> None:
    """The juice comes out of the packed shelf without sweeping the milk beside it over: the
    hand draws straight back before it carries the carton to the side."""
    sim_robot.world.set_door_angle("fridge_door", 1.75)  # set-up: the door stands open
    assert run_skill(sim_robot, "MovePlatformToLandmark", {"target": "fridge"}).outcome == "Success"
    milk = sim_robot.world.object_position("milk").copy()
    res = run_skill(sim_robot, "GraspObject", {"object": "juice", "location": "fridge_shelf"})
    assert res.outcome == "Success", res.states
    assert res.outputs["hand"] == "left_hand"  # the hinge side of the fridge door
    truth = ground_truth(sim_robot.world).objects
    assert truth["juice"].held_by == "left_hand"
    assert all(truth[o].upright for o in ("milk", "corn", "oil"))
    assert np.linalg.norm(sim_robot.world.object_position("milk") - milk) < 0.01


@pytest.mark.slow
def test_a_failed_fridge_grasp_leaves_the_robot_able_to_drive_and_grasp_again(
    skill_world: KitchenWorld, tmp_path: Path, prior_store: Path
) -> None:
    """Every seed: the blocked grasp fails with its reason, holds nothing, and the robot
    drives on. The grasp that follows reaches deep into the shelf at the arm's limit (the
    skills bench's fridge-shelf corn: 96 %), so a millimetre of noise decides a seed; it
    must succeed on two of three."""
    from skills.library import execute_operator

    grasped: list[str] = []
    for seed in (1000, 1001, 1002):
        with robot_on_seed(skill_world, tmp_path, prior_store, "dinner_fridge_open", seed) as robot:
            robot.world.set_door_angle("fridge_door", 1.85)
            assert run_skill(robot, "MovePlatformToLandmark", {"target": "fridge"}).success
            told_about(robot, "corn", (-1.95, 2.05, 1.0))
            robot.look_at(robot.world.object_position("corn").tolist())
            robot.perceive(0.5)
            # the open panel stands where the base would step for the right arm: the grasp fails ...
            res = execute_operator(robot, "grasp", ["robot", "right_hand", "corn", "fridge_shelf"])
            assert res.outcome == "Failure" and "Reposition" in res.reason, (seed, res.reason)
            assert ground_truth(robot.world).objects["corn"].held_by is None
            # ... and leaves the robot where the next skills can run
            assert run_skill(robot, "MovePlatformToLandmark", {"target": "fridge"}).success, seed
            res = execute_operator(robot, "grasp", ["robot", "left_hand", "corn", "fridge_shelf"])
            held = ground_truth(robot.world).objects["corn"].held_by == "left_hand"
            assert res.success == held, (seed, res.reason)  # no false success, no false failure
            if held:
                grasped.append(f"{seed}")
    assert len(grasped) >= 2, grasped


@pytest.mark.slow
def test_the_sponge_is_grasped_from_above_and_put_down_again(sim_robot: SimRobot) -> None:
    assert run_skill(sim_robot, "MovePlatformToLandmark", {"target": "counter"}).success
    res = run_skill(sim_robot, "GraspObject", {"object": "sponge"})
    assert res.success, res.reason
    assert "GraspObject/CloseRim" in res.states  # the path from above
    hand = str(res.outputs["hand"])
    assert ground_truth(sim_robot.world).objects["sponge"].held_by == hand
    res = run_skill(sim_robot, "PlaceObject", {"hand": hand, "object": "sponge", "location": "counter"})
    truth = ground_truth(sim_robot.world).objects["sponge"]
    assert res.success and truth.held_by is None and truth.on == "counter", res.reason


def test_stir_with_an_empty_hand_fails_and_nothing_moves(sim_robot: SimRobot) -> None:
    before = ground_truth(sim_robot.world).objects["salad_bowl"].position
    res = run_skill(sim_robot, "Stir", {"hand": "left_hand", "tool": "whisk", "container": "salad_bowl"})
    assert res.outcome == "Failure"
    assert np.allclose(ground_truth(sim_robot.world).objects["salad_bowl"].position, before, atol=0.005)


def test_hand_over_of_an_object_not_held_fails(sim_robot: SimRobot) -> None:
    assert run_skill(sim_robot, "MovePlatformToLandmark", {"target": "dining_table"}).outcome == "Success"
    res = run_skill(sim_robot, "HandOver", {"hand": "right_hand", "object": CUP, "receiver": "human_hand"})
    assert res.outcome == "Failure"
    assert res.states[-2].endswith("CheckHolding")
    assert "did not hold" in res.reason
    truth = ground_truth(sim_robot.world).objects[CUP]
    assert truth.held_by is None  # in no hand: neither the robot's nor human_hand
    assert truth.on == "sideboard"  # it stayed where it was


def test_scan_localizes_a_cup_memory_places_at_the_sideboard(sim_robot: SimRobot) -> None:
    world, memory = sim_robot.world, sim_robot.memory.working
    x, y, z = world.object_position(CUP)
    world.set_object_pose(CUP, (float(x) + 0.08, float(y) - 0.04, float(z)))  # set-up: moved a little
    world.step(0.3)
    truth = np.asarray(ground_truth(sim_robot.world).objects[CUP].position)
    before = memory.object(CUP)
    assert np.linalg.norm(np.asarray(before.pose.position) - truth) > 0.05  # the belief is off
    res = run_skill(sim_robot, "ScanForObject", {"objects": [CUP]})
    assert res.outcome == "Success" and CUP in res.outputs["found"]
    after = memory.object(CUP)
    assert np.linalg.norm(np.asarray(after.pose.position) - truth) < 0.01
    assert np.trace(after.covariance) < 0.01 * np.trace(before.covariance)


def test_scan_for_a_removed_cup_is_object_not_found(sim_robot: SimRobot) -> None:
    sim_robot.faults.fire(f"remove_object:object={CUP}")  # set-up: taken out of the kitchen
    assert sim_robot.memory.working.has_object(CUP)  # memory still places it on the sideboard
    res = run_skill(sim_robot, "ScanForObject", {"objects": [CUP]})
    assert res.outcome == "ObjectNotFound"
    assert CUP not in res.outputs["found"]
    assert "red_cup" in res.outputs["found"]  # the look went to the sideboard
    memory = sim_robot.memory.working  # not seen where believed: 0.9 certain before, now doubted
    assert not memory.has_object(CUP) or memory.object(CUP).existence < 0.5
    assert ground_truth(sim_robot.world).objects[CUP].region is None


@pytest.mark.slow
def test_close_door_held_open_fails(sim_robot: SimRobot) -> None:
    assert run_skill(sim_robot, "MovePlatformToLandmark", {"target": "fridge"}).outcome == "Success"
    assert run_skill(sim_robot, "OpenDoor", {"hand": "left_hand", "door": "fridge_door"}).outcome == "Success"
    angle = sim_robot.world.door_angle("fridge_door")

    def held_open(w: KitchenWorld) -> None:  # someone holds the door where it is
        w.set_door_angle("fridge_door", angle)

    sim_robot.world.add_ticker(held_open, 0.002, "held_door")
    res = run_skill(sim_robot, "CloseDoor", {"hand": "left_hand", "door": "fridge_door"})
    assert res.outcome == "Failure"
    assert ground_truth(sim_robot.world).doors["fridge_door"].open


@pytest.mark.slow
@pytest.mark.parametrize("behind", [0.13, 0.21])
def test_pour_steps_the_bottle_out_of_the_cameras_view_and_pours_the_oil(
    sim_robot: SimRobot, behind: float
) -> None:
    """The oil bottle in the carry pose hid the bowl behind it on every look; Pour's Localize
    moves the carrying hand across the line of sight, sees the bowl, and the tall bottle's
    particles land in it. Meanwhile perception must not count the hidden bowl as missed
    (at 21 cm its centre showed past the bottle and memory dropped it within half a second)."""
    world = sim_robot.world
    hand = grasp_from_the_counter(sim_robot, "oil", 1.09)
    # set-up: the bowl stands on the counter behind the carried bottle, as the camera sees it
    eye, oil = np.asarray(sim_robot.head_position()), world.object_position("oil")
    away = (oil - eye)[:2] / np.linalg.norm((oil - eye)[:2])
    x, y = oil[:2] + behind * away
    world.set_object_pose("salad_bowl", (float(x), float(y), 0.96))
    world.step(0.5)
    from knowledge.geometry import Pose

    memory = sim_robot.memory.working  # the robot saw it there before it lifted the bottle
    memory.remove_object("salad_bowl")
    memory.add_object(
        "salad_bowl",
        "bowl",
        Pose.make(tuple(world.object_position("salad_bowl"))),
        np.eye(3) * 1e-4,
        time=memory.time,
    )
    sim_robot.look_at(world.object_position("salad_bowl").tolist())
    hidden = sim_robot.perception.visible_shares()["salad_bowl"]
    assert hidden < sim_robot.perception.config.min_visible, hidden  # the bottle hides it
    sim_robot.wait(1.0)  # ten perception cycles: hidden, so not counted as missed
    assert memory.has_object("salad_bowl") and memory.object("salad_bowl").existence > 0.9
    res = run_skill(
        sim_robot, "Pour", {"hand": hand, "source": "oil", "target": "salad_bowl", "ingredient": "oil"}
    )
    assert "Pour/Point" in res.states, res.reason  # Localize saw the bowl
    assert memory.has_object("salad_bowl")
    assert "oil" in ground_truth(sim_robot.world).objects["salad_bowl"].contains, res.reason
    assert ground_truth(sim_robot.world).objects["oil"].held_by == hand
