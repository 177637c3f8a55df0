"""Base forms of words (cups -> cup, knives -> knife, brought -> bring), offline.

``lemminflect`` ships its tables inside the wheel, so nothing is downloaded at run time.
Results are cached: a session sees the same few hundred words again and again.
"""

from __future__ import annotations

import logging
from functools import lru_cache

import lemminflect

__all__ = ["noun_lemma", "noun_lemmas", "verb_lemma"]

logger = logging.getLogger(__name__)


@lru_cache(maxsize=8192)
def noun_lemmas(word: str) -> tuple[str, ...]:
    """Every base form ``word`` may have as a noun, most likely first; ``(word,)`` if none."""
    if not word.isalpha():
        return (word,)
    found = lemminflect.getAllLemmas(word, upos="NOUN").get("NOUN")
    if not found:
        found = lemminflect.getAllLemmasOOV(word, upos="NOUN").get("NOUN", ())
    ordered = [w for w in found if w]
    if word not in ordered:
        ordered.append(word)
    return tuple(dict.fromkeys(ordered))


def noun_lemma(word: str) -> str:
    """The most likely noun base form of ``word`` (``glasses`` -> ``glass``)."""
    return noun_lemmas(word)[0]


@lru_cache(maxsize=4096)
def verb_lemma(word: str) -> str:
    """The verb base form of ``word`` (``brought`` -> ``bring``), or ``word`` itself."""
    if not word.isalpha():
        return word
    found = lemminflect.getAllLemmas(word, upos="VERB").get("VERB")
    return found[0] if found else word


@lru_cache(maxsize=8192)
def is_english_word(word: str) -> bool:
    """True when lemminflect's dictionary holds ``word`` (it is a word, not a misspelling)."""
    return word.isalpha() and bool(lemminflect.getAllLemmas(word))
