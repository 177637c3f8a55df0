"""Hierarchical statecharts with data flow: the model, its interpreter, loaders and renderers.

A product of its own: it needs nothing from the rest of taskexec but the root error
(``knowledge.errors.TaskexecError``). See ``docs/statecharts.md``.

Typical use::

    from skills.statechart import Interpreter, load_chart
    chart = load_chart("skills/charts/bring_object_skeleton.yaml")
    it = Interpreter(chart).start({"object": "green_cup", "destination": "dining_table"})
    it.send("arrived")
    print(it.configuration)
"""

from skills.statechart.active import ActiveState, RemoteHandle
from skills.statechart.behaviour import (
    BehaviourRegistry,
    Cancellation,
    Converter,
    Extensions,
    FunctionRegistry,
    Note,
    StateBehaviour,
    StateContext,
    TransitionData,
    TransitionFunction,
)
from skills.statechart.builder import (
    ChartBuilder,
    StateBuilder,
    constant,
    from_event,
    from_output,
    from_parent_input,
    from_parent_local,
    param,
    to_parent_local,
    to_parent_output,
)
from skills.statechart.clock import Clock, SimulatedClock, TimerHandle, WallClock
from skills.statechart.conditions import Check, CheckRegistry, parse_condition, to_text
from skills.statechart.datatypes import ParamType, TypeRegistry
from skills.statechart.errors import (
    ChartLoadError,
    ConditionError,
    GroupNotReady,
    InterpreterError,
    InvalidTransition,
    ParameterMappingError,
    ParameterTypeError,
    ProfileError,
    RemoteGroupError,
    StatechartError,
    UnknownName,
    UnknownParameter,
    UnknownState,
    UnknownType,
)
from skills.statechart.groups import Group, Services
from skills.statechart.interpreter import Interpreter
from skills.statechart.io import load_chart, load_chart_text, load_profiles
from skills.statechart.listeners import (
    ChartFinished,
    ConditionFired,
    EventDropped,
    EventReceived,
    JsonLinesTrace,
    LoggingListener,
    MetaEvent,
    Recorder,
    StateEntered,
    StateExited,
    StateFailed,
    TransitionTaken,
    read_trace,
    replay_configuration,
)
from skills.statechart.model import (
    FAILURE_EVENT,
    NO_DEFAULT,
    ChartSpec,
    ConditionSpec,
    InitialSpec,
    MappingSource,
    MappingSpec,
    MappingTarget,
    ObserverSpec,
    ParameterSpec,
    StateSpec,
    SubstateKind,
    SubstateSpec,
    TimerSpec,
    TransitionSpec,
)
from skills.statechart.observers import Observer
from skills.statechart.profiles import Profile, ProfileTree
from skills.statechart.registry import ChartRegistry
from skills.statechart.remote import RemoteGroup
from skills.statechart.render import render, to_dot, to_mermaid, to_svg
from skills.statechart.snapshot import ConfigurationSnapshot, StateSnapshot
from skills.statechart.validation import validate_chart

__all__ = [
    "FAILURE_EVENT",
    "NO_DEFAULT",
    "ActiveState",
    "BehaviourRegistry",
    "Cancellation",
    # building and loading
    "ChartBuilder",
    "ChartFinished",
    "ChartLoadError",
    "ChartRegistry",
    # model
    "ChartSpec",
    "Check",
    "CheckRegistry",
    "Clock",
    "ConditionError",
    "ConditionFired",
    "ConditionSpec",
    # inspection
    "ConfigurationSnapshot",
    "Converter",
    "EventDropped",
    "EventReceived",
    # extensions
    "Extensions",
    "FunctionRegistry",
    "Group",
    "GroupNotReady",
    "InitialSpec",
    # running
    "Interpreter",
    "InterpreterError",
    "InvalidTransition",
    "JsonLinesTrace",
    "LoggingListener",
    "MappingSource",
    "MappingSpec",
    "MappingTarget",
    "MetaEvent",
    "Note",
    "Observer",
    "ObserverSpec",
    "ParamType",
    "ParameterMappingError",
    "ParameterSpec",
    "ParameterTypeError",
    "Profile",
    "ProfileError",
    "ProfileTree",
    "Recorder",
    "RemoteGroup",
    "RemoteGroupError",
    "RemoteHandle",
    "Services",
    "SimulatedClock",
    "StateBehaviour",
    "StateBuilder",
    "StateContext",
    "StateEntered",
    "StateExited",
    "StateFailed",
    "StateSnapshot",
    "StateSpec",
    # errors
    "StatechartError",
    "SubstateKind",
    "SubstateSpec",
    "TimerHandle",
    "TimerSpec",
    "TransitionData",
    "TransitionFunction",
    "TransitionSpec",
    "TransitionTaken",
    "TypeRegistry",
    "UnknownName",
    "UnknownParameter",
    "UnknownState",
    "UnknownType",
    "WallClock",
    "constant",
    "from_event",
    "from_output",
    "from_parent_input",
    "from_parent_local",
    "load_chart",
    "load_chart_text",
    "load_profiles",
    "param",
    "parse_condition",
    "read_trace",
    "render",
    "replay_configuration",
    "to_dot",
    "to_mermaid",
    "to_parent_local",
    "to_parent_output",
    "to_svg",
    "to_text",
    "validate_chart",
]
