"""From text to the grammar's terminals: normalising, spelling, phrases, word classes.

The parser's lexer is this module (a lark custom lexer), because the terminals of the
request grammar are word classes: which class a word belongs to depends on the closed
vocabulary (``vocabulary.py``), on the lexicon (a misspelt noun is read as the lexicon
word one edit away) and on its position ("place" is a verb where a clause starts and a
noun in "place setting").

Steps, each a pure function of the text and the lexicon:

1. :func:`normalise`: lower case, contractions expanded, sentence ends (``. ! ? ;``) and
   commas kept as marks, every other character a space.
2. spelling: a word that is neither in the vocabulary, nor a known lemma, nor an English
   word of lemminflect's dictionary is replaced by the unique lexicon word one edit
   away, if there is one.
3. phrases of several words (politeness, "pick up", "next to", ...), longest first.
4. word classes, with the context rules that need one word of look-ahead.
"""

from __future__ import annotations

import logging
import re
import unicodedata
from collections.abc import Iterator
from dataclasses import dataclass

from lark import Token
from lark.lexer import Lexer

from executive.language.lemmatizer import is_english_word, noun_lemma, verb_lemma
from executive.language.lexicon import Lexicon
from executive.language.vocabulary import (
    CONTRACTIONS,
    FILLERS,
    NUMBERS,
    ORDINALS,
    PHRASE_NUMBERS,
    PHRASES,
    STATES,
    VERB_POSITION_ONLY,
    VERBS,
    WORDS,
)

__all__ = ["MAX_CHARACTERS", "Tagged", "TaggedLexer", "Word", "normalise", "tag"]

logger = logging.getLogger(__name__)

#: Longer utterances are refused (NotUnderstood) before any work is done.
MAX_CHARACTERS = 2000

_MAX_PHRASE = max(len(p) for p in PHRASES)
#: words are letters of any script, digits and apostrophes: "[a-z0-9']+" read "jüice" as the
#: two words "j" and "ice", and planned to hand over ice
_SPLIT = re.compile(r"[.!?;]+|,|(?:[^\W_]|')+")
_PREPOSITIONS = {"ON", "IN", "AT", "TO", "FROM", "WITH", "FOR", "OF"}
#: Tags after which a new clause (and so a verb) may start.
_CLAUSE_OPENERS = {None, "_SEP", "_THEN", "_POLITE", "WANT_TO", "NO", "YES"}
#: Tags that can start a noun phrase (after "and" in a list).
_NP_START = {"DET_DEF", "DET_INDEF", "NUMBER", "WORD", "PRONOUN", "SALAD", "ONE"}


@dataclass(frozen=True)
class Word:
    """A word as written (``text``) and as read (``read``, after spelling correction)."""

    text: str
    read: str


@dataclass(frozen=True)
class Tagged:
    """One terminal: its type, the words it covers, and a number for NUMBER."""

    type: str
    words: tuple[Word, ...]
    number: int | None = None

    @property
    def value(self) -> str:
        """The words as read, joined by spaces."""
        return " ".join(w.read for w in self.words)


def _fold_accents(text: str) -> str:
    """Latin letters without their accents ("jüice" is read "juice", "café" "cafe"); other
    scripts stay as written (and are then words nobody knows, named as not understood)."""
    out: list[str] = []
    for c in text:
        if unicodedata.combining(c) and out and out[-1].isascii() and out[-1].isalpha():
            continue  # a mark left on a Latin letter by lower-casing ("İ" becomes "i" and a dot)
        base = unicodedata.normalize("NFKD", c)[:1]
        latin = c.isalpha() and base.isascii() and base.isalpha()
        out.append(base if latin or (base.isascii() and base.isdigit()) else c)  # "²" is read 2
    return "".join(out)


