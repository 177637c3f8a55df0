"""Base forms of words (cups -> cup, knives -> knife, brought -> bring), offline.

``lemminflect`` ships its tables inside the wheel, so nothing is downloaded at run time.
Its dictionary takes half a second to load, so a command that has a memory folder reads it
from a flat copy there (:mod:`executive.language.lemma_table`), made on the first lookup of a
command that may write the folder. Results are cached: a session sees the same few hundred
words again and again.
"""

from __future__ import annotations

import logging
from functools import lru_cache
from pathlib import Path

from executive.language.lemma_table import LemmaTable, cache_path

__all__ = ["is_english_word", "noun_lemma", "noun_lemmas", "use_folder", "verb_lemma"]

logger = logging.getLogger(__name__)

_folder: Path | None = None  #: the memory folder that may hold the table
_may_write = False  #: whether a missing table is made there
_table: LemmaTable | None = None
_resolved = False  #: whether the table was looked for since the folder was named


def use_folder(folder: Path | None, *, write: bool) -> None:
    """Read the lemma table from ``folder`` (a memory folder); ``write``: make it there when it
    is missing (commands that only read leave the folder as it is)."""
    global _folder, _may_write, _table, _resolved
    _folder, _may_write, _table, _resolved = folder, write, None, False
    _clear_caches()


def _lookup_table() -> LemmaTable | None:
    global _table, _resolved
    if not _resolved:
        _resolved = True
        if _folder is not None:
            path = cache_path(_folder)
            _table = LemmaTable.load(path)
            if _table is None and _may_write:
                _table = LemmaTable.from_lemminflect()
                if not _table.save(path):
                    logger.info("could not write the lemma table to %s", path)
    return _table


def _lemmas(word: str, upos: str | None) -> dict[str, tuple[str, ...]]:
    """lemminflect's ``getAllLemmas``, from the folder's table where there is one."""
    table = _lookup_table()
    if table is not None and word.islower():
        if upos is None:
            return {"ANY": (word,)} if word in table else {}
        found = table.lemmas(word, upos)
        return {upos: found} if found else {}
    import lemminflect

    return lemminflect.getAllLemmas(word, upos=upos) if upos else lemminflect.getAllLemmas(word)


@lru_cache(maxsize=8192)
def noun_lemmas(word: str) -> tuple[str, ...]:
    """Every base form ``word`` may have as a noun, most likely first; ``(word,)`` if none."""
    if not word.isalpha():
        return (word,)
    found = _lemmas(word, "NOUN").get("NOUN")
    if not found:
        import lemminflect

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
    found = _lemmas(word, "VERB").get("VERB")
    return found[0] if found else word


@lru_cache(maxsize=8192)
def is_english_word(word: str) -> bool:
    """True when lemminflect's dictionary holds ``word`` (it is a word, not a misspelling)."""
    return word.isalpha() and bool(_lemmas(word, None))


def _clear_caches() -> None:
    for cached in (noun_lemmas, verb_lemma, is_english_word):
        cached.cache_clear()
