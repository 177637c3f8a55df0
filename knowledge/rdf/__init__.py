"""The whole robot memory as RDF: Turtle export and import, and SPARQL queries.

People should be able to inspect what the robot believes and has learned with standard
tools (a Turtle file in any RDF browser, a SPARQL query from the command line), without
learning taskexec's Python API. This module maps the three memories to one RDF graph:

* prior knowledge: every class as an ``owl:Class`` with ``rdfs:subClassOf`` and ``rdfs:label``;
* working memory: object instances (typed with their class, so
  ``?o a/rdfs:subClassOf* cls:container`` finds every container), agents and relations;
* long-term memory: observations, operators with their counts, experiments.

Vocabulary terms live in :data:`MEM` (``https://taskexec.dev/memory#``); individuals are
``https://taskexec.dev/memory/<kind>/<name>``. Numbers are written as ``xsd:decimal`` from
Python's shortest round-trip representation, so that an export read back gives the same
floats bit for bit (rdflib's Turtle writer shortens ``xsd:double`` to six digits). Ordered
sequences (a pose's covariance, an operator's parameters, a relation's arguments) are RDF
lists; sets (a class's parents and labels) come back sorted.

The functions work on the parts of the memory (so each part can be tested alone) or on any
object with ``.prior``, ``.working`` and ``.longterm`` attributes (the ``RobotMemory`` facade).
Working-memory records are read by the field names of ``docs/internals/memory-api.md``.
"""

from knowledge.rdf.reading import import_turtle, load_turtle
from knowledge.rdf.records import (
    BASE,
    MEM,
    AgentRecord,
    MemoryContents,
    MemoryLike,
    ObjectRecord,
    PriorClass,
    RdfError,
    WorkingRecords,
    contents_from_parts,
    prior_classes_of,
)
from knowledge.rdf.sparql import QUERY_ROWS, QUERY_SECONDS, query
from knowledge.rdf.writing import export_turtle, graph_from_contents, graph_from_memory, graph_of

__all__ = [
    "BASE",
    "MEM",
    "QUERY_ROWS",
    "QUERY_SECONDS",
    "AgentRecord",
    "MemoryContents",
    "MemoryLike",
    "ObjectRecord",
    "PriorClass",
    "RdfError",
    "WorkingRecords",
    "contents_from_parts",
    "export_turtle",
    "graph_from_contents",
    "graph_from_memory",
    "graph_of",
    "import_turtle",
    "load_turtle",
    "prior_classes_of",
    "query",
]
