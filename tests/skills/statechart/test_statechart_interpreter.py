"""Execution semantics: phase order, recursive entry, break vs exit, end states, data flow."""

from __future__ import annotations

import threading
import time

import pytest

from skills.statechart.behaviour import Converter, Extensions, StateBehaviour, StateContext, TransitionData
from skills.statechart.builder import (
    ChartBuilder,
    constant,
    from_event,
    from_output,
    from_parent_input,
    from_parent_local,
    param,
    to_parent_local,
    to_parent_output,
)
from skills.statechart.clock import SimulatedClock
from skills.statechart.errors import InterpreterError, ParameterMappingError, UnknownParameter
from skills.statechart.interpreter import Interpreter
from skills.statechart.listeners import EventDropped, Recorder, StateFailed, TransitionTaken
from skills.statechart.model import MappingSpec
from tests.skills.statechart.sc_helpers import PhaseLog, extensions_with, nested_chart, recording_behaviour


def run_nested(with_break: bool = True) -> tuple[Interpreter, PhaseLog]:
    log = PhaseLog()
    ext = extensions_with({"Rec": recording_behaviour(log, with_break=with_break)})
    chart = nested_chart("Rec")
    it = Interpreter(chart, extensions=ext)
    return it, log


def test_entering_the_root_enters_initial_substates_recursively_parent_first() -> None:
    it, log = run_nested()
    it.start()
    assert it.configuration == ("Root", "Root/Outer", "Root/Outer/Mid", "Root/Outer/Mid/Leaf")
    assert log.records == [
        ("enter", "Root"),
        ("enter", "Root/Outer"),
        ("enter", "Root/Outer/Mid"),
        ("enter", "Root/Outer/Mid/Leaf"),
    ]


def test_event_at_a_higher_level_breaks_active_substates_leaf_first_and_exits_the_source() -> None:
    it, log = run_nested()
    it.start()
    log.records.clear()
    it.send("go")
    assert log.records == [
        ("break", "Root/Outer/Mid/Leaf"),
        ("break", "Root/Outer/Mid"),
        ("exit", "Root/Outer"),
        ("enter", "Root/Other"),
    ]
    assert it.configuration == ("Root", "Root/Other")


def test_on_break_falls_back_to_on_exit() -> None:
    it, log = run_nested(with_break=False)
    it.start()
    log.records.clear()
    it.send("go")
    assert [p for p, _ in log.records] == ["exit", "exit", "exit", "enter"]


def test_end_states_trigger_the_parents_transition_up_to_the_chart_outcome() -> None:
    it, log = run_nested()
    rec = Recorder()
    it.attach(rec)
    it.start()
    it.send("finish")
    # Leaf -> MidDone ends Mid -> Mid's transition to OuterDone ends Outer -> Finished ends the chart
    taken = [(t.source, t.event, t.target) for t in rec.of(TransitionTaken)]
    assert taken == [
        ("Root/Outer/Mid/Leaf", "finish", "Root/Outer/Mid/MidDone"),
        ("Root/Outer/Mid", "MidDone", "Root/Outer/OuterDone"),
        ("Root/Outer", "OuterDone", "Root/Finished"),
    ]
    assert it.finished and it.outcome == "Finished"
    assert it.configuration == ()
    # states completed through their end state exit normally (no break)
    assert ("break", "Root/Outer/Mid") not in log.records
    assert log.phases("Root/Outer/Mid") == ["enter", "exit"]
    assert log.phases("Root") == ["enter", "exit"]


def test_every_phase_runs_once_per_visit_and_run_runs_in_its_own_thread() -> None:
    log = PhaseLog()
    started = threading.Event()
    threads: list[str] = []

    class Worker(StateBehaviour):
        def on_enter(self, ctx: StateContext) -> None:
            log.add("enter", ctx.path)

        def run(self, ctx: StateContext) -> None:
            threads.append(threading.current_thread().name)
            log.add("run", ctx.path)
            started.set()
            ctx.cancelled.wait(5)
            log.add("run-cancelled", ctx.path)

        def on_exit(self, ctx: StateContext) -> None:
            log.add("exit", ctx.path)

    b = ChartBuilder("W")
    b.state("W").substate("Work", "Job").end("Done").initial("Work").transition("Work", "stop", "Done")
    b.state("Job", behaviour="Worker")
    ext = extensions_with({"Worker": Worker})
    it = Interpreter(b.build(ext), extensions=ext).start()
    assert started.wait(2)
    it.send("stop")
    deadline = time.monotonic() + 2
    while "run-cancelled" not in [p for p, _ in log.records] and time.monotonic() < deadline:
        time.sleep(0.005)
    assert [p for p, _ in log.records][:3] == ["enter", "run", "exit"]
    assert "run-cancelled" in [p for p, _ in log.records]
    assert threads and threads[0] != threading.current_thread().name


