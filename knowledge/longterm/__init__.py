"""Long-term memory: what the robot learned itself, kept in SQLite across restarts.

Observations and the common places clustered from them, the operator library
(Object-Action Complexes with their success counts) and execution experiments. See
``docs/internals/memory-api.md`` for the contract other packages rely on.
"""

from knowledge.longterm.common_places import CommonPlace, PlaceClustering, PlacementLookup, cluster_places
from knowledge.longterm.errors import (
    ExperimentError,
    ObservationError,
    OperatorError,
    OperatorFileError,
    StoreError,
)
from knowledge.longterm.experiments import Experiment
from knowledge.longterm.memory import LONGTERM_FILE, LongTermMemory
from knowledge.longterm.observations import Observation
from knowledge.longterm.operators import (
    OPERATOR_FILE_SCHEMA,
    EffectSpec,
    OperatorSpec,
    Parameter,
    load_operator_file,
    load_operator_text,
)
from knowledge.longterm.store import SCHEMA_VERSION

__all__ = [
    "LONGTERM_FILE",
    "OPERATOR_FILE_SCHEMA",
    "SCHEMA_VERSION",
    "CommonPlace",
    "EffectSpec",
    "Experiment",
    "ExperimentError",
    "LongTermMemory",
    "Observation",
    "ObservationError",
    "OperatorError",
    "OperatorFileError",
    "OperatorSpec",
    "Parameter",
    "PlaceClustering",
    "PlacementLookup",
    "StoreError",
    "cluster_places",
    "load_operator_file",
    "load_operator_text",
]
