"""Working memory: the robot's current, volatile beliefs about objects, agents and facts.

Object instances carry a pose, a position covariance fused from localizations with a
Kalman filter, an existence certainty and a motion model; agents carry base and hand poses
and a joint state; relations are told facts. Readers take O(1) read-only snapshots;
subscribers hear of every change. See ``docs/internals/memory-api.md``.
"""

from knowledge.working.config import WorkingMemoryConfig
from knowledge.working.errors import (
    InvalidAttachment,
    InvalidConfidence,
    InvalidConfig,
    InvalidValue,
    TimeWentBackwards,
    WorkingMemoryError,
)
from knowledge.working.instances import AgentInstance, MemoryChange, MotionModel, ObjectInstance, Relation
from knowledge.working.memory import AGENT_KINDS, Subscriber, WorkingMemory
from knowledge.working.snapshot import WorkingMemorySnapshot

__all__ = [
    "AGENT_KINDS",
    "AgentInstance",
    "InvalidAttachment",
    "InvalidConfidence",
    "InvalidConfig",
    "InvalidValue",
    "MemoryChange",
    "MotionModel",
    "ObjectInstance",
    "Relation",
    "Subscriber",
    "TimeWentBackwards",
    "WorkingMemory",
    "WorkingMemoryConfig",
    "WorkingMemoryError",
    "WorkingMemorySnapshot",
]
