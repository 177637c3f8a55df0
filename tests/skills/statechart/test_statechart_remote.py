"""A group in its own process: round trips through remote states, and a killed process."""

from __future__ import annotations

import os
import signal
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

from skills.statechart.behaviour import Extensions
from skills.statechart.builder import ChartBuilder, constant, param, to_parent_output
from skills.statechart.clock import WallClock
from skills.statechart.errors import RemoteGroupError
from skills.statechart.interpreter import Interpreter
from skills.statechart.io import load_chart
from skills.statechart.listeners import Recorder, TransitionTaken
from skills.statechart.remote import RemoteGroup
from tests.skills.statechart import sc_remote_behaviours

ARM = Path(__file__).parent / "charts" / "arm_group.yaml"


def _ext() -> Extensions:
    ext = Extensions.default()
    sc_remote_behaviours.register(ext)
    return ext


@pytest.fixture(scope="module")
def arm() -> Iterator[RemoteGroup]:
    group = RemoteGroup("arm", [ARM], modules=["tests.skills.statechart.sc_remote_behaviours"]).start()
    yield group
    group.stop()


def parent_chart(state: str):  # type: ignore[no-untyped-def]
    b = ChartBuilder("Parent").include(load_chart(ARM, extensions=_ext()).states)
    r = b.state("Parent", outputs=[param("doubled", "int", optional=True)])
    r.remote("R", state, "arm").end("Ok").end("Failed").end("Aborted")
    r.initial("R", [constant(5, "value")] if state == "Echo" else [])
    r.transition("R", "Done", "Ok", [to_parent_output("value", "doubled")] if state == "Echo" else [])
    r.transition("R", "failure", "Failed").transition("R", "abort", "Aborted")
    return b.build(_ext())


def test_remote_group_offers_its_states_and_runs_them_in_another_process(arm: RemoteGroup) -> None:
    assert {"Echo", "Hang"} <= set(arm.offered())
    assert arm.pid != os.getpid()
    it = Interpreter(
        parent_chart("Echo"), extensions=_ext(), clock=WallClock(), remote_groups={"arm": arm}
    ).start()
    assert it.wait(5)
    assert it.outcome == "Ok" and it.outputs == {"doubled": 10}


def test_breaking_a_remote_state_cancels_it(arm: RemoteGroup) -> None:
    it = Interpreter(parent_chart("Hang"), extensions=_ext(), remote_groups={"arm": arm}).start()
    it.send("abort")
    assert it.outcome == "Aborted"
    assert arm.ping()


def test_unknown_remote_state_is_refused() -> None:
    group = RemoteGroup("x", [ARM], modules=["tests.skills.statechart.sc_remote_behaviours"])
    with pytest.raises(RemoteGroupError, match=r"not running|does not offer"):
        group.enter("Nope", {}, lambda o, out: None, lambda m: None)


def test_a_killed_remote_group_becomes_a_failure_event_within_one_second() -> None:
    group = RemoteGroup("arm", [ARM], modules=["tests.skills.statechart.sc_remote_behaviours"]).start()
    try:
        it = Interpreter(
            parent_chart("Hang"), extensions=_ext(), clock=WallClock(), remote_groups={"arm": group}
        )
        rec = Recorder()
        it.attach(rec)
        it.start()
        assert group.ping()  # the child is serving and holds the Hang state
        assert it.configuration == ("Parent", "Parent/R")
        t0 = time.monotonic()
        assert group.pid is not None
        os.kill(group.pid, signal.SIGKILL)
        assert it.wait(1.0), "the parent did not learn of the death within 1 s"
        assert time.monotonic() - t0 < 1.0
        assert it.outcome == "Failed"
        assert not group.alive
        failure = [e for e in rec.of(TransitionTaken) if e.event == "failure"]
        assert failure and "killed by signal 9" in failure[0].payload["error"]
    finally:
        group.stop()


def test_an_edited_file_reloads_into_the_running_remote_group(tmp_path: Path) -> None:
    path = tmp_path / "skill.yaml"
    v1 = (
        "chart: Skill\nstates:\n  - name: Skill\n"
        "    substates: [{name: Ok, kind: end}, {name: Other, kind: end}]\n"
        "    initial: Ok\n"
    )
    path.write_text(v1)
    group = RemoteGroup("g", [path]).start()
    try:
        outcomes: list[str] = []
        b = ChartBuilder("Use").include(load_chart(path).states)
        r = b.state("Use")
        r.remote("R", "Skill", "g").end("SawOk").end("SawOther").end("Failed").initial("R")
        r.transition("R", "Ok", "SawOk").transition("R", "Other", "SawOther").transition(
            "R", "failure", "Failed"
        )
        chart = b.build()
        for version in (1, 2):
            it = Interpreter(chart, clock=WallClock(), remote_groups={"g": group}).start()
            assert it.wait(5)
            outcomes.append(str(it.outcome))
            if version == 1:
                path.write_text(v1.replace("initial: Ok", "initial: Other"))
                group.reload(path)
        assert outcomes == ["SawOk", "SawOther"]
        path.write_text(v1.replace("initial: Ok", "initial: Missing"))
        with pytest.raises(RemoteGroupError, match="Missing"):
            group.reload(path)
        it = Interpreter(chart, clock=WallClock(), remote_groups={"g": group}).start()
        assert it.wait(5) and it.outcome == "SawOther"  # the group kept the last good version
    finally:
        group.stop()
