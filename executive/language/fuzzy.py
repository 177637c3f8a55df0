"""Misspellings: read a word as the lexicon word one edit away, when exactly one is.

An edit is an insertion, deletion, substitution or a swap of two neighbouring letters
(optimal string alignment distance, ``rapidfuzz``). A correction is only made when it is
unique among the nearest words, so a typo never silently picks between two readings.
"""

from __future__ import annotations

import logging
from collections.abc import Iterable

from rapidfuzz import process
from rapidfuzz.distance import OSA

__all__ = ["Speller"]

logger = logging.getLogger(__name__)

#: Words shorter than this are never corrected (too many neighbours one edit away); the
#: closed vocabulary allows one letter less ("teh" -> "the").
MIN_LENGTH = 4
#: Longer words are never corrected either (nothing in the lexicon is that long; bounds the work).
MAX_LENGTH = 30


class Speller:
    """Corrects a word to the single vocabulary word within one edit of it.

    Vocabularies are tried in order (the names memory holds, then the grammar's closed
    word classes, then the ontology's labels); a correction must be unique within the
    first vocabulary that has any word at distance one, or be the only one of them that
    swaps two letters (the commonest typing slip). Words of fewer than
    :data:`MIN_LENGTH` letters are only corrected against the first two.
    """

    def __init__(self, *vocabularies: Iterable[str]) -> None:
        tiers: list[list[str]] = []
        seen: set[str] = set()
        for vocabulary in vocabularies:
            words = sorted({w for w in vocabulary if w} - seen)
            seen |= set(words)
            tiers.append(words)
        self._tiers = tiers
        self._known = frozenset(seen)
        self._cache: dict[str, str | None] = {}

    def clear_cache(self) -> None:
        """Forget the corrections made so far (benchmarks measure the cold path)."""
        self._cache.clear()

    def knows(self, word: str) -> bool:
        """True when ``word`` is in a vocabulary as written."""
        return word in self._known

    def correct(self, word: str) -> str | None:
        """The unique vocabulary word one edit from ``word``, or None."""
        if word in self._cache:
            return self._cache[word]
        result: str | None = None
        if MIN_LENGTH - 1 <= len(word) <= MAX_LENGTH and word.isalpha() and word not in self._known:
            for tier, vocabulary in enumerate(self._tiers):
                if len(word) < MIN_LENGTH and tier >= 2:
                    break
                hits = process.extract(word, vocabulary, scorer=OSA.distance, score_cutoff=1, limit=3)
                if hits:
                    # a tie is broken only by a swap of two letters ("teh": "the", not "ten")
                    swaps = [h[0] for h in hits if sorted(h[0]) == sorted(word)]
                    result = hits[0][0] if len(hits) == 1 else (swaps[0] if len(swaps) == 1 else None)
                    break
        if len(self._cache) < 65536:
            self._cache[word] = result
        return result
