"""Groups: readiness by services, in-process remote states, and reload of an edited file."""

from __future__ import annotations

import threading
from pathlib import Path

import pytest

from skills.statechart.behaviour import Extensions
from skills.statechart.builder import ChartBuilder, constant, from_parent_input, param, to_parent_output
from skills.statechart.errors import GroupNotReady, StatechartError
from skills.statechart.groups import Group, Services
from skills.statechart.interpreter import Interpreter
from skills.statechart.io import load_chart
from tests.skills.statechart import sc_remote_behaviours

ARM = Path(__file__).parent / "charts" / "arm_group.yaml"


def two_charts():  # type: ignore[no-untyped-def]
    b = ChartBuilder("NeedsRobot")
    b.state("NeedsRobot", requires=["robot"]).substate("A", "Leaf").initial("A")
    b.state("Leaf")
    c = ChartBuilder("Standalone")
    c.state("Standalone").substate("A", "Leaf").initial("A")
    c.state("Leaf")
    return b.build(), c.build()


def test_only_charts_that_need_a_missing_service_wait() -> None:
    services = Services()
    group = Group("skills", two_charts(), services=services)
    assert not group.ready and group.missing() == {"robot"}
    it = group.start("Standalone")
    assert it.configuration == ("Standalone", "Standalone/A")
    with pytest.raises(GroupNotReady, match="missing services robot"):
        group.start("NeedsRobot")
    threading.Timer(0.05, lambda: services.provide("robot", object())).start()
    it2 = group.start("NeedsRobot", wait=2.0)
    assert it2.running and group.ready


def test_a_state_can_use_only_the_services_it_declares() -> None:
    from skills.statechart.behaviour import StateBehaviour

    got: list[object] = []

    class Uses(StateBehaviour):
        def on_enter(self, ctx):  # type: ignore[no-untyped-def]
            got.append(ctx.service("robot"))
            ctx.service("memory")

    ext = Extensions.default()
    ext.behaviours.register("Uses", Uses)
    b = ChartBuilder("U")
    b.state("U").substate("A", "S").end("Failed").initial("A").transition("A", "failure", "Failed")
    b.state("S", requires=["robot"], behaviour="Uses")
    robot = object()
    group = Group("g", [b.build(ext)], services=Services({"robot": robot, "memory": 1}), extensions=ext)
    it = group.start("U")
    assert got == [robot]
    assert it.outcome == "Failed"  # 'memory' is not declared by S


def test_a_group_serves_remote_substates_in_process() -> None:
    ext = Extensions.default()
    sc_remote_behaviours.register(ext)
    arm = Group("arm", [load_chart(ARM, extensions=ext)], extensions=ext)
    templates = load_chart(ARM, extensions=ext).states
    b = ChartBuilder("Use").include(templates)
    r = b.state("Use", outputs=[param("doubled", "int", optional=True)])
    r.remote("R", "Echo", "arm").end("Ok").end("Broken")
    r.initial("R", [constant(21, "value")])
    r.transition("R", "Done", "Ok", [to_parent_output("value", "doubled")])
    r.transition("R", "failure", "Broken")
    it = Interpreter(b.build(ext), extensions=ext, remote_groups={"arm": arm}).start()
    assert it.outcome == "Ok" and it.outputs == {"doubled": 42}


def test_leaving_a_remote_substate_breaks_the_remote_state() -> None:
    arm = Group("arm", [load_chart(ARM, extensions=_ext())], extensions=_ext())
    b = ChartBuilder("Use").include(load_chart(ARM, extensions=_ext()).states)
    r = b.state("Use")
    r.remote("R", "Hang", "arm").end("Stopped").initial("R").transition("R", "abort", "Stopped")
    it = Interpreter(b.build(_ext()), extensions=_ext(), remote_groups={"arm": arm}).start()
    assert arm.active_calls() == 1
    it.send("abort")
    assert it.outcome == "Stopped" and arm.active_calls() == 0


def _ext() -> Extensions:
    ext = Extensions.default()
    sc_remote_behaviours.register(ext)
    return ext


