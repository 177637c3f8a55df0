"""SPARQL queries over the memory's graph, with a time limit and a result-size limit.

A query that would reach beyond the memory (``SERVICE``) is refused before it runs.
"""

from __future__ import annotations

import logging
import signal
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any, cast

from rdflib import RDF, RDFS, XSD, Graph, Namespace
from rdflib.namespace import OWL
from rdflib.plugins.sparql import prepareQuery
from rdflib.plugins.sparql.parserutils import CompValue

from knowledge.rdf.records import BASE, KINDS, MEM, MemoryLike, RdfError
from knowledge.rdf.writing import graph_of

__all__ = ["QUERY_ROWS", "QUERY_SECONDS", "query"]

logger = logging.getLogger(__name__)

_PREFIXES = {
    "mem": MEM,
    "rdf": RDF,
    "rdfs": RDFS,
    "owl": OWL,
    "xsd": XSD,
    **{("cls" if k == "class" else k): Namespace(f"{BASE}{k}/") for k in KINDS},
}


#: limits of :func:`query` unless the caller gives others: a short query can ask for a
#: cross join of the whole memory graph, and a person's query must not hang the robot's tools
QUERY_SECONDS = 10.0
QUERY_ROWS = 10_000


def query(
    source: MemoryLike | Graph,
    sparql: str,
    *,
    timeout: float | None = QUERY_SECONDS,
    max_rows: int | None = QUERY_ROWS,
) -> list[dict[str, str]]:
    """Run a SPARQL query over the memory graph; each result row as ``{variable: text}``.

    The prefixes ``mem:``, ``cls:`` (classes), ``object:``, ``agent:``, ``operator:``,
    ``rdf:``, ``rdfs:``, ``owl:`` and ``xsd:`` are predefined. SELECT rows leave out
    unbound variables; ASK gives ``[{"ask": "true"|"false"}]``; CONSTRUCT and DESCRIBE
    give one row per triple (``subject``, ``predicate``, ``object``). The query reads the
    memory graph only: ``SERVICE`` (a query sent to another endpoint, or a file) is refused,
    and updates (``LOAD``, ``INSERT``, ...) do not parse as queries.

    Args:
        timeout: wall-clock limit [s] on evaluating it (None: none); enforced by a timer
            signal, so only in the main thread.
        max_rows: the most result rows (None: any number).

    Raises:
        RdfError: the query does not parse, uses SERVICE, runs past ``timeout``, has more
            than ``max_rows`` rows, or cannot be evaluated (the message quotes the reason).
    """
    graph = source if isinstance(source, Graph) else graph_of(source)
    try:
        prepared = prepareQuery(sparql, initNs=_PREFIXES)
    except Exception as exc:  # pyparsing's errors have no common base with rdflib's
        raise _query_error(exc, sparql) from None
    if _uses_service(prepared.algebra):
        raise RdfError("SPARQL SERVICE is refused: a query reads the robot's memory only")
    try:
        with _time_limit(timeout, sparql):
            return _rows(graph.query(prepared), max_rows)
    except RdfError:
        raise
    except Exception as exc:  # rdflib's evaluation errors have no common base
        raise _query_error(exc, sparql) from None


def _rows(result: Any, max_rows: int | None) -> list[dict[str, str]]:
    if result.type == "ASK":
        return [{"ask": "true" if result.askAnswer else "false"}]
    rows: list[dict[str, str]] = []
    names = [str(v) for v in result.vars or ()] if result.type == "SELECT" else []
    for row in result:
        if max_rows is not None and len(rows) >= max_rows:
            raise RdfError(f"the query has more than {max_rows} result rows; add a LIMIT")
        values = tuple(cast(Any, row))
        if result.type == "SELECT":
            rows.append({n: str(v) for n, v in zip(names, values, strict=True) if v is not None})
        else:
            s, p, o = values
            rows.append({"subject": str(s), "predicate": str(p), "object": str(o)})
    return rows


def _uses_service(node: Any) -> bool:
    if isinstance(node, CompValue):
        return node.name == "ServiceGraphPattern" or any(_uses_service(v) for v in node.values())
    if isinstance(node, (list, tuple)):
        return any(_uses_service(v) for v in node)
    return False


class _QueryTimeout(Exception):
    pass


@contextmanager
def _time_limit(seconds: float | None, sparql: str) -> Iterator[None]:
    """Raise RdfError when the block runs past ``seconds`` (main thread only: a timer signal)."""
    if seconds is None or threading.current_thread() is not threading.main_thread():
        yield
        return

    def expire(_signum: int, _frame: object) -> None:
        raise _QueryTimeout

    previous = signal.signal(signal.SIGALRM, expire)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    except _QueryTimeout:
        raise RdfError(
            f"the query ran past {seconds:g} s and was stopped; query was: {sparql.strip()[:200]!r}"
        ) from None
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0.0)
        signal.signal(signal.SIGALRM, previous)


def _query_error(exc: Exception, sparql: str) -> RdfError:
    first_line = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
    return RdfError(f"SPARQL query failed: {first_line}; query was: {sparql.strip()[:200]!r}")