def test_events_from_a_left_state_are_dropped_as_stale() -> None:
    contexts: list[StateContext] = []

    class Keep(StateBehaviour):
        def on_enter(self, ctx: StateContext) -> None:
            contexts.append(ctx)

    b = ChartBuilder("S")
    r = b.state("S")
    r.substate("A", "K").substate("B", "K").substate("C", "K").initial("A")
    r.transition("A", "next", "B").transition("B", "next", "C").transition("C", "next", "A")
    b.state("K", behaviour="Keep")
    ext = extensions_with({"Keep": Keep})
    it = Interpreter(b.build(ext), extensions=ext)
    rec = Recorder()
    it.attach(rec)
    it.start()
    first_a = contexts[0]
    first_a.emit("next")
    assert it.configuration[-1] == "S/B"
    first_a.emit("next")  # A was left: this must not move B on
    assert it.configuration[-1] == "S/B"
    dropped = rec.of(EventDropped)
    assert dropped and dropped[-1].reason == "state already left" and dropped[-1].target == "S/A"
    it.send("next", target="S/A")  # by path: A is not active
    assert it.configuration[-1] == "S/B"


def chart_with_every_mapping_source() -> tuple[ChartBuilder, Extensions]:
    class Producer(StateBehaviour):
        def on_enter(self, ctx: StateContext) -> None:
            ctx.set_output("made", 7)
            ctx.set_output("where", {"position": [1.0, 2.0, 3.0], "orientation": [1.0, 0.0, 0.0, 0.0]})

    b = ChartBuilder("M")
    r = b.state(
        "M",
        inputs=[param("given", "str")],
        locals=[param("counter", "int", default=41), param("kept", "int", optional=True)],
        outputs=[param("result", "int", optional=True)],
    )
    r.substate("P", "Producer").substate("C", "Consumer").end("Done")
    r.initial("P")
    r.transition(
        "P",
        "next",
        "C",
        [
            from_output("made", "from_output"),
            from_parent_input("given", "from_input"),
            from_parent_local("counter", "from_local"),
            constant(2.5, "constant"),
            from_event("tag", "from_event"),
            from_output("where", "position", via="position_of"),
            to_parent_local("made", "kept"),
            to_parent_output("made", "result"),
        ],
    )
    r.transition("C", "next", "Done")
    b.state(
        "Producer",
        outputs=[param("made", "int", optional=True), param("where", "pose", optional=True)],
        behaviour="Producer",
    )
    b.state(
        "Consumer",
        inputs=[
            param("from_output", "int"),
            param("from_input", "str"),
            param("from_local", "int"),
            param("constant", "float"),
            param("from_event", "str"),
            param("position", "vector3"),
        ],
    )
    return b, extensions_with({"Producer": Producer})


def test_every_mapping_source_and_target_reaches_its_destination() -> None:
    b, ext = chart_with_every_mapping_source()
    it = Interpreter(b.build(ext), extensions=ext).start({"given": "cup"})
    it.send("next", {"tag": "hello"})
    snap = it.snapshot()
    consumer = snap.get("M/C")
    assert dict(consumer.inputs) == {
        "from_output": 7,
        "from_input": "cup",
        "from_local": 41,
        "constant": 2.5,
        "from_event": "hello",
        "position": [1.0, 2.0, 3.0],
    }
    assert snap.get("M").locals["kept"] == 7
    it.send("next")
    assert it.outcome == "Done" and it.outputs == {"result": 7}


def test_an_event_payload_of_the_wrong_type_becomes_a_failure_not_a_crash() -> None:
    b, ext = chart_with_every_mapping_source()
    it = Interpreter(b.build(ext), extensions=ext)
    rec = Recorder()
    it.attach(rec)
    it.start({"given": "cup"})
    it.send("next", {"tag": 3})
    assert it.finished and it.outcome == "failure"
    assert "from_event" in (it.error or "")
    assert rec.of(StateFailed)


