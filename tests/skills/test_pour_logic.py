"""Where Pour holds the source: the mouth-based offset and the lowest height that clears the rim."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from knowledge.geometry import Pose
from knowledge.memory import RobotMemory
from skills.errors import NoPourHeight
from skills.interface import ContentsReading, WristReading
from skills.library import run_skill
from skills.pour import PourGeometry, lowest_pour_height
from tests.skills.recording_robot import RecordingRobot, StateStub

BOWL = (1.85, 2.1, 0.96)  #: the salad bowl on the counter (the scenario's place)


def _bowl_and(**source: float) -> PourGeometry:
    """The salad bowl (12 cm radius, 12 cm high) with a source of the given extent."""
    return PourGeometry(radius=0.12, rim=0.06, base=-0.06, roll=2.3, **source)


@given(
    st.floats(0.06, 0.3),  # offset
    st.floats(0.03, 0.15),  # mouth
    st.floats(0.03, 0.18),  # bottom
    st.floats(0.02, 0.05),  # girth
    st.floats(0.0, 0.05),  # clear
)
def test_the_lowest_pour_height_clears_the_rim_and_a_step_lower_does_not(
    offset: float, mouth: float, bottom: float, girth: float, clear: float
) -> None:
    geometry = _bowl_and(offset=offset, mouth=mouth, bottom=bottom, girth=girth)
    gap = 0.01
    hand = lowest_pour_height(geometry, clear, gap)
    assert geometry.clears_rim(hand, gap)
    floor = (geometry.base if geometry.beside(gap) else geometry.rim) + clear + bottom
    assert hand >= floor - 1e-9  # the bottom never below the rim (passing over) or the base (beside)
    lower = hand - 0.005
    assert lower < floor - 1e-9 or not geometry.clears_rim(lower, gap)


def test_a_bottle_beside_the_rim_pours_from_lower_than_one_passing_over_it() -> None:
    """The oil bottle's mouth 13 cm over the rim threw its particles over the far rim; beside
    the bowl it may come down until its neck would touch the rim while it rolls."""
    bottle = dict(mouth=0.11, bottom=0.15, girth=0.035)
    beside = _bowl_and(offset=0.17, **bottle)
    over = _bowl_and(offset=0.12, **bottle)
    assert beside.beside(0.01) and not over.beside(0.01)
    low, high = lowest_pour_height(beside, 0.03, 0.01), lowest_pour_height(over, 0.03, 0.01)
    assert high >= 0.06 + 0.03 + 0.15  # its bottom over the rim
    assert low < high - 0.05
    assert low - 0.15 < 0.06  # the bottom below the rim, beside the bowl


def test_the_neck_must_pass_over_the_rim_while_rolling() -> None:
    """Lowered to its base, the rolled bottle's neck would cross the rim's circle below its top."""
    beside = _bowl_and(offset=0.17, mouth=0.11, bottom=0.15, girth=0.035)
    assert not beside.clears_rim(-0.06 + 0.15, 0.01)
    assert beside.clears_rim(lowest_pour_height(beside, 0.0, 0.01), 0.01)


def test_a_source_too_wide_to_clear_the_rim_at_any_height_is_named() -> None:
    wide = _bowl_and(offset=0.0, mouth=0.1, bottom=0.1, girth=5.0)
    with pytest.raises(NoPourHeight, match=r"from 0.190 m to 2.190 m .*girth=5.0.*a smaller 'angle'"):
        lowest_pour_height(wide, 0.03, 0.01)


def _pour_target(memory: RobotMemory, source: str, cls: str) -> tuple[float, float, float]:
    """Run Pour with ``source`` (of class ``cls``) in the left hand; where the hand tilted it from."""
    memory.working.add_object(
        source, cls, Pose.make((1.9, 1.7, 1.1)), np.eye(3) * 1e-4, existence=1.0, time=memory.working.time
    )
    memory.working.attach(source, "left_hand", memory.working.time)
    robot = RecordingRobot(
        memory, base=(2.0, 1.25, math.pi / 2), visible=("salad_bowl",), positions={"salad_bowl": BOWL}
    )
    robot.hold("left_hand")
    robot.wrist_load = 9.0  # a tared wrist carrying the full bottle or can
    run_skill(robot, "Pour", {"hand": "left_hand", "source": source, "target": "salad_bowl"})
    tilt = robot.names().index("move_arm_joints")
    moves = [c for c in robot.calls[:tilt] if c[0] == "move_hand"]
    assert moves, robot.names()
    return moves[-1][1][1]


def test_a_long_bottle_is_held_farther_out_and_lower_than_a_can(fresh_memory: RobotMemory) -> None:
    """The mouth, not the hand, comes to rest short of the centre: a 26 cm bottle's mouth
    swings farther, so its hand is farther out (on the side away from where the mouth goes)."""
    oil = _pour_target(fresh_memory, "oil", "cooking_oil_bottle")
    fresh_memory.working.remove_object("oil")
    corn = _pour_target(fresh_memory, "corn", "can_of_corn")
    # the robot faces +y, so its left is -x: the left hand's mouth swings to -x, the hand stays at +x
    assert 0.085 < corn[0] - BOWL[0] < oil[0] - BOWL[0] - 0.03
    assert abs(oil[1] - BOWL[1]) < 1e-6 and abs(corn[1] - BOWL[1]) < 1e-6
    assert oil[2] - BOWL[2] - 0.15 < 0.06  # the bottle's bottom below the rim: beside the bowl
    assert corn[2] - BOWL[2] - 0.055 >= 0.06 + 0.03 - 1e-6  # the can's bottom over the rim


class _PourWatcher(RecordingRobot):
    """After a pour of the oil: the tared wrist weighs the bottle ``poured`` portions lighter
    than before, and the camera sees ``seen`` grains in the bowl, reaching ``view`` of it."""

    PORTION = 0.0046 * 9.81

    def __init__(
        self, memory: RobotMemory, poured: int, seen: int, view: float = 1.0, spilled: int = 0
    ) -> None:
        super().__init__(memory)
        self.hold("left_hand")
        self.after = 9.0 - poured * self.PORTION
        self.seen, self.view, self.spilled = seen, view, spilled

    def wrist(self, hand: str) -> WristReading:
        return WristReading(hand, (0.0, 0.0, -self.after), (0.0, 0.0, 0.0), True)

    def perceive_contents(self, container: str) -> ContentsReading:
        return ContentsReading(container, self.seen, self.view, self.spilled)


def _verify(
    memory: RobotMemory, poured: int, seen: int, view: float = 1.0, spilled: int = 0
) -> tuple[str, bool, str]:
    from skills.pour import VerifyPour

    if not memory.working.has_object("oil"):
        memory.working.add_object(
            "oil",
            "cooking_oil_bottle",
            Pose.make((1.9, 1.7, 1.1)),
            np.eye(3) * 1e-4,
            time=memory.working.time,
        )
    robot = _PourWatcher(memory, poured, seen, view, spilled)
    ctx = StateStub(
        "Verify",
        hand="left_hand",
        source="oil",
        target="salad_bowl",
        ingredient="oil",
        before=8,
        load=9.0,
        seen=0,
        view=1.0,
        min_share=0.8,
        min_contained=3,
    )
    event = VerifyPour().act(ctx, robot)  # type: ignore[arg-type]
    return event, bool(memory.working.holds("contains", ("salad_bowl", "oil"))), str(ctx.output["by"])


def test_a_pour_short_of_its_share_still_tells_memory_the_bowl_holds_the_oil(
    fresh_memory: RobotMemory,
) -> None:
    """All 8 left the bottle, 6 are seen in the bowl: the pour fails (75 % < 80 %), but the
    bowl holds oil (3 or more); memory had kept believing it empty and the replan poured the
    emptied bottle again."""
    assert _verify(fresh_memory, 8, 6)[:2] == ("NotPoured", True)


def test_two_grains_in_the_bowl_are_not_oil_in_it(fresh_memory: RobotMemory) -> None:
    assert _verify(fresh_memory, 8, 2)[:2] == ("NotPoured", False)


def test_a_full_pour_is_poured_and_told(fresh_memory: RobotMemory) -> None:
    assert _verify(fresh_memory, 8, 8)[:2] == ("Poured", True)


def test_grains_seen_never_count_for_more_than_the_weight_lost(fresh_memory: RobotMemory) -> None:
    """The camera sees 8 grains but the bottle is only 2 portions lighter: 2 were poured."""
    assert _verify(fresh_memory, 2, 8)[:2] == ("NotPoured", False)


def test_grains_seen_spilled_beside_the_bowl_did_not_arrive(fresh_memory: RobotMemory) -> None:
    """The rim hides the inside; all 8 left the bottle and 3 lie beside the bowl: 5 are in it."""
    event, told, by = _verify(fresh_memory, 8, 0, view=0.3, spilled=3)
    assert (event, told) == ("NotPoured", True)
    assert "less 3 grains seen spilled" in by


def test_a_hidden_inside_is_judged_by_weight_alone_and_says_so(fresh_memory: RobotMemory) -> None:
    event, told, by = _verify(fresh_memory, 8, 0, view=0.1)
    assert (event, told) == ("Poured", True)
    assert by.startswith("weight, less 0 grains") and "rim hid" in by


def _point(memory: RobotMemory, bowl_turn: float) -> tuple[str, list[str]]:
    """PourPoint for a held cup over the salad bowl, memory seeing the bowl turned
    ``bowl_turn`` [rad] about x from standing; the event and the state's notes."""
    from skills.library import SIM_PROFILE, skill_profiles
    from skills.pour import PourPoint

    bowl = memory.working.object("salad_bowl")
    turned = (math.cos(bowl_turn / 2), math.sin(bowl_turn / 2), 0.0, 0.0)
    memory.working.localize("salad_bowl", Pose.make(bowl.pose.position, turned), 1.0, memory.working.time)
    robot = RecordingRobot(memory, base=(1.85, 1.45, math.pi / 2))
    defaults = dict(skill_profiles().defaults_for(SIM_PROFILE, "PourPoint"))
    ctx = StateStub(
        "Point",
        hand="left_hand",
        target=list(bowl.pose.position),
        source="green_cup",
        container="salad_bowl",
        **defaults,
    )
    event = PourPoint().act(ctx, robot)  # type: ignore[arg-type]
    return event, ctx.notes


def test_a_bowl_lying_on_its_side_is_not_poured_into(fresh_memory: RobotMemory) -> None:
    """Memory sees the bowl knocked onto its side (80 degrees): the pour stops before the
    bottle moves; on demo seed 7 the oil went past such a bowl onto the floor."""
    event, notes = _point(fresh_memory, math.radians(80.0))
    assert event == "Tipped"
    assert "salad_bowl" in notes[0] and "80 degrees" in notes[0]


def test_a_bowl_standing_a_little_askew_is_poured_into(fresh_memory: RobotMemory) -> None:
    event, _ = _point(fresh_memory, math.radians(10.0))
    assert event == "Chosen"
