"""Benchmark: parsing natural-language requests (executive/language) on the dinner memory.

Measures the parse time of every sentence of the test corpus (tests/executive/language/
corpus.yaml, understood and refused ones alike): each sentence parsed ``--repeats`` times,
its median kept; reported are the median, 95th percentile and maximum over sentences.
Also: building the lexicon from the memory, the first parse in a process (grammar
built), and the same corpus against a lexicon with ``--extra`` more object instances, for
the in-run ratio. Target: median <= 20 ms per sentence (the dissertation's language
component took 0.26 s on average).

    python -m bench.language_bench [--repeats 7] [--extra 1000]
"""

from __future__ import annotations

import argparse
import contextlib
import logging
import shutil
import statistics
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from bench.report import write_section
from executive.language import Lexicon, NotUnderstood, parse_request
from executive.language.lemmatizer import noun_lemmas, verb_lemma
from executive.language.parser import grammar
from knowledge.memory import RobotMemory
from knowledge.scenario import load_scenario

CORPUS = Path(__file__).resolve().parent.parent / "tests" / "executive" / "language" / "corpus.yaml"
TARGET_MS = 20.0
DISSERTATION_MS = 260.0


@dataclass(frozen=True)
class _Obj:
    class_name: str


@dataclass(frozen=True)
class _Snapshot:
    objects: dict[str, Any]
    agents: dict[str, Any]


def _time_cold(sentences: list[str], lexicon: Lexicon) -> list[float]:
    """Each sentence once, with the word caches (lemmas, spelling) emptied before it."""
    out = []
    for text in sentences:
        noun_lemmas.cache_clear()
        verb_lemma.cache_clear()
        lexicon.speller.clear_cache()
        start = time.perf_counter()
        with contextlib.suppress(NotUnderstood):
            parse_request(text, lexicon)
        out.append((time.perf_counter() - start) * 1000.0)
    return out


def _time_corpus(sentences: list[str], lexicon: Lexicon, repeats: int) -> list[float]:
    medians = []
    for text in sentences:
        times = []
        for _ in range(repeats):
            start = time.perf_counter()
            with contextlib.suppress(NotUnderstood):
                parse_request(text, lexicon)
            times.append(time.perf_counter() - start)
        medians.append(statistics.median(times) * 1000.0)
    return medians


def _stats(values: list[float]) -> tuple[float, float, float]:
    ordered = sorted(values)
    p95 = ordered[min(len(ordered) - 1, round(0.95 * (len(ordered) - 1)))]
    return statistics.median(ordered), p95, ordered[-1]


def _big_lexicon(memory: RobotMemory, extra: int) -> Lexicon:
    snapshot = memory.working.snapshot()
    objects: dict[str, Any] = {n: _Obj(o.class_name) for n, o in snapshot.objects.items()}
    classes = sorted({o.class_name for o in snapshot.objects.values()})
    colours = ["red", "green", "blue", "yellow", "white", "black", "orange", "grey"]
    for i in range(extra):
        cls = classes[i % len(classes)]
        objects[f"{colours[i % len(colours)]}_{cls}_{i}"] = _Obj(cls)
    return Lexicon.from_memory(memory, _Snapshot(objects, dict(snapshot.agents)))


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--extra", type=int, default=1000, help="extra object instances for the scaling run")
    parser.add_argument("--no-write", action="store_true", help="print only; leave docs/BENCHMARKS.md alone")
    args = parser.parse_args()
    logging.basicConfig(level=logging.WARNING)
    sentences = [e["text"] for e in yaml.safe_load(CORPUS.read_text(encoding="utf-8"))]
    home = Path(tempfile.mkdtemp(prefix="language-bench-"))
    try:
        memory = RobotMemory.open(home, load_scenario("dinner"))
        start = time.perf_counter()
        lexicon = Lexicon.from_memory(memory)
        build_ms = (time.perf_counter() - start) * 1000.0
        grammar.cache_clear()
        start = time.perf_counter()
        parse_request("bring me the juice", lexicon)
        first_ms = (time.perf_counter() - start) * 1000.0
        cold = _time_cold(sentences, lexicon)
        per_sentence = _time_corpus(sentences, lexicon, args.repeats)
        big = _big_lexicon(memory, args.extra)
        big_entities = len(big.entities)
        per_sentence_big = _time_corpus(sentences, big, max(3, args.repeats // 2))
        memory.close()
    finally:
        shutil.rmtree(home, ignore_errors=True)
    med, p95, worst = _stats(per_sentence)
    bmed, bp95, bworst = _stats(per_sentence_big)
    cmed, cp95, cworst = _stats(cold)
    verdict = "meets" if med <= TARGET_MS else "misses"
    body = (
        "## language\n\n"
        f"Parsing the {len(sentences)} sentences of the language test corpus against the dinner scenario's "
        f"memory ({len(lexicon.entities)} entities, {len(lexicon.class_phrases)} class phrases); "
        f"per sentence the median of {args.repeats} parses, then over sentences:\n\n"
        "| lexicon | median [ms] | 95th percentile [ms] | max [ms] |\n|---|---|---|---|\n"
        f"| dinner memory | {med:.2f} | {p95:.2f} | {worst:.2f} |\n"
        f"| dinner memory, each sentence once with the word caches emptied | {cmed:.2f} | {cp95:.2f} | "
        f"{cworst:.2f} |\n"
        f"| + {args.extra} object instances ({big_entities} entities) | {bmed:.2f} | {bp95:.2f} | "
        f"{bworst:.2f} |\n\n"
        f"The median {verdict} the target of {TARGET_MS:.0f} ms per sentence; it is "
        f"{DISSERTATION_MS / med:.0f}× below the dissertation's language component "
        "(0.26 s on average). "
        f"With {args.extra} more instances the median is {bmed / med:.2f}× the dinner memory's. "
        f"Building the lexicon from the memory: {build_ms:.0f} ms; the first parse of a process, which loads "
        f"lemminflect's tables and builds the LALR tables: {first_ms:.0f} ms.\n"
    )
    print(body)
    if not args.no_write:
        write_section("language", body)
    return 0 if med <= TARGET_MS else 1


if __name__ == "__main__":
    sys.exit(main())
