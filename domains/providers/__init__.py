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
    GraspableProvider,
    HandEmptyProvider,
    HasHandProvider,
    InHandProvider,
    ObjectAtProvider,
    OpenProvider,
    RelationProvider,
    RobotAtProvider,
    content_class,
    default_registry,
)

__all__ = [
    "STANDARD_SIGNATURES",
    "BehindProvider",
    "ContainsProvider",
    "Fact",
    "GraspableProvider",
    "HandEmptyProvider",
    "HasHandProvider",
    "InHandProvider",
    "ObjectAtProvider",
    "OpenProvider",
    "PredicateProvider",
    "PredicateSignature",
    "ProviderConfig",
    "ProviderContext",
    "ProviderRegistry",
    "RelationProvider",
    "RobotAtProvider",
    "SceneInfo",
    "content_class",
    "default_registry",
]
