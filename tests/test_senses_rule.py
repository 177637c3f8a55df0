"""The rule of honest senses: the robot knows only what its sensors tell it.

The robot's side is skills/, knowledge/, domains/, executive/ (except the verdict and the
code that hands the world to it) and the robot interface's methods in sim/. It never
imports sim.ground_truth, and it reads MuJoCo only through sensor readings
(``sensordata``) and ray results. The world's actors (the person, the faults) and its
viewers (rendering, recorders) may read the world, but never write memory.

Every module or method allowed to do more is named here with the reason; anything else
that does fails this test. The checks read the source (AST), so they hold for code no
test runs.
"""

from __future__ import annotations

import ast
import inspect
from pathlib import Path

import pytest

from skills.interface import RobotInterface

ROOT = Path(__file__).resolve().parents[1]
ROBOT_PACKAGES = ("skills", "knowledge", "domains", "executive")

#: executive modules that hand the simulated world to the judge or to a viewer, and may
#: reach into sim/: each with why
WORLD_HANDLERS = {
    "executive/report.py": "the verdict: judges the goal against ground truth",
    "executive/monitor/robot_session.py": "opens the simulated robot, hands its ground truth to the report",
    "executive/commands/do.py": "prints ground truth after one operator, beside the robot's report",
    "executive/commands/sim.py": "taskexec sim render: a viewer of the world",
    "executive/commands/run.py": "picks the simulated person's way of answering (sim.human responders)",
    "executive/commands/plan.py": "the simulated person answers questions from what they know",
}

#: modules of sim/ that model the world or a sensor and so read the world's state: each with why
WORLD_READERS = {
    "sim/ground_truth.py": "the judge's view of the world",
    "sim/world.py": "the world itself",
    "sim/scene.py": "builds the world's model from the scenario",
    "sim/particles.py": "lays out the grains the world starts with",
    "sim/human.py": "the simulated person (a world actor)",
    "sim/handover.py": "the person's side of a hand-over (a world actor)",
    "sim/faults.py": "the fault injector (a world actor)",
    "sim/render.py": "offscreen rendering (a viewer)",
    "sim/scripts.py": "scripted motions for pictures (a viewer's scene)",
    "sim/session.py": "builds the world and its actors",
    "sim/dirt.py": "the world measuring the dirt wiped off (for the judge)",
    "sim/stirring.py": "the world measuring grains moved (for the judge)",
    "sim/motions.py": "scripted manipulation for scenes and tests, not the robot's skills",
    "sim/perception.py": "the recognizer's sensor model: it decides from the world what a camera would see",
    "sim/stain_camera.py": "the stain camera's colour model: where its rays reach a surface, whether the "
    "world's dirt lies there (its geometry is ray results only, checked below)",
    "sim/control.py": "the motor controller: servos the robot's own joints (their encoders)",
    "sim/arm_ik.py": "the arms' IK on the robot's own model and its joints",
    "sim/localization.py": "the laser's sensor model casts from the base body's pose (the scanner's mount), "
    "the odometry reads the base encoders; the estimate it gives reads neither",
    "sim/objects.py": "builds the objects' bodies",
    "sim/robot.py": "builds the robot's model and declares its sensors",
    "sim/errors.py": "errors",
    "sim/__init__.py": "the package",
}

#: what reading the world's truth looks like in the source
TRUTH_ATTRIBUTES = {
    "ground_truth",
    "particles_inside",
    "object_position",
    "object_info",
    "door_info",
    "door_angle",
    "body_owner",
    "contact",
    "ncon",
    "xpos",
    "xquat",
    "xmat",
    "qpos",
    "qvel",
    "geom_xpos",
    "geom_xmat",
    "cfrc_ext",
}

#: what writing memory looks like in the source
MEMORY_WRITES = {
    "localize",
    "add_object",
    "remove_object",
    "not_seen",
    "tell",
    "attach",
    "detach",
    "set_agent_pose",
    "set_hand_pose",
    "set_joint_state",
    "update_memory",
}


def _source_files(package: str) -> list[Path]:
    return sorted(p for p in (ROOT / package).rglob("*.py") if ".venv" not in p.parts)


def _rel(path: Path) -> str:
    return path.relative_to(ROOT).as_posix()


def _imports(tree: ast.AST) -> set[str]:
    out: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module:
            out.add(node.module)
            out |= {f"{node.module}.{a.name}" for a in node.names}
    return out


def _attributes(node: ast.AST) -> set[str]:
    return {n.attr for n in ast.walk(node) if isinstance(n, ast.Attribute)}


@pytest.mark.parametrize("package", ROBOT_PACKAGES)
def test_the_robots_side_never_imports_ground_truth(package: str) -> None:
    offenders = [
        _rel(p)
        for p in _source_files(package)
        if any(m.startswith("sim.ground_truth") for m in _imports(ast.parse(p.read_text(encoding="utf-8"))))
        and _rel(p) not in WORLD_HANDLERS
    ]
    assert offenders == []


