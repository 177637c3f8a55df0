"""Natural-language requests grounded in the robot's memory (``taskexec parse``).

Text -> tagged words (``tagger``) -> lark LALR parse (``grammar.lark``) -> noun phrases
grounded against a :class:`Lexicon` of ontology classes and memory entities
(``grounding``) -> a frozen :class:`Request` with the goal in the goal language or the
operator calls of direct mode (``intents``). See docs/language.md.
"""

from executive.language.clauses import assemble_goal, builder
from executive.language.errors import LanguageError, LexiconError, NothingToReferTo, NotUnderstood
from executive.language.grounding import Grounder, NounPhrase
from executive.language.intents import BUILDERS
from executive.language.lexicon import DoorInfo, Entity, Lexicon, LocationInfo, OntologyLike, SnapshotLike
from executive.language.parser import GRAMMAR_PATH, RequestParser, parse_request
from executive.language.request import (
    Answer,
    Clarification,
    Clause,
    Context,
    DirectCommand,
    GroundedNoun,
    Intent,
    MemoryUpdate,
    NounKind,
    Request,
)

__all__ = [
    "BUILDERS",
    "GRAMMAR_PATH",
    "Answer",
    "Clarification",
    "Clause",
    "Context",
    "DirectCommand",
    "DoorInfo",
    "Entity",
    "GroundedNoun",
    "Grounder",
    "Intent",
    "LanguageError",
    "Lexicon",
    "LexiconError",
    "LocationInfo",
    "MemoryUpdate",
    "NotUnderstood",
    "NothingToReferTo",
    "NounKind",
    "NounPhrase",
    "OntologyLike",
    "Request",
    "RequestParser",
    "SnapshotLike",
    "assemble_goal",
    "builder",
    "parse_request",
]