def test_parameters_are_reset_when_a_state_is_left() -> None:
    class Counter(StateBehaviour):
        def on_enter(self, ctx: StateContext) -> None:
            assert ctx.local["count"] == 0, "a new visit must start from the default"
            ctx.local["count"] += 1
            ctx.set_output("seen", ctx.local["count"])

    b = ChartBuilder("R")
    r = b.state("R")
    r.substate("A", "Count").substate("B", "Count").initial("A")
    r.transition("A", "next", "B").transition("B", "next", "A")
    b.state(
        "Count",
        locals=[param("count", "int", default=0)],
        outputs=[param("seen", "int", optional=True)],
        behaviour="Counter",
    )
    ext = extensions_with({"Counter": Counter})
    it = Interpreter(b.build(ext), extensions=ext).start()
    for _ in range(4):
        it.send("next")
        assert it.snapshot().states[-1].locals == {"count": 1}
    assert not it.finished


def test_transition_function_converts_on_the_way() -> None:
    def pose_to_height(data: TransitionData) -> None:
        data.target_input["height"] = (
            float(data.source_output["pose"]["position"][2]) + data.parent_local["offset"]
        )

    b = ChartBuilder("T")
    r = b.state("T", locals=[param("offset", "float", default=0.5)])
    r.substate("A", "Src").substate("B", "Dst").initial("A")
    r.transition("A", "next", "B", function="pose_to_height")
    b.state("Src", outputs=[param("pose", "pose", optional=True)], behaviour="Src")
    b.state("Dst", inputs=[param("height", "float")])

    class Src(StateBehaviour):
        def on_enter(self, ctx: StateContext) -> None:
            ctx.set_output("pose", {"position": [0.0, 0.0, 1.25], "orientation": [1.0, 0.0, 0.0, 0.0]})

    ext = extensions_with({"Src": Src})
    ext.functions.register_function("pose_to_height", pose_to_height, provides=["height"])
    it = Interpreter(b.build(ext), extensions=ext).start()
    it.send("next")
    assert it.snapshot().get("T/B").inputs == {"height": 1.75}


def test_user_converter_is_type_checked_at_load_and_applied_at_run_time() -> None:
    ext = Extensions.default()
    ext.functions.register_converter(Converter("count_chars", len, "str", "int"))
    b = ChartBuilder("C")
    r = b.state("C", inputs=[param("word", "str")])
    r.substate("A", "N").initial("A", [from_parent_input("word", "n", via="count_chars")])
    b.state("N", inputs=[param("n", "int")])
    it = Interpreter(b.build(ext), extensions=ext).start({"word": "kitchen"})
    assert it.snapshot().get("C/A").inputs == {"n": 7}


def test_guards_choose_between_transitions_on_the_same_event() -> None:
    b = ChartBuilder("G")
    r = b.state("G")
    r.substate("A", "S").substate("Small", "S").substate("Large", "S").initial("A")
    r.transition("A", "size", "Small", guard="event.value < 10")
    r.transition("A", "size", "Large", guard="event.value >= 10")
    b.state("S")
    chart = b.build()
    it = Interpreter(chart).start()
    it.send("size", {"value": 3})
    assert it.configuration[-1] == "G/Small"
    it2 = Interpreter(chart).start()
    it2.send("size", {"value": 30})
    assert it2.configuration[-1] == "G/Large"
    it3 = Interpreter(chart).start()
    it3.send("size", {})  # a guard on a missing field is false: no transition
    assert it3.configuration[-1] == "G/A"


def test_timers_fire_for_the_state_that_started_them_only() -> None:
    clock = SimulatedClock()
    b = ChartBuilder("T")
    r = b.state("T")
    r.substate("Wait", "W", timers=[("timeout", "delay")]).substate("Other", "W").end("TimedOut")
    r.initial("Wait", [constant(2.0, "delay")])
    r.transition("Wait", "timeout", "TimedOut").transition("Wait", "skip", "Other")
    r.transition("Other", "timeout", "TimedOut")
    b.state("W", inputs=[param("delay", "float", default=1.0)])
    chart = b.build()
    it = Interpreter(chart, clock=clock).start()
    clock.advance(1.5)
    assert not it.finished
    clock.advance(1.0)
    assert it.outcome == "TimedOut"
    it2 = Interpreter(chart, clock=clock).start()
    it2.send("skip")  # leaving Wait cancels its timer; Other must not receive it
    clock.advance(5)
    assert it2.configuration[-1] == "T/Other"


