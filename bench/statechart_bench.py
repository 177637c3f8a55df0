"""Statechart engine benchmark: the same hierarchical chart in taskexec's engine, sismic and
python-statemachine, measured in one run; plus the remote-state round trip on one host.

The chart: a loop A -> B -> C -> D -> E -> A where B is compound (B1 -> B2 -> B3 -> B4 ->
final) and leaving B happens on its completion; C -> D is guarded. One lap is 8 external
events and 9 transitions. "Data mapping on" means every transition maps parameters in
our engine (parent local -> input, output -> parent local, constants), and in sismic
every transition runs an equivalent assignment action. python-statemachine has no data
flow; it runs the bare chart.

Run: ``python -m bench.statechart_bench [--laps N] [--repeats R]``. Figures are written to
docs/BENCHMARKS.md (section ``statechart``).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import threading
import time
from collections.abc import Callable
from pathlib import Path

from bench.report import median, write_section
from skills.statechart.builder import (
    ChartBuilder,
    constant,
    from_output,
    from_parent_input,
    from_parent_local,
    param,
    to_parent_local,
)
from skills.statechart.interpreter import Interpreter
from skills.statechart.listeners import Recorder, TransitionTaken
from skills.statechart.model import ChartSpec

TRANSITIONS_PER_LAP = 9
LAP_EVENTS = ["next"] * 8


def our_chart(mapping: bool) -> ChartSpec:
    """The benchmark chart in our engine, with or without data mapping."""
    b = ChartBuilder("Loop")
    r = b.state("Loop", locals=[param("lap", "int", default=0), param("last", "int", default=0)])
    for n in ("A", "C", "D", "E"):
        r.substate(n, "Step")
    r.substate("B", "Inner")
    m = mapping
    r.initial("A", [from_parent_local("lap", "value")] if m else [])
    r.transition("A", "next", "B", [from_parent_local("lap", "value"), constant(1, "weight")] if m else [])
    r.transition(
        "B", "Finished", "C", [from_output("value", "value"), to_parent_local("value", "last")] if m else []
    )
    r.transition(
        "C", "next", "D", [from_parent_local("last", "value")] if m else [], guard="local.lap < 1000000000"
    )
    r.transition("D", "next", "E", [from_parent_local("lap", "value"), constant(2, "weight")] if m else [])
    r.transition("E", "next", "A", [from_parent_local("last", "value")] if m else [])
    b.state(
        "Step",
        inputs=[param("value", "int", default=0), param("weight", "int", default=0)],
        outputs=[param("value", "int", optional=True)],
    )
    inner = b.state(
        "Inner",
        inputs=[param("value", "int", default=0), param("weight", "int", default=0)],
        outputs=[param("value", "int", optional=True)],
    )
    for n in ("B1", "B2", "B3", "B4"):
        inner.substate(n, "Step")
    inner.end("Finished")
    inner.initial("B1", [from_parent_input("value", "value")] if m else [])
    inner.transition("B1", "next", "B2", [from_parent_input("value", "value")] if m else [])
    inner.transition("B2", "next", "B3", [from_parent_input("weight", "weight")] if m else [])
    inner.transition("B3", "next", "B4", [from_parent_input("value", "value")] if m else [])
    inner.transition("B4", "next", "Finished")
    return b.build()


SISMIC_YAML = """
statechart:
  name: Loop
  preamble: |
    lap = 0
    last = 0
    value = 0
  root state:
    name: root
    initial: A
    states:
    - name: A
      transitions: [{{target: B, event: next{a1}}}]
    - name: B
      initial: B1
      transitions: [{{target: C, guard: "active('Bdone')"{a2}}}]
      states:
      - name: B1
        transitions: [{{target: B2, event: next{a3}}}]
      - name: B2
        transitions: [{{target: B3, event: next{a3}}}]
      - name: B3
        transitions: [{{target: B4, event: next{a3}}}]
      - name: B4
        transitions: [{{target: Bdone, event: next}}]
      - name: Bdone
        type: final
    - name: C
      transitions: [{{target: D, event: next, guard: "lap < 1000000000"{a1}}}]
    - name: D
      transitions: [{{target: E, event: next{a1}}}]
    - name: E
      transitions: [{{target: A, event: next{a1}}}]
