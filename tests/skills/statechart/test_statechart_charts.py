"""The shipped charts run: BringObject end to end with observers, timers and profiles."""

from __future__ import annotations

import time

from skills.charts import default_registry
from skills.statechart.clock import SimulatedClock, WallClock
from skills.statechart.interpreter import Interpreter
from skills.statechart.io import load_profiles
from skills.statechart.listeners import Recorder, TransitionTaken
from skills.statechart.observers import Observer

CUP_POSE = {"position": [1.0, 0.2, 0.8], "orientation": [1.0, 0.0, 0.0, 0.0]}


def bring(profile: str = "simulation", clock: SimulatedClock | None = None) -> tuple[Interpreter, Observer]:
    reg = default_registry()
    hand = Observer("hand", {"pose": "pose", "force": "vector3", "closed": "bool"})
    it = Interpreter(
        reg.load("BringObjectSkeleton"),
        observers=[hand],
        clock=clock or SimulatedClock(),
        profiles=load_profiles(reg.path("BringObjectSkeleton")),
        profile=profile,
    )
    return it, hand


def test_bring_object_runs_end_to_end_on_events_and_observer_data() -> None:
    it, hand = bring()
    rec = Recorder()
    it.attach(rec)
    it.start({"object": "green_cup", "destination": "dining_table", "object_pose": CUP_POSE})
    move = it.snapshot().get("BringObject/MoveToObject")
    assert dict(move.inputs) == {"target": "green_cup", "speed": 0.5, "timeout": 20.0}
    it.send("arrived")
    assert it.configuration[-1] == "BringObject/Grasp/Approach"
    hand.update(pose={"position": [1.0, 0.2, 0.9], "orientation": [1.0, 0.0, 0.0, 0.0]})
    assert it.configuration[-1] == "BringObject/Grasp/Approach"  # 10 cm away: not reached
    hand.update(pose={"position": [1.0, 0.21, 0.8], "orientation": [1.0, 0.0, 0.0, 0.0]})
    assert it.configuration[-1] == "BringObject/Grasp/Close"
    hand.update(force=[0.0, 6.0, 0.0], closed=True)
    assert it.configuration[-1] == "BringObject/MoveToDestination"
    assert it.snapshot().get("BringObject").locals["grasp_pose"] == CUP_POSE
    it.send("arrived")
    place = it.snapshot().get("BringObject/Place")
    assert dict(place.inputs) == {"location": "dining_table", "position": [1.0, 0.2, 0.8]}
    it.send("placed")
    assert it.outcome == "Succeeded"
    assert [t.target for t in rec.of(TransitionTaken)][-1] == "BringObject/Succeeded"


def test_the_profile_sets_the_timeout_that_fails_the_approach() -> None:
    clock = SimulatedClock()
    sim, _ = bring("simulation", clock)
    real, _ = bring("armar", clock)
    sim.start({"object": "cup", "destination": "table"})
    real.start({"object": "cup", "destination": "table"})
    clock.advance(20.5)
    assert sim.outcome == "Failed"  # simulation: 20 s
    assert not real.finished  # armar: 60 s
    clock.advance(40)
    assert real.outcome == "Failed"


def test_wall_clock_timers_fire_on_their_own_thread() -> None:
    clock = WallClock()
    fired: list[float] = []
    t0 = clock.now()
    clock.call_later(0.05, lambda: fired.append(clock.now() - t0))
    cancelled = clock.call_later(0.02, lambda: fired.append(-1.0))
    cancelled.cancel()
    deadline = time.monotonic() + 2
    while not fired and time.monotonic() < deadline:
        time.sleep(0.005)
    assert fired and fired[0] >= 0.05 - 1e-3
    time.sleep(0.03)
    assert -1.0 not in fired


def test_demo_loop_guard_compares_two_parameters() -> None:
    chart = default_registry().load("DemoLoop")
    done = Interpreter(chart).start({"limit": 0})
    loops = Interpreter(chart).start({"limit": 5})
    for _ in range(6):  # A -> B1 -> B2 -> B3 -> Finished -> C, then C's guarded exit
        done.send("next")
        loops.send("next")
    assert done.outcome == "Done" and done.outputs == {"laps": 0}
    assert loops.configuration == ("DemoLoop", "DemoLoop/A")
