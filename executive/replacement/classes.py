"""How the manager reads classes out of goal words and instances out of working memory.

Three small facts of the bddl taxonomy matter here:

* a word may name several classes (``corn`` is the grain and the can of corn), so a
  goal word stands for a tuple of candidate classes;
* packaged goods are named after what they hold (``carton__of__orange_juice``,
  ``milk__carton``), so an instance of a package also counts as an instance of its
  content (the juice carton is the juice a person asks for);
* a word with no class of its own may still be the head noun of compound class names
  (``soda`` in ``cream_soda``).
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping
from typing import Protocol

from knowledge.prior.naming import PACKAGE_WORDS
from knowledge.working import ObjectInstance

__all__ = [
    "OntologyView",
    "candidate_classes",
    "class_distance",
    "instance_is",
    "instances_of",
    "package_content",
]

_OF = re.compile(r"^(?:" + "|".join(PACKAGE_WORDS) + r")__of__(?P<content>[a-z0-9_\-]+)\.n\.\d+$")
_SUFFIX = re.compile(r"^(?P<content>[a-z0-9_\-]+)__(?:" + "|".join(PACKAGE_WORDS) + r")\.n\.\d+$")


class OntologyView(Protocol):
    """What replacement needs from the ontology (``knowledge.prior.Ontology`` fits)."""

    def has_class(self, name: str) -> bool: ...

    def class_names(self) -> frozenset[str]: ...

    def parents(self, name: str) -> tuple[str, ...]: ...

    def ancestors(self, name: str) -> tuple[str, ...]: ...

    def descendants(self, name: str) -> tuple[str, ...]: ...

    def leaves_under(self, name: str) -> tuple[str, ...]: ...

    def is_a(self, name: str, ancestor: str) -> bool: ...

    def properties(self, name: str) -> frozenset[str]: ...

    def classes_for_word(self, word: str) -> tuple[str, ...]: ...

    def synset(self, name: str) -> str | None: ...


def package_content(ontology: OntologyView, class_name: str) -> str | None:
    """The class a package class is named after (``can_of_corn`` -> ``corn``), or None."""
    synset = ontology.synset(class_name) if ontology.has_class(class_name) else None
    if not synset:
        return None
    match = _OF.match(synset) or _SUFFIX.match(synset)
    if match is None:
        return None
    word = match.group("content").replace("-", "_")
    if ontology.has_class(word):
        return word
    for name in ontology.classes_for_word(word):
        if name != class_name and package_content_synset_free(ontology, name):
            return name
    return None


def package_content_synset_free(ontology: OntologyView, class_name: str) -> bool:
    """True when ``class_name`` is not itself a package (so it can be a content)."""
    synset = ontology.synset(class_name) or ""
    return not (_OF.match(synset) or _SUFFIX.match(synset))


def candidate_classes(ontology: OntologyView, word: str) -> tuple[str, ...]:
    """Classes a goal word may stand for: the class of that name, then the word's classes.

    When neither exists, the classes whose name ends in the word (its head noun:
    ``cream_soda`` for ``soda``) are returned, most specific first.
    """
    found: list[str] = []
    if ontology.has_class(word):
        found.append(word)
    for name in ontology.classes_for_word(word):
        if name not in found:
            found.append(name)
    if found:
        return tuple(found)
    suffix = "_" + word
    heads = sorted(n for n in ontology.class_names() if n.endswith(suffix) and "_of_" not in n)
    return tuple(heads)


def instance_is(ontology: OntologyView, instance_class: str, wanted: str) -> bool:
    """An instance of ``instance_class`` serves as a ``wanted``: by class or by its content."""
    if ontology.is_a(instance_class, wanted):
        return True
    content = package_content(ontology, instance_class)
    return content is not None and ontology.is_a(content, wanted)


def instances_of(
    ontology: OntologyView,
    objects: Mapping[str, ObjectInstance] | Iterable[ObjectInstance],
    classes: Iterable[str],
    *,
    include_hypotheses: bool = False,
) -> list[ObjectInstance]:
    """Object instances that serve as any of ``classes``, most certain and most recent first."""
    wanted = tuple(classes)
    pool = objects.values() if isinstance(objects, Mapping) else objects
    out = [
        o
        for o in pool
        if (include_hypotheses or o.hypothesis_source is None)
        and any(instance_is(ontology, o.class_name, w) for w in wanted)
    ]
    out.sort(
        key=lambda o: (-o.existence, -(o.last_seen if o.last_seen is not None else float("-inf")), o.name)
    )
    return out


def class_distance(ontology: OntologyView, a: str, b: str) -> int:
    """Edges from ``a`` up to the nearest common ancestor and down to ``b`` (0 when equal)."""
    if a == b:
        return 0
    up_a = (a, *ontology.ancestors(a))
    up_b = (b, *ontology.ancestors(b))
    depth_b = {name: i for i, name in enumerate(up_b)}
    best = len(up_a) + len(up_b)
    for i, name in enumerate(up_a):
        if name in depth_b:
            best = min(best, i + depth_b[name])
    return best
