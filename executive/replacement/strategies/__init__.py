"""The replacement strategies that ship with taskexec (registered by ``default_registry``)."""

from executive.replacement.strategies.affordance import (
    AffordanceRule,
    AffordanceStrategy,
    load_affordance_table,
)
from executive.replacement.strategies.common_places import CommonPlacesStrategy
from executive.replacement.strategies.common_sense_locations import CommonSenseLocationsStrategy
from executive.replacement.strategies.human_feedback import HumanFeedbackStrategy

__all__ = [
    "AffordanceRule",
    "AffordanceStrategy",
    "CommonPlacesStrategy",
    "CommonSenseLocationsStrategy",
    "HumanFeedbackStrategy",
    "load_affordance_table",
]