"""


def sismic_interpreter(mapping: bool):  # type: ignore[no-untyped-def]
    from sismic.interpreter import Interpreter as SismicInterpreter
    from sismic.io import import_from_yaml

    acts = {
        "a1": ", action: 'value = lap'",
        "a2": ", action: 'last = value'",
        "a3": ", action: 'value = value'",
    }
    text = SISMIC_YAML.format(**(acts if mapping else {"a1": "", "a2": "", "a3": ""}))
    interp = SismicInterpreter(import_from_yaml(text))
    interp.execute()
    return interp


def psm_machine():  # type: ignore[no-untyped-def]
    from statemachine import State, StateChart

    class Loop(StateChart):
        lap = 0
        a = State(initial=True)

        class b(State.Compound):  # noqa: N801 - python-statemachine derives state ids from names
            b1 = State(initial=True)
            b2 = State()
            b3 = State()
            b4 = State()
            bdone = State(final=True)
            go = b1.to(b2) | b2.to(b3) | b3.to(b4) | b4.to(bdone)

        c = State()
        d = State()
        e = State()
        go2 = a.to(b) | c.to(d, cond="under") | d.to(e) | e.to(a)
        done_state_b = b.to(c)

        def under(self) -> bool:
            return self.lap < 10**9

    return Loop()


PSM_EVENTS = ["go2", "go", "go", "go", "go", "go2", "go2", "go2"]


def measure(send: Callable[[str], object], events: list[str], laps: int) -> tuple[float, float]:
    """(transitions per second, median latency per event [us]) over ``laps`` laps."""
    seq = events * laps
    t0 = time.perf_counter()
    for ev in seq:
        send(ev)
    elapsed = time.perf_counter() - t0
    rate = TRANSITIONS_PER_LAP * laps / elapsed
    lat = []
    pc = time.perf_counter_ns
    for ev in events * max(1, laps // 10):
        s = pc()
        send(ev)
        lat.append(pc() - s)
    return rate, statistics.median(lat) / 1000.0


def run_ours(mapping: bool, laps: int, listener: bool = False) -> tuple[float, float]:
    it = Interpreter(our_chart(mapping))
    if listener:
        it.attach(Recorder())
    it.start()
    before = it.transitions_taken
    rate, lat = measure(it.send, LAP_EVENTS, laps)
    taken = it.transitions_taken - before
    expected = TRANSITIONS_PER_LAP * (laps + max(1, laps // 10))
    assert taken == expected, f"our engine took {taken} transitions, expected {expected}"
    return rate, lat


def run_sismic(mapping: bool, laps: int) -> tuple[float, float]:
    interp = sismic_interpreter(mapping)
    count = [0]

    def send(ev: str) -> None:
        interp.queue(ev)
        for step in interp.execute():
            count[0] += len(step.transitions)

    rate, lat = measure(send, LAP_EVENTS, laps)
    expected = TRANSITIONS_PER_LAP * (laps + max(1, laps // 10))
    assert count[0] == expected, f"sismic took {count[0]} transitions, expected {expected}"
    return rate, lat


def run_psm(laps: int) -> tuple[float, float]:
    sm = psm_machine()
    return measure(sm.send, PSM_EVENTS, laps)


REMOTE_YAML = """\
chart: Instant
states:
  - name: Instant
    substates: [{name: Done, kind: end}]
    initial: Done
