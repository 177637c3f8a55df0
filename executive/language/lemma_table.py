"""lemminflect's lemma dictionary, kept as a flat table in the memory folder.

lemminflect reads its dictionary (about 70,000 words in a gzipped text file) on the first
lookup of every process: about half a second, most of what ``taskexec parse`` waits for.
The same words with their lemmas, one string per word in a :mod:`marshal` file, load in a
few hundredths of a second. The file is derived data: its name carries lemminflect's
version and the interpreter's (marshal's format is the interpreter's), anything that does
not read back as a table of strings is ignored, and lemminflect stays the source of truth
(its out-of-vocabulary rules are used as before, for words the table does not hold).
"""

from __future__ import annotations

import logging
import marshal
import os
import sys
from collections.abc import Iterator
from importlib import metadata
from pathlib import Path

__all__ = ["LemmaTable", "cache_path"]

logger = logging.getLogger(__name__)

#: Parts of speech the table keeps, as lemminflect names them.
UPOS = ("NOUN", "VERB", "ADJ", "ADV", "AUX", "PROPN")


def cache_path(folder: Path) -> Path:
    """Where the table for this lemminflect and this interpreter lives inside ``folder``.

    A dot file: it is derived data that may be deleted at any time, not memory, and like
    the store's lock file it is not one of the memory's files (a command that is refused
    may still have made it while it read the sentence).
    """
    version = metadata.version("lemminflect")
    return folder / f".lemmas-{version}-py{sys.version_info[0]}{sys.version_info[1]}.marshal"


class LemmaTable:
    """Lemmas by word and part of speech: ``lemmas("brought", "VERB") == ("bring",)``.

    Entries are stored as ``"UPOS:lemma/lemma;UPOS:lemma"`` and split on lookup: a handful
    of words per sentence are looked up, and one string per word loads fastest.
    """

    def __init__(self, entries: dict[str, str]) -> None:
        self._entries = entries

    @classmethod
    def from_lemminflect(cls) -> LemmaTable:
        """The table built from lemminflect's dictionary and its overrides (the slow load)."""
        from lemminflect.core.Lemmatizer import Lemmatizer

        lemmatizer = Lemmatizer()
        merged: dict[str, dict[str, tuple[str, ...]]] = {}
        for word, by_pos in lemmatizer._getLemmaDict().items():
            merged[word] = dict(by_pos)
        for word, by_pos in lemmatizer._getOverridesDict().items():
            merged.setdefault(word, {}).update(by_pos)
        entries = {
            word: ";".join(f"{pos}:{'/'.join(forms)}" for pos, forms in by_pos.items() if forms)
            for word, by_pos in merged.items()
        }
        return cls(entries)

    @classmethod
    def load(cls, path: Path) -> LemmaTable | None:
        """The table stored at ``path``; None where there is none or it does not read as one."""
        try:
            data = path.read_bytes()
        except OSError:
            return None
        try:
            entries = marshal.loads(data)
        except (EOFError, ValueError, TypeError):
            logger.info("lemma table %s does not read back; lemminflect is used", path)
            return None
        if not isinstance(entries, dict) or not all(
            isinstance(k, str) and isinstance(v, str) for k, v in list(entries.items())[:64]
        ):
            logger.info("lemma table %s is not a table of words; lemminflect is used", path)
            return None
        return cls(entries)

    def save(self, path: Path) -> bool:
        """Write the table to ``path`` (whole or not at all); False where the folder refuses."""
        tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
        try:
            with open(tmp, "wb") as out:
                marshal.dump(self._entries, out)
            os.replace(tmp, path)
        except OSError:
            tmp.unlink(missing_ok=True)
            return False
        return True

    def __iter__(self) -> Iterator[str]:
        return iter(self._entries)

    def __contains__(self, word: str) -> bool:
        return word in self._entries

    def __len__(self) -> int:
        return len(self._entries)

    def lemmas(self, word: str, upos: str) -> tuple[str, ...]:
        """The lemmas of ``word`` as ``upos``, most likely first; () where the table has none."""
        entry = self._entries.get(word)
        if not entry:
            return ()
        for part in entry.split(";"):
            pos, _, forms = part.partition(":")
            if pos == upos:
                return tuple(forms.split("/"))
        return ()
