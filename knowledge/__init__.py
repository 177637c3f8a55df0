"""The robot memory: prior knowledge, working memory and long-term memory.

Everything else in taskexec reads and writes the robot's memory; this package has no
dependency on the other taskexec packages.
"""

from knowledge.errors import (
    DuplicateInstance,
    InvalidCovariance,
    InvalidPose,
    KnowledgeError,
    ScenarioError,
    StoreError,
    TaskexecError,
    UnknownClass,
    UnknownEntity,
)

__all__ = [
    "DuplicateInstance",
    "InvalidCovariance",
    "InvalidPose",
    "KnowledgeError",
    "ScenarioError",
    "StoreError",
    "TaskexecError",
    "UnknownClass",
    "UnknownEntity",
]
