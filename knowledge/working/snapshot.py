"""A consistent, read-only view of the whole working memory at one instant.

The monitor and the domain generator read memory while perception writes it. A snapshot
shares the memory's frozen records and its dictionaries (copy-on-write: the memory copies
a dictionary before its next change once a snapshot holds it), so taking one costs O(1)
and it never changes afterwards.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

from knowledge.errors import UnknownEntity
from knowledge.geometry import Pose
from knowledge.working.instances import AgentInstance, ObjectInstance, Relation

__all__ = ["RelationKey", "WorkingMemorySnapshot"]

RelationKey = tuple[str, tuple[str, ...]]


@dataclass(frozen=True, slots=True)
class WorkingMemorySnapshot:
    """The working memory's content at ``time``.

    Attributes:
        time: the memory's time [s] when the snapshot was taken.
        objects: instance name -> :class:`ObjectInstance` (read-only mapping).
        agents: agent name -> :class:`AgentInstance` (read-only mapping).
        relations: every told relation, in the order first told.
        revision: number of changes the memory had seen; equal revisions, equal content.
    """

    time: float
    objects: Mapping[str, ObjectInstance]
    agents: Mapping[str, AgentInstance]
    relations: tuple[Relation, ...]
    revision: int = 0
    relation_index: Mapping[RelationKey, Relation] = field(default_factory=dict, repr=False, compare=False)

    def holds(self, predicate: str, args: tuple[str, ...] | list[str]) -> bool | None:
        """The told value of ``predicate(args)``, or ``None`` if nothing was told."""
        rel = self.relation_index.get((predicate, tuple(args)))
        return None if rel is None else rel.value

    def object(self, name: str) -> ObjectInstance:
        """The object instance ``name``; raises :class:`UnknownEntity` with close matches."""
        try:
            return self.objects[name]
        except KeyError:
            raise UnknownEntity(name, "object instance", self.objects.keys()) from None

    def agent(self, name: str) -> AgentInstance:
        """The agent ``name``; raises :class:`UnknownEntity` with close matches."""
        try:
            return self.agents[name]
        except KeyError:
            raise UnknownEntity(name, "agent", self.agents.keys()) from None

    def hand_pose(self, hand: str) -> tuple[str, Pose] | None:
        """``(agent name, hand pose)`` of the hand named ``hand``, or ``None``."""
        for agent in self.agents.values():
            pose = agent.hand_poses.get(hand)
            if pose is not None:
                return agent.name, pose
        return None

    def objects_attached_to(self, holder: str) -> tuple[ObjectInstance, ...]:
        """Objects whose holder is ``holder`` (directly), in name order."""
        return tuple(
            sorted((o for o in self.objects.values() if o.attached_to == holder), key=lambda o: o.name)
        )
