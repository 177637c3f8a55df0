"""Property tests over random charts and random event sequences.

Invariants: never two active siblings; every entered state is exited exactly once (after
the chart stops or finishes), never before it was entered; the trace replays to the same
configuration, both from its meta-events and by sending the recorded events again.
"""

from __future__ import annotations

import io
from dataclasses import dataclass

from hypothesis import given, settings
from hypothesis import strategies as st

from skills.statechart.builder import ChartBuilder, StateBuilder
from skills.statechart.interpreter import Interpreter
from skills.statechart.listeners import (
    EventReceived,
    JsonLinesTrace,
    Recorder,
    StateEntered,
    StateExited,
    TransitionTaken,
    read_trace,
    replay_configuration,
)
from skills.statechart.model import ChartSpec

EVENTS = ("a", "b", "c")


@dataclass
class _Shape:
    children: list[_Shape | None]  # None: a leaf; a _Shape: a compound child
    ends: int
    transitions: list[tuple[int, str, int]]
    outcome_links: list[tuple[int, int]]


@st.composite
def shapes(draw: st.DrawFn, depth: int = 0) -> _Shape:
    n = draw(st.integers(2, 4))
    children: list[_Shape | None] = []
    for _ in range(n):
        if depth < 2 and draw(st.integers(0, 3)) == 0:
            children.append(draw(shapes(depth + 1)))
        else:
            children.append(None)
    ends = draw(st.integers(0, 2))
    total = n + ends
    transitions = draw(
        st.lists(
            st.tuples(st.integers(0, n - 1), st.sampled_from(EVENTS), st.integers(0, total - 1)), max_size=8
        )
    )
    links = draw(st.lists(st.tuples(st.integers(0, n - 1), st.integers(0, total - 1)), max_size=4))
    return _Shape(children, ends, transitions, links)


def build(shape: _Shape) -> ChartSpec:
    b = ChartBuilder("T0")
    counter = [0]

    def template(s: _Shape, name: str) -> list[str]:
        sb: StateBuilder = b.state(name)
        names = [f"S{i}" for i in range(len(s.children))]
        outcomes: dict[int, list[str]] = {}
        for i, child in enumerate(s.children):
            if child is None:
                sb.substate(names[i], "Leaf")
            else:
                counter[0] += 1
                tname = f"T{counter[0]}"
                outcomes[i] = template(child, tname)
                sb.substate(names[i], tname)
        ends = [f"E{j}" for j in range(s.ends)]
        for e in ends:
            sb.end(e)
        every = names + ends
        sb.initial(names[0])
        seen: set[tuple[int, str]] = set()
        for src, ev, dst in s.transitions:
            sb.transition(names[src], ev, every[dst])
            seen.add((src, ev))
        for src, dst in s.outcome_links:
            for outcome in outcomes.get(src, []):
                if (src, outcome) not in seen:
                    sb.transition(names[src], outcome, every[dst])
                    seen.add((src, outcome))
        return ends

    b.state("Leaf")
    template(shape, "T0")
    return b.build()


def parent_of(path: str) -> str:
    return path.rsplit("/", 1)[0] if "/" in path else ""


def check_no_two_active_siblings(rec: Recorder) -> None:
    active_by_parent: dict[str, int] = {}
    for e in rec.events:
        if isinstance(e, StateEntered):
            p = parent_of(e.path)
            assert p not in active_by_parent, f"{e.path} entered while sibling #{active_by_parent[p]} active"
            active_by_parent[p] = e.activation
        elif isinstance(e, StateExited):
            p = parent_of(e.path)
            assert active_by_parent.get(p) == e.activation
            del active_by_parent[p]


sequences = st.lists(st.one_of(st.sampled_from(EVENTS), st.just("Leaf-target")), max_size=25)


@settings(max_examples=120, deadline=None, derandomize=True)
@given(shapes(), sequences)
def test_random_charts_keep_the_invariants_and_their_traces_replay(shape: _Shape, events: list[str]) -> None:
    chart = build(shape)
    it = Interpreter(chart)
    rec = Recorder()
    stream = io.StringIO()
    it.attach(rec)
    it.attach(JsonLinesTrace(stream))
    it.start()
    for ev in events:
        if it.finished:
            break
        if ev == "Leaf-target":
            conf = it.configuration
            it.send("a", target=conf[len(conf) // 2])
        else:
            it.send(ev)
        conf = it.configuration
        # one active state per level: each is the child of the one before
        assert all(parent_of(conf[i + 1]) == conf[i] for i in range(len(conf) - 1))
        assert replay_configuration(rec.events) == conf
    final = it.configuration
    parsed = read_trace(stream.getvalue().splitlines())
    assert replay_configuration(parsed) == final

    # replay: send the recorded events again into a fresh interpreter
    again = Interpreter(chart)
    rec2 = Recorder()
    again.attach(rec2)
    again.start()
    for e in rec.of(EventReceived):
        again.send(e.event, e.payload, target=e.target)
    assert again.configuration == final
    assert [(t.source, t.event, t.target) for t in rec2.of(TransitionTaken)] == [
        (t.source, t.event, t.target) for t in rec.of(TransitionTaken)
    ]

    it.stop()
    check_no_two_active_siblings(rec)
    entered = [e.activation for e in rec.of(StateEntered)]
    exited = [e.activation for e in rec.of(StateExited)]
    assert len(entered) == len(set(entered))
    assert sorted(entered) == sorted(exited), "every entered state is exited exactly once"
    order = {e.activation: i for i, e in enumerate(rec.events) if isinstance(e, StateEntered)}
    for i, e in enumerate(rec.events):
        if isinstance(e, StateExited):
            assert order[e.activation] < i
    assert it.configuration == ()