"""


def run_remote(samples: int) -> tuple[float, float]:
    """(median round trip through a remote state [ms], median bare pipe ping [ms])."""
    from skills.statechart.clock import WallClock
    from skills.statechart.io import load_chart
    from skills.statechart.remote import RemoteGroup

    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "instant.yaml"
        path.write_text(REMOTE_YAML, encoding="utf-8")
        group = RemoteGroup("remote", [path]).start()
        try:
            b = ChartBuilder("Caller").include(load_chart(path).states)
            r = b.state("Caller")
            r.substate("Wait", "Idle").remote("R", "Instant", "remote").initial("Wait")
            r.transition("Wait", "next", "R").transition("R", "Done", "Wait")
            b.state("Idle")
            it = Interpreter(b.build(), clock=WallClock(), remote_groups={"remote": group})
            back = threading.Event()

            def on_meta(ev: object) -> None:
                if isinstance(ev, TransitionTaken) and ev.target == "Caller/Wait":
                    back.set()

            it.attach(on_meta)
            it.start()
            trips = []
            for _ in range(samples):
                back.clear()
                t0 = time.perf_counter()
                it.send("next")
                if not back.wait(2.0):
                    raise RuntimeError("remote state did not answer within 2 s")
                trips.append(time.perf_counter() - t0)
            pings = []
            for _ in range(samples):
                t0 = time.perf_counter()
                group.ping()
                pings.append(time.perf_counter() - t0)
        finally:
            group.stop()
    return statistics.median(trips) * 1000, statistics.median(pings) * 1000


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0] if __doc__ else None)
    parser.add_argument("--laps", type=int, default=2000, help="laps per measurement (default 2000)")
    parser.add_argument("--repeats", type=int, default=5, help="repeated measurements (default 5)")
    parser.add_argument("--remote-samples", type=int, default=300)
    parser.add_argument("--no-write", action="store_true", help="do not update docs/BENCHMARKS.md")
    args = parser.parse_args(argv)

    results: dict[str, list[tuple[float, float]]] = {}
    runs: dict[str, Callable[[], tuple[float, float]]] = {
        "taskexec, data mapping on": lambda: run_ours(True, args.laps),
        "taskexec, data mapping on, trace listener": lambda: run_ours(True, args.laps, listener=True),
        "taskexec, no mapping": lambda: run_ours(False, args.laps),
        "sismic, no actions": lambda: run_sismic(False, args.laps),
        "sismic, assignment actions": lambda: run_sismic(True, args.laps),
        "python-statemachine": lambda: run_psm(args.laps),
    }
    for _ in range(args.repeats):  # interleave engines so machine noise hits all of them alike
        for name, fn in runs.items():
            results.setdefault(name, []).append(fn())
    rows = []
    med = {
        name: (median([r for r, _ in vals]), median([lat for _, lat in vals]))
        for name, vals in results.items()
    }
    base = med["sismic, no actions"][0]
    for name, (rate, lat) in med.items():
        rows.append(f"| {name} | {rate:,.0f} | {lat:.1f} | {rate / base:.2f}x |")
    trip_ms, ping_ms = run_remote(args.remote_samples)
    ratio_plain = med["taskexec, data mapping on"][0] / base
    ratio_actions = med["taskexec, data mapping on"][0] / med["sismic, assignment actions"][0]
    body = "\n".join(
        [
            "## Statechart engine (`skills/statechart`)",
            "",
            "Same chart in each engine: a loop of five states, one compound with four substates and a final",
            f"state, one guarded transition; {TRANSITIONS_PER_LAP} transitions per lap. Medians over "
            f"{args.repeats} runs of {args.laps} laps each; latency is the median time of one `send` "
            "(one event).",
            "",
            "| engine | transitions/s | median latency per event [us] | vs sismic (no actions) |",
            "|---|---:|---:|---:|",
            *rows,
            "",
            f"- taskexec with data mapping vs sismic without actions: **{ratio_plain:.1f}x** (target >= 5x); "
            f"vs sismic with equivalent assignment actions: {ratio_actions:.1f}x.",
            f"- Remote state round trip on one host (enter a state in another process, it completes, the "
            f"outcome transition is taken in the parent): median **{trip_ms:.3f} ms** "
            f"over {args.remote_samples} "
            f"trips (target < 2 ms); bare pipe ping {ping_ms:.3f} ms.",
        ]
    )
    print(body)
    if not args.no_write:
        write_section("statechart", body, command="python -m bench.statechart_bench")
    return 0


if __name__ == "__main__":
    sys.exit(main())