def test_exception_in_on_enter_becomes_the_failure_event_of_that_state() -> None:
    class Broken(StateBehaviour):
        def on_enter(self, ctx: StateContext) -> None:
            raise RuntimeError("gripper offline")

    b = ChartBuilder("F")
    r = b.state("F")
    r.substate("A", "Broken").end("Failed").initial("A").transition("A", "failure", "Failed")
    b.state("Broken", behaviour="Broken")
    ext = extensions_with({"Broken": Broken})
    it = Interpreter(b.build(ext), extensions=ext).start()
    assert it.outcome == "Failed"


def test_an_exception_the_fatal_predicate_calls_a_bug_stops_the_chart_without_its_failure_event() -> None:
    class Broken(StateBehaviour):
        def on_enter(self, ctx: StateContext) -> None:
            raise AttributeError("no such attribute")

    class Refused(StateBehaviour):
        def on_enter(self, ctx: StateContext) -> None:
            raise RuntimeError("gripper offline")

    def chart_of(behaviour: type[StateBehaviour]) -> tuple[Interpreter, Recorder]:
        b = ChartBuilder("F")
        r = b.state("F")
        r.substate("A", "Leaf").end("Failed").initial("A").transition("A", "failure", "Failed")
        b.state("Leaf", behaviour="Leaf")
        ext = extensions_with({"Leaf": behaviour})
        it = Interpreter(b.build(ext), extensions=ext, fatal=lambda exc: isinstance(exc, AttributeError))
        rec = Recorder()
        it.attach(rec)
        return it.start(), rec

    it, rec = chart_of(Broken)
    assert it.finished and it.outcome is None and it.configuration == ()
    assert isinstance(it.exception, AttributeError)
    assert it.error == "on_enter of F/A raised AttributeError: no such attribute"
    assert not any(isinstance(e, TransitionTaken) for e in rec.events)  # A --failure--> Failed not taken
    it, _ = chart_of(Refused)  # not fatal: the state's failure event, as without the predicate
    assert it.outcome == "Failed" and it.exception is None


