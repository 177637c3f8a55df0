"""Symbol replacement: make every object and place a goal names plannable (dissertation §6.3).

``SymbolReplacementManager.rewrite(goal, memory, responder)`` resolves class words to
instances, puts location hypotheses into working memory for objects not seen, and
replaces objects the robot cannot get by others that afford the same (after the person
agrees). Strategies live in a :class:`StrategyRegistry`; see ``docs/replacement.md``.
"""

from executive.replacement.context import ReplacementContext, SymbolQuery
from executive.replacement.errors import (
    CommonSenseTableError,
    DuplicateStrategy,
    InvalidProposal,
    InvalidStrategy,
    ReplacementError,
    ReplacementFailed,
    ScriptExhausted,
    StrategyOutcome,
    TooManyUnseen,
    TrustFileError,
    UnknownHypothesis,
    UnknownStrategy,
    UnknownSymbol,
)
from executive.replacement.hypotheses import Hypothesis, HypothesisBook
from executive.replacement.manager import SymbolReplacementManager
from executive.replacement.proposals import Proposal, StrategyResult
from executive.replacement.registry import (
    ENTRY_POINT_GROUP,
    LocationStrategy,
    ObjectStrategy,
    StrategyRegistry,
    default_registry,
)
from executive.replacement.responder import Answer, FixedResponder, Question, Responder, ScriptedResponder
from executive.replacement.rewrite import Replacement, Rewrite, SymbolMap
from executive.replacement.trust import TRUST_FILE, TrustTable

__all__ = [
    "ENTRY_POINT_GROUP",
    "TRUST_FILE",
    "Answer",
    "CommonSenseTableError",
    "DuplicateStrategy",
    "FixedResponder",
    "Hypothesis",
    "HypothesisBook",
    "InvalidProposal",
    "InvalidStrategy",
    "LocationStrategy",
    "ObjectStrategy",
    "Proposal",
    "Question",
    "Replacement",
    "ReplacementContext",
    "ReplacementError",
    "ReplacementFailed",
    "Responder",
    "Rewrite",
    "ScriptExhausted",
    "ScriptedResponder",
    "StrategyOutcome",
    "StrategyRegistry",
    "StrategyResult",
    "SymbolMap",
    "SymbolQuery",
    "SymbolReplacementManager",
    "TooManyUnseen",
    "TrustFileError",
    "TrustTable",
    "UnknownHypothesis",
    "UnknownStrategy",
    "UnknownSymbol",
    "default_registry",
]