def test_reload_of_an_edited_file_changes_later_starts_and_keeps_running_charts(tmp_path: Path) -> None:
    path = tmp_path / "skill.yaml"
    v1 = (
        "chart: Skill\nstates:\n  - name: Skill\n"
        "    substates: [{name: First, state: L}, {name: Done, kind: end}]\n"
        "    initial: First\n    transitions: [{source: First, event: go, target: Done}]\n  - name: L\n"
    )
    path.write_text(v1)
    group = Group("g")
    group.load(path)
    running = group.start("Skill")
    v2 = (
        v1.replace("name: First", "name: Second")
        .replace("initial: First", "initial: Second")
        .replace("source: First", "source: Second")
    )
    path.write_text(v2)
    group.reload(path)
    assert running.configuration == ("Skill", "Skill/First")  # unchanged
    fresh = group.start("Skill")
    assert fresh.configuration == ("Skill", "Skill/Second")
    # an edit that breaks the chart is rejected and the group keeps the last good version
    path.write_text(v2.replace("target: Done", "target: Nowhere"))
    with pytest.raises(StatechartError, match="Nowhere"):
        group.reload(path)
    assert group.start("Skill").configuration == ("Skill", "Skill/Second")
    running.send("go")
    assert running.outcome == "Done"


def test_a_dynamic_remote_state_becomes_the_remote_state_its_input_names() -> None:
    arm = Group("arm", [load_chart(ARM, extensions=_ext())], extensions=_ext())
    b = ChartBuilder("Planner")
    r = b.state("Planner", inputs=[param("skill", "str")], outputs=[param("result", "int", optional=True)])
    r.dynamic("Step", "state", group="arm").end("Ok").end("Broken")
    r.initial("Step", [from_parent_input("skill", "state"), constant(4, "value")])
    r.transition("Step", "Done", "Ok", [to_parent_output("value", "result")])
    r.transition("Step", "failure", "Broken")
    chart = b.build(_ext())
    it = Interpreter(chart, extensions=_ext(), remote_groups={"arm": arm}).start({"skill": "Echo"})
    assert it.outcome == "Ok" and it.outputs == {"result": 8}
    it2 = Interpreter(chart, extensions=_ext(), remote_groups={"arm": arm}).start({"skill": "NoSuchSkill"})
    assert it2.outcome == "Broken"


def test_a_dynamic_remote_state_spreads_its_dict_input_into_the_remote_state() -> None:
    arm = Group("arm", [load_chart(ARM, extensions=_ext())], extensions=_ext())
    b = ChartBuilder("Planner")
    r = b.state("Planner", inputs=[param("args", "dict")], outputs=[param("result", "int", optional=True)])
    r.dynamic("Step", "state", group="arm", spread_input="inputs").end("Ok").end("Broken")
    r.initial("Step", [constant("Echo", "state"), from_parent_input("args", "inputs")])
    r.transition("Step", "Done", "Ok", [to_parent_output("value", "result")])
    r.transition("Step", "failure", "Broken")
    chart = b.build(_ext())
    it = Interpreter(chart, extensions=_ext(), remote_groups={"arm": arm}).start({"args": {"value": 5}})
    assert it.outcome == "Ok" and it.outputs == {"result": 10}


def test_states_read_the_group_configuration_of_the_selected_profile() -> None:
    from skills.statechart.behaviour import StateBehaviour
    from skills.statechart.profiles import Profile, ProfileTree

    seen: list[object] = []

    class Reads(StateBehaviour):
        def on_enter(self, ctx):  # type: ignore[no-untyped-def]
            seen.append(ctx.config["platform"])

    ext = Extensions.default()
    ext.behaviours.register("Reads", Reads)
    b = ChartBuilder("Cfg")
    b.state("Cfg").substate("A", "R").initial("A")
    b.state("R", behaviour="Reads")
    tree = ProfileTree(
        [Profile("root", config={"platform": "Generic"}), Profile("sim", "root", config={"platform": "Sim"})]
    )
    Group("g", [b.build(ext)], extensions=ext, profiles=tree, profile="sim").start("Cfg")
    Group("g", [b.build(ext)], extensions=ext, profiles=tree).start("Cfg")
    assert seen == ["Sim", "Generic"]