def normalise(text: str) -> list[str]:
    """Lower-cased words, with ``.`` for a sentence end and ``,`` for a comma.

    >>> normalise("I'd like some juice, please.")
    ['i', 'would', 'like', 'some', 'juice', ',', 'please', '.']
    """
    lowered = _fold_accents(text.lower().replace("\u2019", "'").replace("\u2018", "'").replace("-", " "))
    out: list[str] = []
    for match in _SPLIT.finditer(lowered):
        piece = match.group(0)
        if piece == ",":
            out.append(",")
        elif piece[0] in ".!?;":
            out.append(".")
        else:
            piece = piece.strip("'")
            if not piece:
                continue
            expanded = CONTRACTIONS.get(piece)
            if expanded is not None:
                out.extend(expanded.split())
            elif piece.endswith("'s"):
                out.append(piece[:-2])
            else:
                out.extend(p for p in piece.split("'") if p)
    return out


def _known(word: str, lexicon: Lexicon) -> bool:
    if (
        word in WORDS
        or word in VERBS
        or word in FILLERS
        or word in NUMBERS
        or word in ORDINALS
        or word.isdecimal()
    ):
        return True
    if lexicon.speller.knows(word):
        return True
    lemma = noun_lemma(word)
    if lemma != word and lexicon.speller.knows(lemma):
        return True
    verb = verb_lemma(word)
    return verb in VERBS or verb in STATES


def _spell(words: list[str], lexicon: Lexicon) -> list[Word]:
    out: list[Word] = []
    for w in words:
        if w in {".", ","} or _known(w, lexicon) or is_english_word(w):
            out.append(Word(w, w))  # a real word the lexicon lacks is unknown, not misspelt
            continue
        fixed = lexicon.speller.correct(w)
        out.append(Word(w, fixed if fixed is not None else w))
    return out


def _phrases(words: list[Word]) -> list[Tagged]:
    out: list[Tagged] = []
    i = 0
    while i < len(words):
        for n in range(min(_MAX_PHRASE, len(words) - i), 1, -1):
            key = tuple(w.read for w in words[i : i + n])
            tag_ = PHRASES.get(key)
            if tag_ is not None:
                out.append(Tagged(tag_, tuple(words[i : i + n]), PHRASE_NUMBERS.get(key)))
                i += n
                break
        else:
            out.append(Tagged("?", (words[i],)))
            i += 1
    return out


def _verb_tag(word: str) -> str | None:
    tag_ = VERBS.get(word)
    if tag_ is None:
        lemma = verb_lemma(word)
        tag_ = VERBS.get(lemma)
    return tag_


def _verb_word(word: str) -> str:
    return word if word in VERBS else verb_lemma(word)


def _classify(items: list[Tagged]) -> list[Tagged]:
    """Give every single word its terminal; phrases keep theirs."""
    out: list[Tagged] = []
    prev: str | None = None  # the last terminal that was kept, commas skipped
    joined = False  # an "and" or a comma stands right before this word
    for index, item in enumerate(items):
        if item.type != "?":
            tag_ = {"POLITE": "_POLITE", "THEN": "_THEN"}.get(item.type, item.type)
            out.append(Tagged(tag_, item.words, item.number))
            prev = "WANT_TO" if tag_ == "TO" and prev == "WANT" else tag_
            joined = tag_ == "AND"
            continue
        word = item.words[0].read
        nxt = items[index + 1].words[0].read if index + 1 < len(items) else None
        nxt_tag = items[index + 1].type if index + 1 < len(items) else None
        at_start = prev in _CLAUSE_OPENERS or (joined and _opens_object(nxt, nxt_tag))
        word_tag = _word_tag(word, nxt, nxt_tag, prev, at_start)
        if word_tag is None:  # filler: dropped
            continue
        if word_tag == "COMMA":
            joined = True
            out.append(Tagged(word_tag, item.words))
            continue
        number = None
        if word_tag == "NUMBER":
            number = int(word) if word.isdecimal() else NUMBERS.get(word)
        out.append(Tagged(word_tag, item.words, number))
        prev = "WANT_TO" if word_tag == "TO" and prev == "WANT" else word_tag
        joined = word_tag == "AND"
    return _mark_clause_joins(out)


def _opens_object(word: str | None, tag_: str | None) -> bool:
    """True when ``word`` can start what a verb governs (a determiner, a pronoun, "me", ...)."""
    if word is None:
        return False
    if tag_ in {"PRONOUN", "NUMBER"}:
        return True
    return WORDS.get(word) in {"DET_DEF", "DET_INDEF", "PRONOUN", "ME", "UP", "DOWN", "TO"} or word in NUMBERS


