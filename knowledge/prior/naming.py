"""Readable, PDDL-safe class names for WordNet synset ids.

Planners, goal files and people refer to classes by name, so ``water_glass.n.02`` must
become ``water_glass``. WordNet lemmas are not unique (``plate.n.02``, ``plate.n.04`` and
``plate.n.14`` share one lemma), so the assignment of names has to be deterministic and
documented:

1. A name is the synset's lemma, lower-cased, with every run of characters outside
   ``[a-z0-9]`` replaced by one underscore (``bottle__of__milk.n.01`` -> ``bottle_of_milk``,
   ``low-fat_milk.n.01`` -> ``low_fat_milk``); a lemma that does not start with a letter
   gets the prefix ``c_``. Result: ``[a-z][a-z0-9_]*`` without doubled or trailing ``_``.
2. Explicit bindings (synset -> name, from ``knowledge/data/prior_taxonomy.yaml``) come
   first: ``plate.n.04`` is the dinner plate and is bound to ``plate``.
3. Reserved names are never given to a synset: PDDL keywords (:data:`PDDL_RESERVED`,
   such as ``object``, the root type) and the capability classes that are not bound to
   a synset (such as ``agent``).
4. Among the remaining synsets that share a name, sorted by (sense number, synset id), the
   first keeps the plain name and every other one gets ``<name>_n<sense>``
   (``plate.n.02`` -> ``plate_n2``); if that is taken too, ``_2``, ``_3``, ... is appended.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping

from knowledge.prior.errors import TaxonomyError

__all__ = [
    "NAME_PATTERN",
    "PACKAGE_WORDS",
    "PDDL_RESERVED",
    "assign_names",
    "lemma",
    "mangle",
    "package_content_words",
    "sense_number",
    "spoken",
]

#: What every class name matches: a PDDL-safe identifier.
NAME_PATTERN = re.compile(r"[a-z][a-z0-9_]*\Z")

#: Words PDDL gives a meaning of its own; no class may be named like one.
PDDL_RESERVED: frozenset[str] = frozenset(
    {
        "object", "either", "number", "define", "domain", "problem", "and", "or", "not", "imply",
        "forall", "exists", "when", "at", "over", "start", "end", "all", "always", "sometime",
        "within", "preference", "increase", "decrease", "assign", "minimize", "maximize",
        "total_time", "is_violated", "requirements", "types", "constants", "predicates",
        "functions", "action", "parameters", "precondition", "effect", "objects", "init", "goal",
    }
)  # fmt: skip

#: Words that name a package rather than what it holds (a *can* of corn, an oil *bottle*).
PACKAGE_WORDS: tuple[str, ...] = (
    "bottle",
    "carton",
    "can",
    "jar",
    "box",
    "bag",
    "jug",
    "packet",
    "tin",
    "pack",
    "shaker",
    "dispenser",
)
_PACKAGE_OF = re.compile(rf"^(?:{'|'.join(PACKAGE_WORDS)})_of_([a-z0-9_]+)$")  # can_of_corn
_CONTENT_PACKAGE = re.compile(rf"^([a-z0-9_]+?)_(?:{'|'.join(PACKAGE_WORDS)})$")  # cooking_oil_bottle

_NON_NAME = re.compile(r"[^a-z0-9]+")
_SYNSET = re.compile(r"(?P<lemma>.+)\.(?P<pos>[a-z])\.(?P<sense>\d+)\Z")


def lemma(synset: str) -> str:
    """The lemma part of a synset id (``"water_glass.n.02"`` -> ``"water_glass"``)."""
    match = _SYNSET.match(synset)
    return match.group("lemma") if match else synset


def sense_number(synset: str) -> int:
    """The sense number of a synset id (``"plate.n.04"`` -> 4); 0 when it has none."""
    match = _SYNSET.match(synset)
    return int(match.group("sense")) if match else 0


def mangle(text: str) -> str:
    """Turn a synset id or any text into a name matching :data:`NAME_PATTERN`.

    A synset id loses its ``.n.NN`` suffix first. Deterministic and idempotent:
    ``mangle(mangle(x)) == mangle(x)``.
    """
    base = _NON_NAME.sub("_", lemma(text).lower()).strip("_")
    if not base:
        return "c_unnamed"
    if not base[0].isalpha():
        base = "c_" + base
    return base


def assign_names(
    synsets: Iterable[str],
    bindings: Mapping[str, str] | None = None,
    reserved: Iterable[str] = (),
) -> dict[str, str]:
    """Map every synset id to a unique class name by the rules in the module docstring.

    Raises:
        TaxonomyError: a binding names a synset twice, gives one name to two synsets,
            or binds a name that is not PDDL-safe.
    """
    bindings = dict(bindings or {})
    result: dict[str, str] = {}
    taken: set[str] = set(reserved) | PDDL_RESERVED
    all_synsets = sorted(set(synsets))
    for synset, name in sorted(bindings.items()):
        if synset not in all_synsets:
            continue
        if not NAME_PATTERN.match(name):
            raise TaxonomyError(
                f"name binding {synset!r} -> {name!r}: a class name must match [a-z][a-z0-9_]*"
            )
        if name in PDDL_RESERVED:
            raise TaxonomyError(f"name binding {synset!r} -> {name!r}: {name!r} is a PDDL keyword")
        if name in result.values():
            raise TaxonomyError(
                f"name binding {synset!r} -> {name!r}: that name is already bound to another synset"
            )
        result[synset] = name
        taken.add(name)
    by_base: dict[str, list[str]] = {}
    for synset in all_synsets:
        if synset not in result:
            by_base.setdefault(mangle(synset), []).append(synset)
    # First pass gives plain names, so that a suffix never steals a later plain name.
    pending: list[tuple[str, str]] = []
    for base in sorted(by_base):
        group = sorted(by_base[base], key=lambda s: (sense_number(s), s))
        if base not in taken:
            result[group[0]] = base
            taken.add(base)
            group = group[1:]
        pending.extend((base, s) for s in group)
    for base, synset in pending:
        name = f"{base}_n{sense_number(synset)}"
        k = 2
        while name in taken:
            name = f"{base}_n{sense_number(synset)}_{k}"
            k += 1
        result[synset] = name
        taken.add(name)
    return result


def spoken(name: str) -> str:
    """An entity name as a person reads it in a sentence: ``green_cup`` -> ``green cup``."""
    return name.replace("_", " ")


def package_content_words(name: str) -> tuple[str, ...]:
    """What a package's name may say it holds, most likely first (``can_of_corn`` -> ``corn``,
    ``cooking_oil_bottle`` -> ``cooking_oil``); empty for a name that names no package."""
    found = (pattern.match(name) for pattern in (_PACKAGE_OF, _CONTENT_PACKAGE))
    return tuple(match.group(1) for match in found if match)
