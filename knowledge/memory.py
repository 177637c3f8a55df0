"""The robot memory as one object: prior knowledge, working memory and long-term memory.

``RobotMemory.open`` is how every command gets a memory: the prior knowledge comes from the
persistent store (built once from the bddl taxonomy), the navigation graph and the initial
beliefs from the scenario, and the long-term memory from its SQLite file, seeded once with
the scenario's past observations and the shipped operator library.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Literal

import numpy as np

from knowledge.errors import KnowledgeError, ScenarioError, UnknownClass
from knowledge.geometry import Pose, yaw_quaternion
from knowledge.longterm import LongTermMemory, OperatorSpec, load_operator_file
from knowledge.prior import NavigationGraph, NavNode, ObjectModelLibrary, Ontology, PriorKnowledge, Region
from knowledge.prior.paths import default_home
from knowledge.scenario import Scenario, WorldSpec
from knowledge.working import MotionModel, WorkingMemory, WorkingMemoryConfig
from knowledge.working.fusion import Quat
from knowledge.working.transforms import quat_mul

__all__ = [
    "LONGTERM_STORE_NAME",
    "RobotMemory",
    "navigation_from_world",
    "object_center_height",
    "placed_orientation",
]

logger = logging.getLogger(__name__)

#: File name of the long-term store inside the memory directory.
LONGTERM_STORE_NAME = "longterm.sqlite3"

#: Height [m] of a placement region above its support surface (objects standing on it).
REGION_HEIGHT = 0.45
#: Default object height [m] when no object model is known for a class.
DEFAULT_OBJECT_HEIGHT = 0.1


def navigation_from_world(world: WorldSpec) -> NavigationGraph:
    """The navigation graph of a scenario world: landmarks, placement regions and paths."""
    graph = NavigationGraph()
    for loc in world.locations:
        region = None
        if loc.surface is not None:
            sx, sy = loc.surface.size
            region = Region(
                center=(loc.surface.center[0], loc.surface.center[1], loc.surface.height + REGION_HEIGHT / 2),
                half_extents=(sx / 2, sy / 2, REGION_HEIGHT / 2 + 0.02),
            )
        if loc.stand_at is not None:
            x, y, yaw = loc.stand_at
            node_type: Literal["landmark", "placement"] = "landmark"
        else:
            anchor = world.location(loc.landmark).stand_at
            assert anchor is not None
            x, y, yaw = anchor
            node_type = "placement"
        graph.add_node(
            NavNode(
                name=loc.name,
                x=x,
                y=y,
                yaw=yaw,
                node_type=node_type,
                location_class=loc.class_name,
                region=region,
                landmark=None if loc.is_landmark else loc.landmark,
                parent_location=loc.part_of,
            )
        )
    for a, b, weight in world.paths:
        graph.add_edge(a, b, weight)
    return graph


def object_center_height(models: ObjectModelLibrary, class_name: str, support_height: float) -> float:
    """Height [m] of an object's centre when it stands in its class's place orientation on a
    surface at ``support_height`` (a whisk lies: its centre is 3 cm up, not 14 cm)."""
    height = models.get(class_name).placed_height if models.has(class_name) else DEFAULT_OBJECT_HEIGHT
    return support_height + height / 2


def placed_orientation(models: ObjectModelLibrary, class_name: str, yaw: float) -> Quat:
    """Orientation of an object set down in its class's place orientation, turned by ``yaw``
    about the vertical: the simulator builds the scenario's objects this way, so memory's
    first belief of an object that lies (a whisk) is lying too, not upright."""
    place = models.get(class_name).place_orientation if models.has(class_name) else (1.0, 0.0, 0.0, 0.0)
    w, x, y, z = (float(v) for v in yaw_quaternion(yaw))
    return quat_mul((w, x, y, z), place)


@dataclass
class RobotMemory:
    """Prior knowledge, working memory and long-term memory of one robot."""

    prior: PriorKnowledge
    working: WorkingMemory
    longterm: LongTermMemory
    home: Path
    scenario: Scenario

    @classmethod
    def open(
        cls,
        home: Path | None,
        scenario: Scenario,
        config: WorkingMemoryConfig | None = None,
        *,
        read_only: bool = False,
    ) -> RobotMemory:
        """Open the memory in ``home`` (default: ``$TASKEXEC_HOME``) with the scenario's beliefs.

        With ``read_only`` nothing on disk is created or written: the stores must exist and
        be current (a :class:`~knowledge.errors.StoreError` says so otherwise), the shipped
        operators and the scenario's past observations are not written into long-term
        memory, and a write to it fails. For the commands that only read memory.

        Raises:
            ScenarioError: the scenario names a class the ontology does not know, or another
                belief memory rejects; the message points at the scenario line.
        """
        home = default_home(home)
        if not read_only:
            home.mkdir(parents=True, exist_ok=True)
        ontology = Ontology.open(home, read_only=read_only)
        models = ObjectModelLibrary.load(ancestors=ontology.ancestors, classes=ontology.check_class)
        prior = PriorKnowledge(ontology, models, navigation_from_world(scenario.world))
        working = WorkingMemory(ontology.check_class, config, is_a=ontology.is_a)
        longterm = LongTermMemory(home / LONGTERM_STORE_NAME, read_only=read_only)
        memory = cls(prior, working, longterm, home, scenario)
        try:
            memory._load_beliefs()
            if not read_only:
                memory._seed_longterm()
                longterm.recorded.clear()  # what the command writes from here on is what it reports
        except BaseException:
            longterm.close()
            raise
        return memory

    def close(self) -> None:
        """Close the persistent stores."""
        self.longterm.close()

    def __enter__(self) -> RobotMemory:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # -- loading --------------------------------------------------------------------------

    def _load_beliefs(self) -> None:
        scenario, working = self.scenario, self.working
        beliefs, world = scenario.beliefs, scenario.world
        models = self.prior.object_models
        entries = sorted(beliefs.objects, key=lambda b: b.seen_ago, reverse=True)
        for belief in entries:
            seen_at = beliefs.time - belief.seen_ago
            z = object_center_height(models, belief.class_name, scenario.support_height(belief.on))
            quat = placed_orientation(models, belief.class_name, belief.yaw)
            pose = Pose.make((belief.xy[0], belief.xy[1], z), quat, what=belief.name)
            try:
                working.advance(max(seen_at, working.time))
                working.add_object(
                    belief.name,
                    belief.class_name,
                    pose,
                    np.eye(3) * belief.sigma**2,
                    existence=belief.existence,
                    motion_model=MotionModel.STATIC,
                    time=working.time,
                    last_seen=seen_at,
                )
            except KnowledgeError as exc:
                # a wrong class is blamed on the line that wrote it, which in a variant is
                # not the base file's belief
                src = (
                    (belief.class_source or belief.source) if isinstance(exc, UnknownClass) else belief.source
                )
                raise ScenarioError(
                    src.file if src else scenario.source,
                    f"belief {belief.name!r}: {exc}",
                    line=src.line if src else None,
                ) from exc
        working.advance(max(beliefs.time, working.time))
        for agent in world.agents:
            if agent.kind == "robot" and beliefs.robot_at is not None:
                stand = world.location(beliefs.robot_at).stand_at
                assert stand is not None
                x, y, yaw = stand
            else:
                x, y, yaw = world.agent_pose(agent.name)
            working.add_agent(
                agent.name, agent.kind, Pose.from_xyz_yaw(x, y, 0.0, yaw), agent.hands, time=working.time
            )
        for door, is_open in beliefs.doors.items():
            working.tell("open", (door,), is_open, source="scenario belief", time=working.time)
        for rel in beliefs.relations:
            working.tell(rel.predicate, rel.args, rel.value, source="scenario belief", time=working.time)

    def _seed_longterm(self) -> None:
        longterm = self.longterm
        # The shipped file is the authority for the shipped operators' definitions: a home
        # made by an older taskexec would otherwise keep planning with stale preconditions.
        # Only changed definitions are written, and learned trial counts are kept.
        stored = {op.name: _definition(op) for op in longterm.operators()}
        changed = [
            spec
            for spec in load_operator_file(kitchen_operators_path())
            if stored.get(spec.name) != _definition(spec)
        ]
        if changed:
            logger.info("updating %d shipped operator definition(s) in long-term memory", len(changed))
            longterm.put_operators(changed, keep_statistics=True)
        seen = {(o.instance, round(o.time, 6)) for o in longterm.observations()}
        for obs in self.scenario.beliefs.observations:
            if (obs.instance, round(obs.time, 6)) in seen:
                continue
            z = object_center_height(
                self.prior.object_models, obs.class_name, self.scenario.support_height(obs.on)
            )
            longterm.record_observation(obs.class_name, obs.instance, (obs.xy[0], obs.xy[1], z), obs.time)


def _definition(spec: OperatorSpec) -> tuple[object, ...]:
    """What an operator *is*, without what was learned about it (trial counts)."""
    return (spec.parameters, spec.precondition, spec.effects, spec.statechart, spec.cost, spec.inputs)


def kitchen_operators_path() -> Path:
    """The operator library that ships with taskexec (the kitchen operators)."""
    return Path(str(resources.files("knowledge") / "data" / "kitchen_operators.yaml"))