def _word_tag(
    word: str, nxt: str | None, nxt_tag: str | None, prev: str | None, at_start: bool
) -> str | None:
    if word == ".":
        return "_SEP"
    if word == ",":
        return "COMMA"
    if word in STATES and prev in {"BE", "NOT"}:
        return "STATE"
    if at_start and word in ORDINALS and nxt is not None and _verb_tag(nxt) is not None:
        return None  # "first go to the fridge"
    verb = _verb_tag(word)
    if verb is not None and (at_start or _verb_word(word) not in VERB_POSITION_ONLY):
        return verb
    if verb == "V_CONSUME" and prev == "TO":  # "something to drink"
        return verb
    if word == "one" or word == "ones":
        if prev in {"DET_DEF", "WORD"} and (nxt is None or nxt_tag != "?" or nxt in WORDS):
            return "ONE"
        return "NUMBER"
    if word in NUMBERS or word.isdecimal():
        return "NUMBER"
    if word == "salad":
        return "SALAD"
    if word in FILLERS and word not in WORDS:
        return None
    tag_ = WORDS.get(word)
    if (
        tag_ == "DET_DEF"
        and word in {"that", "this"}
        and (nxt is None or nxt in {".", ","} or nxt_tag != "?" or WORDS.get(nxt, "") in _PREPOSITIONS)
    ):
        return "PRONOUN"  # "take that", "put this on the table"
    if tag_ == "POLITE":
        return "_POLITE"
    if tag_ == "THEN":
        return "_THEN"
    if tag_ is not None:
        return tag_
    return "WORD"


def _mark_clause_joins(items: list[Tagged]) -> list[Tagged]:
    """Read "and" / "," before a verb as a clause join; keep list commas as "and"; drop the rest."""
    out: list[Tagged] = []
    for i, item in enumerate(items):
        if item.type in {"AND", "COMMA"}:
            nxt = items[i + 1] if i + 1 < len(items) else None
            opener = not out or out[-1].type in {"_THEN", "_POLITE", "_SEP", "NO", "YES"}
            if nxt is not None and nxt.type == "_THEN":
                continue  # ", then"
            if nxt is not None and nxt.type.startswith("V_") and not opener:
                if out[-1].type != "_THEN":
                    out.append(Tagged("_THEN", item.words))
                continue
            if item.type == "COMMA" or opener:
                prev = out[-1].type if out else None
                if (
                    prev in {"WORD", "ONE", "NUMBER", "SALAD", "PRONOUN"}
                    and nxt is not None
                    and nxt.type in _NP_START
                ):
                    out.append(Tagged("AND", item.words))
                continue
        out.append(item)
    return _end_answers(out)


def _end_answers(items: list[Tagged]) -> list[Tagged]:
    """ "yes, please bring me the juice": a yes or no before more words is a sentence of its own."""
    out: list[Tagged] = []
    for i, item in enumerate(items):
        out.append(item)
        if item.type in {"YES", "NO"}:
            rest = [t for t in items[i + 1 :] if t.type not in {"_POLITE", "COMMA"}]
            if rest and rest[0].type != "_SEP" and rest[0].type != "INSTEAD":
                out.append(Tagged("_SEP", ()))
    return out


def tag(text: str, lexicon: Lexicon) -> list[Tagged]:
    """The terminals of ``text`` (see the module docstring for the steps)."""
    words = _spell(normalise(text), lexicon)
    return _classify(_phrases(words))


class TaggedLexer(Lexer):
    """A lark lexer over already tagged words: the parse input is a list of :class:`Tagged`."""

    def __init__(self, lexer_conf: object) -> None:
        """Lark calls this with its configuration; nothing of it is needed."""

    def lex(self, data: list[Tagged]) -> Iterator[Token]:  # type: ignore[override]
        """One lark token per tagged item; ``start_pos`` is the item's index in ``data``."""
        for position, item in enumerate(data):
            yield Token(item.type, item.value, start_pos=position)
