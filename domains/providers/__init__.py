"""Predicate providers (continuous memory -> symbolic facts) and their registry."""

from domains.providers.base import (
    Fact,
    PredicateProvider,
    PredicateSignature,
    ProviderConfig,
    ProviderContext,
    ProviderRegistry,
    SceneInfo,
)
from domains.providers.standard import (
    STANDARD_SIGNATURES,
    BehindProvider,
    ContainsProvider,
    HasHandProvider,
    content_class,
    GraspableProvider,
    HandEmptyProvider,
    InHandProvider,
    ObjectAtProvider,
    OpenProvider,
    RelationProvider,
    RobotAtProvider,
    default_registry,
)

__all__ = [
    "Fact",
    "PredicateProvider",
    "PredicateSignature",
    "ProviderConfig",
    "ProviderContext",
    "ProviderRegistry",
    "SceneInfo",
    "ContainsProvider",
    "HasHandProvider",
    "content_class",
    "STANDARD_SIGNATURES",
    "BehindProvider",
    "GraspableProvider",
    "HandEmptyProvider",
    "InHandProvider",
    "ObjectAtProvider",
    "OpenProvider",
    "RelationProvider",
    "RobotAtProvider",
    "default_registry",
]
