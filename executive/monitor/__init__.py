"""The task execution monitor: plans, runs and checks each step, replans when the world disagrees.

Typical use (the real parts are wired by :func:`executive.monitor.adapters.build_monitor`)::

    monitor = TaskMonitor(planner=..., executor=..., state=MemoryState(memory), replacer=...)
    result = monitor.run("(objectAt salad_bowl sideboard)")
    result.success, [s.outcome for s in result.steps], result.failure_reason
"""

from executive.monitor.adapters import (
    DomainsPlanner,
    HumanResponder,
    OACStepExecutor,
    ReplacementAdapter,
    build_monitor,
)
from executive.monitor.errors import InvalidMonitorConfig, MonitorBusy, MonitorError
from executive.monitor.events import (
    GoalUndone,
    MonitorEvent,
    MonitorListener,
    PlanMade,
    Replanning,
    RequestFinished,
    RequestStarted,
    Resolved,
    StepFinished,
    StepStarted,
    describe,
)
from executive.monitor.monitor import MonitorConfig, TaskMonitor
from executive.monitor.outcomes import (
    CauseKind,
    Execution,
    FailureCause,
    PlanRecord,
    Replan,
    ReplanReason,
    RequestResult,
    StepOutcome,
    StepResult,
)
from executive.monitor.protection import GoalLedger, Protection, Undone
from executive.monitor.protocols import PlanAnswer, Planner, Replacer, Resolution, StepExecutor, SymbolicState
from executive.monitor.recovery import LADDERS, Reconciled, RecoveryActions, Rung, register_ladder
from executive.monitor.robot_session import RobotSession
from executive.monitor.symbolic import MemoryState

__all__ = [
    "LADDERS",
    "CauseKind",
    "DomainsPlanner",
    "Execution",
    "FailureCause",
    "GoalLedger",
    "GoalUndone",
    "HumanResponder",
    "InvalidMonitorConfig",
    "MemoryState",
    "MonitorBusy",
    "MonitorConfig",
    "MonitorError",
    "MonitorEvent",
    "MonitorListener",
    "OACStepExecutor",
    "PlanAnswer",
    "PlanMade",
    "PlanRecord",
    "Planner",
    "Protection",
    "Reconciled",
    "RecoveryActions",
    "ReplacementAdapter",
    "Replacer",
    "Replan",
    "ReplanReason",
    "Replanning",
    "RequestFinished",
    "RequestResult",
    "RequestStarted",
    "Resolution",
    "Resolved",
    "RobotSession",
    "Rung",
    "StepExecutor",
    "StepFinished",
    "StepOutcome",
    "StepResult",
    "StepStarted",
    "SymbolicState",
    "TaskMonitor",
    "Undone",
    "build_monitor",
    "describe",
    "register_ladder",
]