@pytest.mark.parametrize("package", ROBOT_PACKAGES)
def test_only_the_named_handlers_of_the_world_reach_into_sim(package: str) -> None:
    """The robot's side talks to a robot through skills.interface; only the named modules
    import sim/ or touch the simulated robot's world and ground truth."""
    offenders = []
    for path in _source_files(package):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        reaches = any(m == "sim" or m.startswith("sim.") for m in _imports(tree)) or (
            "ground_truth" in _attributes(tree)
        )
        if reaches and _rel(path) not in WORLD_HANDLERS:
            offenders.append(_rel(path))
    assert offenders == []


def test_every_world_handler_named_exists() -> None:
    for rel in (*WORLD_HANDLERS, *WORLD_READERS):
        assert (ROOT / rel).is_file(), rel


def test_the_robot_interfaces_methods_read_no_truth() -> None:
    """SimRobot's interface methods use the robot's sensors, cameras and controller; none
    reads a body's pose, a contact or the simulator's object list."""
    from sim.robot_interface import SimRobot

    protocol = {name for name, _ in inspect.getmembers(RobotInterface) if not name.startswith("_")} - {
        "memory",
        "name",
        "hands",
    }
    source = ast.parse(inspect.getsource(SimRobot))
    cls = next(n for n in source.body if isinstance(n, ast.ClassDef))
    methods = {n.name: n for n in cls.body if isinstance(n, ast.FunctionDef)}
    # the interface's methods and the private helpers they call
    helpers = {name for name in methods if name.startswith("_") and name != "__init__"}
    checked = (protocol & set(methods)) | helpers
    assert {"gripper", "wrist", "perceive_door", "perceive_contents", "perceive_stains"} <= checked
    offenders = {}
    for name in sorted(checked):
        bad = _attributes(methods[name]) & TRUTH_ATTRIBUTES
        world_use = {
            n.attr
            for n in ast.walk(methods[name])
            if isinstance(n, ast.Attribute)
            and isinstance(n.value, ast.Attribute)
            and n.value.attr == "world"
            and isinstance(n.value.value, ast.Name)
            and n.value.value.id == "self"  # the simulated world (memory's scenario world is the map)
            and n.attr not in {"time", "step"}
        }
        if bad or world_use:
            offenders[name] = sorted(bad | world_use)
    assert offenders == {}


@pytest.mark.parametrize(
    "module",
    [
        "sim/sensors.py",
        "sim/contents_camera.py",
        "sim/door_camera.py",
        "sim/pose_filter.py",
        "sim/scan_match.py",
        "sim/stain_camera.py",
        "sim/observations.py",
    ],
)
def test_the_senses_read_sensordata_and_rays_only(module: str) -> None:
    """The body sensors read ``sensordata`` (and the robot's own commands and sensor frame);
    the cameras cast rays from the camera's pose, aimed where memory or the map says."""
    tree = ast.parse((ROOT / module).read_text(encoding="utf-8"))
    data_reads = {
        n.attr
        for n in ast.walk(tree)
        if (isinstance(n, ast.Attribute) and isinstance(n.value, ast.Attribute) and n.value.attr == "data")
        or (isinstance(n, ast.Attribute) and isinstance(n.value, ast.Name) and n.value.id == "d")
    }
    allowed = {
        "sim/sensors.py": {"sensordata", "ctrl", "site_xmat", "data"},
        "sim/camera_rays.py": {"cam_xpos", "cam_xmat", "data"},
        "sim/contents_camera.py": {"data"},
        "sim/door_camera.py": {"data"},
        "sim/pose_filter.py": set(),  # pure: readings in, an estimate out
        "sim/scan_match.py": set(),
        "sim/stain_camera.py": set(),
        "sim/observations.py": set(),  # records of what perception reports, no world in it
    }[module]
    assert data_reads <= allowed, data_reads - allowed
    assert not (_attributes(tree) & (TRUTH_ATTRIBUTES - {"xmat"}))
    assert "sim.ground_truth" not in _imports(tree)


def test_every_sim_module_is_a_sense_the_interface_or_a_named_world_reader() -> None:
    senses = {
        "sim/sensors.py",
        "sim/contents_camera.py",
        "sim/door_camera.py",
        "sim/camera_rays.py",
        "sim/robot_interface.py",
        "sim/pose_filter.py",
        "sim/scan_match.py",
        "sim/observations.py",
    }
    unknown = [_rel(p) for p in _source_files("sim") if _rel(p) not in senses | set(WORLD_READERS)]
    assert unknown == [], "name each new sim module's side in this test, with its reason"


@pytest.mark.parametrize(
    "module",
    [
        "sim/human.py",
        "sim/handover.py",
        "sim/faults.py",
        "sim/render.py",
        "sim/scripts.py",
        "sim/dirt.py",
        "sim/stirring.py",
        "sim/ground_truth.py",
    ],
)
def test_the_worlds_actors_and_viewers_never_write_memory(module: str) -> None:
    tree = ast.parse((ROOT / module).read_text(encoding="utf-8"))
    calls = {
        n.func.attr for n in ast.walk(tree) if isinstance(n, ast.Call) and isinstance(n.func, ast.Attribute)
    }
    assert not (calls & MEMORY_WRITES), calls & MEMORY_WRITES
    assert not any(m.startswith(("knowledge.working", "knowledge.memory")) for m in _imports(tree))