def test_concurrent_events_from_two_threads_take_each_transition_once() -> None:
    log = PhaseLog()
    ext = extensions_with({"Rec": recording_behaviour(log)})
    b = ChartBuilder("Race")
    r = b.state("Race")
    r.substate("A", "Leafy").substate("B", "Leafy").initial("A")
    r.transition("A", "next", "B").transition("B", "next", "A")
    b.state("Leafy", behaviour="Rec")
    it = Interpreter(b.build(ext), extensions=ext)
    rec = Recorder()
    it.attach(rec)
    it.start()
    n = 2000
    barrier = threading.Barrier(2)

    def pump() -> None:
        barrier.wait()
        for _ in range(n):
            it.send("next")

    threads = [threading.Thread(target=pump) for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert it.wait_for(lambda i: i.transitions_taken == 2 * n, timeout=5)
    assert it.transitions_taken == 2 * n
    # every activation entered once and exited once, strictly alternating per state instance
    entered = [e.activation for e in rec.events if e.kind == "state_entered"]
    exited = [e.activation for e in rec.events if e.kind == "state_exited"]
    assert len(entered) == len(set(entered)) == 2 * n + 2
    assert len(exited) == len(set(exited)) == 2 * n
    assert len(log.records) == 1 + 2 * n * 2
    assert it.configuration[-1] == "Race/A"


def test_start_rejects_unknown_inputs_and_missing_required_ones() -> None:
    b, ext = chart_with_every_mapping_source()
    chart = b.build(ext)
    with pytest.raises(UnknownParameter, match="givn"):
        Interpreter(chart, extensions=ext).start({"givn": "x"})
    with pytest.raises(ParameterMappingError, match="'given'"):
        Interpreter(chart, extensions=ext).start({})
    it = Interpreter(chart, extensions=ext).start({"given": "x"})
    with pytest.raises(InterpreterError):
        it.start({"given": "x"})


def test_dynamic_state_morphs_into_the_state_named_by_its_input() -> None:
    b = ChartBuilder("D")
    r = b.state("D", inputs=[param("which", "str")])
    r.dynamic("Any", "state").end("Done").end("Bad")
    r.initial("Any", [from_parent_input("which", "state"), constant(4, "n")])
    r.transition("Any", "Finished", "Done").transition("Any", "failure", "Bad")
    inner = b.state("Counting", inputs=[param("n", "int")])
    inner.substate("Step", "Leaf").end("Finished").initial("Step").transition("Step", "go", "Finished")
    b.state("Leaf")
    b.state("Typed", inputs=[param("n", "str")])
    chart = b.build()
    it = Interpreter(chart).start({"which": "Counting"})
    assert it.configuration == ("D", "D/Any", "D/Any/Step")
    assert it.snapshot().get("D/Any").state == "Counting"
    it.send("go")
    assert it.outcome == "Done"
    # parameters are verified on entry: 'n' must be a str for Typed
    it2 = Interpreter(chart).start({"which": "Typed"})
    assert it2.outcome == "Bad"
    it3 = Interpreter(chart).start({"which": "Nope"})
    assert it3.outcome == "Bad"


def _spreading_chart(*extra: MappingSpec) -> ChartBuilder:
    b = ChartBuilder("S")
    r = b.state("S", inputs=[param("which", "str"), param("args", "dict")])
    r.dynamic("Any", "state", spread_input="inputs").end("Done").end("Bad")
    r.initial("Any", [from_parent_input("which", "state"), from_parent_input("args", "inputs"), *extra])
    r.transition("Any", "Finished", "Done").transition("Any", "failure", "Bad")
    inner = b.state("Fetch", inputs=[param("thing", "str"), param("n", "int", default=1)])
    inner.substate("Step", "Leaf").end("Finished").initial("Step").transition("Step", "go", "Finished")
    b.state("Leaf")
    return b


def test_dynamic_state_spreads_a_dict_input_into_the_state_it_becomes() -> None:
    """The parent maps one dict; its entries become inputs of a state whose keys it never names."""
    chart = _spreading_chart().build()
    it = Interpreter(chart).start({"which": "Fetch", "args": {"thing": "cup", "n": 3}})
    assert dict(it.snapshot().get("S/Any").inputs) == {"thing": "cup", "n": 3}
    it.send("go")
    assert it.outcome == "Done"
    # defaults still apply; a spread entry the state does not declare, a required input
    # left out or a wrong type fails the dynamic state on entry
    it = Interpreter(chart).start({"which": "Fetch", "args": {"thing": "cup"}})
    assert dict(it.snapshot().get("S/Any").inputs) == {"thing": "cup", "n": 1}
    rec = Recorder()
    bad = Interpreter(chart)
    bad.attach(rec)
    bad.start({"which": "Fetch", "args": {"thing": "cup", "colour": "red"}})
    assert bad.outcome == "Bad"
    [failed] = rec.of(StateFailed)
    assert "'colour'" in failed.error and "no such input" in failed.error and "thing, n" in failed.error
    assert Interpreter(chart).start({"which": "Fetch", "args": {}}).outcome == "Bad"
    assert Interpreter(chart).start({"which": "Fetch", "args": {"thing": 3}}).outcome == "Bad"


def test_an_input_mapped_on_its_own_takes_precedence_over_the_spread_one() -> None:
    chart = _spreading_chart(constant(9, "n")).build()
    it = Interpreter(chart).start({"which": "Fetch", "args": {"thing": "cup", "n": 3}})
    assert it.snapshot().get("S/Any").inputs["n"] == 9


def test_spread_input_belongs_to_dynamic_states_and_differs_from_state_input() -> None:
    from skills.statechart.errors import StatechartError
    from skills.statechart.model import SubstateKind, SubstateSpec

    b = ChartBuilder("S")
    r = b.state("S")
    r.substates.append(SubstateSpec("A", SubstateKind.LOCAL, "Leaf", spread_input="inputs"))
    r.end("Done").initial("A").transition("A", "x", "Done")
    b.state("Leaf")
    with pytest.raises(StatechartError, match="only a dynamic remote substate"):
        b.build()
    b = ChartBuilder("S")
    b.state("S").dynamic("A", "state", spread_input="state").end("Done").initial(
        "A", [constant("Leaf", "state")]
    ).transition("A", "x", "Done")
    b.state("Leaf")
    with pytest.raises(StatechartError, match="must be different inputs"):
        b.build()


def test_stop_breaks_every_active_state() -> None:
    it, log = run_nested()
    it.start()
    log.records.clear()
    it.stop()
    assert log.records == [
        ("break", "Root/Outer/Mid/Leaf"),
        ("break", "Root/Outer/Mid"),
        ("break", "Root/Outer"),
        ("break", "Root"),
    ]
    assert it.finished and it.outcome is None
