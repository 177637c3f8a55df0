"""The object-class ontology of the robot memory, kept in owlready2's SQLite quadstore.

The ontology is the source of truth: classes, superclasses and annotations (synset id,
labels, synonyms, bddl abilities) live as OWL triples in ``store_dir/prior.sqlite3``,
readable with any OWL tool after export. Walking owlready2's Python entities one by one
costs seconds for 2,500 classes, so :meth:`Ontology.open` reads the hierarchy and the
annotations once with four SQL queries on the quadstore into plain dictionaries
(:class:`_Index`) and answers every lookup from them. Changes go through owlready2
(:meth:`Ontology.add_class`, :meth:`Ontology.classify`), are saved, and the index is read
again, so the store and the answers never disagree.

Each :class:`Ontology` has its own ``owlready2.World``; the process-wide
``default_world`` is never touched, so two memories (or two tests) do not share state.

Building from bddl's data (:meth:`Ontology.build`) writes a new store next to the old one
and renames it into place, so a killed build leaves either the previous store or none.

One idea: the ontology's store and the index every lookup is answered from.
"""

from __future__ import annotations

import contextlib
import fcntl
import logging
import os
import re
import shutil
import sqlite3
import threading
import time
import types
from collections import deque
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import owlready2

from knowledge.errors import DuplicateInstance, StoreError, StoreNotReady, UnknownClass, UnknownEntity
from knowledge.prior.errors import PriorKnowledgeError
from knowledge.prior.naming import NAME_PATTERN
from knowledge.prior.paths import prior_store_path
from knowledge.prior.taxonomy_import import (
    DEFAULT_TAXONOMY_CONFIG,
    ClassSpec,
    TaxonomySpec,
    load_taxonomy,
    taxonomy_fingerprint,
)

logger = logging.getLogger(__name__)

__all__ = ["BASE_IRI", "CAPABILITY_CLASSES", "Ontology"]

#: Namespace of every class of the prior knowledge.
BASE_IRI = "http://taskexec.org/ontology/prior#"

#: The capability and location classes general code names, so every taxonomy must have
#: them: the types of the planning domain's predicates, ``table`` (a table stands on legs)
#: and ``placesetting`` (what setting the table fills). A taxonomy's data may add more
#: (``knowledge/data/prior_taxonomy.yaml`` adds the dinner's sideboard, counter and
#: fridge interior).
CAPABILITY_CLASSES: tuple[str, ...] = (
    "graspable",
    "container",
    "pourable",
    "receptacle",
    "ingredient",
    "door",
    "location",
    "table",
    "placesetting",
    "furniture",
    "agent",
    "robot",
    "human",
    "hand",
)

# Annotation properties (local names under BASE_IRI).
_SYNSET = "synset_id"
_SYNONYM = "synonym"
_PROPERTY = "bddl_property"
_CAPABILITY = "capability_class"
_FINGERPRINT = "build_fingerprint"
_LABEL_IRI = "http://www.w3.org/2000/01/rdf-schema#label"

_RDF_TYPE = owlready2.rdf_type
_SUBCLASS_OF = owlready2.rdfs_subclassof
_OWL_CLASS = owlready2.owl_class

_PLURALS: tuple[tuple[str, str], ...] = (("ies", "y"), ("ves", "f"), ("es", ""), ("s", ""))


def _word_key(text: str) -> str:
    return re.sub(r"[^a-z0-9]+", "_", text.lower()).strip("_")


@dataclass
class _Index:
    """The hierarchy and annotations, read from the quadstore in one go."""

    parents: dict[str, tuple[str, ...]]
    children: dict[str, tuple[str, ...]]
    synset: dict[str, str]
    labels: dict[str, tuple[str, ...]]
    synonyms: dict[str, tuple[str, ...]]
    properties: dict[str, frozenset[str]]
    capabilities: frozenset[str]
    fingerprint: str | None
    names: frozenset[str] = field(init=False)
    by_synset: dict[str, str] = field(init=False)
    by_word: dict[str, tuple[str, ...]] = field(init=False)
    ancestor_cache: dict[str, tuple[str, ...]] = field(default_factory=dict)
    descendant_cache: dict[str, tuple[str, ...]] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.names = frozenset(self.parents)
        self.by_synset = {s: n for n, s in self.synset.items()}
        words: dict[str, list[str]] = {}
        for name in sorted(self.names):
            keys = {name, *(_word_key(x) for x in self.labels.get(name, ()))}
            keys |= {_word_key(x) for x in self.synonyms.get(name, ())}
            for key in keys:
                if key:
                    words.setdefault(key, []).append(name)
        self.by_word = {k: tuple(v) for k, v in words.items()}


def _read_index(db: sqlite3.Connection) -> _Index:
    """Read classes, superclasses and annotations of BASE_IRI with plain SQL.

    Relies on owlready2's quadstore layout (tables ``resources``, ``objs``, ``datas``);
    ``tests/knowledge/prior/test_ontology.py`` checks the result against owlready2's own
    view, so a change of layout fails there.
    """
    iri_of: dict[int, str] = {}
    base_len = len(BASE_IRI)
    for storid, iri in db.execute(
        "SELECT storid, iri FROM resources WHERE substr(iri, 1, ?) = ?", (base_len, BASE_IRI)
    ):
        iri_of[storid] = iri[base_len:]
    label_row = db.execute("SELECT storid FROM resources WHERE iri = ?", (_LABEL_IRI,)).fetchone()
    label_id = label_row[0] if label_row else None
    prop_id = {
        name: sid
        for sid, name in iri_of.items()
        if name in {_SYNSET, _SYNONYM, _PROPERTY, _CAPABILITY, _FINGERPRINT}
    }
    classes: set[int] = {
        s
        for (s,) in db.execute("SELECT s FROM objs WHERE p = ? AND o = ?", (_RDF_TYPE, _OWL_CLASS))
        if s in iri_of
    }
    parents: dict[str, set[str]] = {iri_of[s]: set() for s in classes}
    for s, o in db.execute("SELECT s, o FROM objs WHERE p = ?", (_SUBCLASS_OF,)):
        if s in classes and o in classes and s != o:
            parents[iri_of[s]].add(iri_of[o])
    wanted: dict[int | None, str] = {label_id: "label", **{sid: name for name, sid in prop_id.items()}}
    labels: dict[str, list[str]] = {}
    synonyms: dict[str, list[str]] = {}
    props: dict[str, set[str]] = {}
    synsets: dict[str, str] = {}
    caps: set[str] = set()
    fingerprint: str | None = None
    ids = [sid for sid in wanted if sid is not None]
    if ids:
        marks = ",".join("?" * len(ids))
        rows = db.execute(f"SELECT s, p, o FROM datas WHERE p IN ({marks}) ORDER BY rowid", ids)
        for s, p, o in rows:
            kind = wanted[p]
            if kind == _FINGERPRINT:
                fingerprint = str(o)
                continue
            if s not in classes:
                continue
            name = iri_of[s]
            if kind == "label":
                labels.setdefault(name, []).append(str(o))
            elif kind == _SYNONYM:
                synonyms.setdefault(name, []).append(str(o))
            elif kind == _PROPERTY:
                props.setdefault(name, set()).add(str(o))
            elif kind == _SYNSET:
                synsets[name] = str(o)
            elif kind == _CAPABILITY and o:
                caps.add(name)
    children: dict[str, list[str]] = {n: [] for n in parents}
    for child, ps in parents.items():
        for p in ps:
            children[p].append(child)
    return _Index(
        parents={n: tuple(sorted(ps)) for n, ps in parents.items()},
        children={n: tuple(sorted(cs)) for n, cs in children.items()},
        synset=synsets,
        labels={n: tuple(v) for n, v in labels.items()},
        synonyms={n: tuple(sorted(v)) for n, v in synonyms.items()},
        properties={n: frozenset(v) for n, v in props.items()},
        capabilities=frozenset(caps),
        fingerprint=fingerprint,
    )


class Ontology:
    """Object classes with several parents each, their names, labels, synonyms and abilities.

    Create with :meth:`open` (load, building first if the store is absent or was built
    from other inputs) or :meth:`build`; close with :meth:`close` or a ``with`` block.
    Lookups of an unknown class raise :class:`knowledge.errors.UnknownClass` with close
    matches.
    """

    def __init__(self, world: owlready2.World, store_path: Path, *, may_write: bool = True) -> None:
        """Wrap an opened world; use :meth:`open` or :meth:`build` instead.

        ``world`` is opened read-only (owlready2 rewrites SQLite's statistics in the file on
        every read-write open): the first write (:meth:`add_class`, :meth:`classify`, or
        :attr:`world` and :attr:`owl` for OWL tools) reopens it for writing, unless
        ``may_write`` is False (:meth:`open` with ``read_only``).
        """
        self._world = world
        self._store_path = store_path
        self._may_write = may_write
        self._writing = not bool(getattr(world.graph, "read_only", False))
        self._onto = world.get_ontology(BASE_IRI)
        self._lock = threading.RLock()
        self._java_warned = False
        self._closed = False
        self._index = _read_index(world.graph.db)

    # -- construction ---------------------------------------------------------------

    @classmethod
    def open(
        cls, store_dir: Path | str, config_path: Path = DEFAULT_TAXONOMY_CONFIG, *, read_only: bool = False
    ) -> Ontology:
        """Load ``store_dir/prior.sqlite3``; build it from bddl first if absent or stale.

        With ``read_only`` the store must exist and be current: it is opened with SQLite's
        ``mode=ro`` and nothing is built or written (owlready2 otherwise refreshes SQLite's
        statistics in the file on every open).

        A store is stale when its recorded fingerprint (builder version, bddl version,
        taxonomy configuration) differs from the current one; it is then rebuilt and
        classes added with :meth:`add_class` are lost (logged).

        Raises:
            StoreError: the file exists but is not a readable owlready2 quadstore.
        """
        path = prior_store_path(store_dir)
        expected = taxonomy_fingerprint(config_path)
        if read_only:
            if not path.is_file():
                raise StoreNotReady(
                    f"{path}: no prior knowledge there yet (a read-only open does not build it)"
                )
            onto = cls._open_file(path, may_write=False)
            if onto._index.fingerprint != expected:
                onto.close()
                raise StoreNotReady(
                    f"{path}: the prior knowledge was built from other inputs; a command that writes "
                    "memory (plan, run) rebuilds it"
                )
            return onto
        if path.exists():
            onto = cls._open_file(path)
            if onto._index.fingerprint == expected:
                return onto
            onto.close()
        # Building: one process at a time, and each looks again once it holds the lock (a
        # process that waited finds the store the other built), so that no process opens a
        # store another one is still replacing.
        with _build_lock(path):
            if not path.exists():
                logger.info("no prior knowledge at %s: building it from bddl's data", path)
                return cls.build(store_dir, config_path)
            onto = cls._open_file(path)
            if onto._index.fingerprint == expected:
                return onto
            logger.warning(
                "prior knowledge at %s was built from other inputs (%s, now %s): rebuilding it",
                path,
                onto._index.fingerprint,
                expected,
            )
            onto.close()
            return cls.build(store_dir, config_path)

    @classmethod
    def build(cls, store_dir: Path | str, config_path: Path = DEFAULT_TAXONOMY_CONFIG) -> Ontology:
        """(Re)build ``store_dir/prior.sqlite3`` from bddl's data and open it.

        The new store is written to a temporary file and renamed over the old one.
        """
        start = time.perf_counter()
        spec = load_taxonomy(config_path)
        path = prior_store_path(store_dir)
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(f".{path.name}.{os.getpid()}.{threading.get_ident()}.tmp")
        tmp.unlink(missing_ok=True)
        try:
            world = owlready2.World(filename=str(tmp), exclusive=False)
            try:
                _write_spec(world, spec)
                world.save()
            finally:
                world.close()
            os.replace(tmp, path)
        finally:
            tmp.unlink(missing_ok=True)
        onto = cls._open_file(path)
        logger.info(
            "built prior knowledge: %d classes in %.1f s at %s",
            len(spec.classes),
            time.perf_counter() - start,
            path,
        )
        return onto

    @classmethod
    def _open_file(cls, path: Path, *, may_write: bool = True) -> Ontology:
        """Open the store read-only (SQLite's ``mode=ro``): reading changes nothing in the
        file; a write reopens it (:meth:`_writable`) where ``may_write``."""
        try:
            world = owlready2.World(filename=str(path), exclusive=False, read_only=True)
            # owlready2 fills a temporary table on open, which leaves a transaction open and
            # with it a read lock on the file: end it, or no other process could write
            world.graph.db.commit()
        except (sqlite3.DatabaseError, ValueError) as exc:
            raise _store_error(path, exc) from exc
        try:
            return cls(world, path, may_write=may_write)
        except sqlite3.DatabaseError as exc:
            world.close()
            raise _store_error(path, exc) from exc

    def close(self) -> None:
        """Close the quadstore (idempotent); lookups keep working on the index read at open."""
        with self._lock:
            if not self._closed:
                self._closed = True
                self._world.close()

    def __enter__(self) -> Ontology:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # -- the store ------------------------------------------------------------------

    @property
    def store_path(self) -> Path:
        """The quadstore file."""
        return self._store_path

    @property
    def world(self) -> owlready2.World:
        """The private owlready2 world (for OWL tools; write through :meth:`add_class`),
        open for writing."""
        self._writable()
        return self._world

    @property
    def owl(self) -> owlready2.Ontology:
        """The owlready2 ontology holding the classes (namespace :data:`BASE_IRI`), open
        for writing."""
        self._writable()
        return self._onto

    def _writable(self) -> None:
        """Reopen the store for writing (once), where this ontology may write."""
        with self._lock:
            if self._writing:
                return
            if not self._may_write:
                raise StoreError(f"{self._store_path}: opened read-only; this command does not write memory")
            self._world.close()
            try:
                world = owlready2.World(filename=str(self._store_path), exclusive=False)
                world.graph.db.commit()  # owlready2's statistics refresh: release the write lock
            except (sqlite3.DatabaseError, ValueError) as exc:
                raise _store_error(self._store_path, exc) from exc
            self._world, self._onto, self._writing = world, world.get_ontology(BASE_IRI), True

    @property
    def fingerprint(self) -> str | None:
        """Fingerprint of the inputs the store was built from."""
        return self._index.fingerprint

    def reload(self) -> None:
        """Read the hierarchy and annotations from the quadstore again."""
        with self._lock:
            self._index = _read_index(self._world.graph.db)

    # -- lookups --------------------------------------------------------------------

    def has_class(self, name: str) -> bool:
        """Whether ``name`` is a class of the ontology."""
        return name in self._index.names

    def class_names(self) -> frozenset[str]:
        """Every class name."""
        return self._index.names

    def capability_classes(self) -> frozenset[str]:
        """The capability and location classes of the taxonomy's data (at least
        :data:`CAPABILITY_CLASSES`)."""
        return self._index.capabilities

    def check_class(self, name: str) -> str:
        """Return ``name`` if it is a class, else raise :class:`UnknownClass` with close matches."""
        if name in self._index.names:
            return name
        raise UnknownClass(name, self._index.names)

    def parents(self, name: str) -> tuple[str, ...]:
        """Direct superclasses (several allowed), sorted by name."""
        return self._index.parents[self.check_class(name)]

    def children(self, name: str) -> tuple[str, ...]:
        """Direct subclasses, sorted by name."""
        return self._index.children[self.check_class(name)]

    def ancestors(self, name: str) -> tuple[str, ...]:
        """All superclasses, nearest first (breadth first), without duplicates or ``name``."""
        index = self._index
        cached = index.ancestor_cache.get(name)
        if cached is None:
            cached = _bfs(self.check_class(name), index.parents)
            index.ancestor_cache[name] = cached
        return cached

    def descendants(self, name: str) -> tuple[str, ...]:
        """All subclasses, nearest first, without duplicates or ``name``."""
        index = self._index
        cached = index.descendant_cache.get(name)
        if cached is None:
            cached = _bfs(self.check_class(name), index.children)
            index.descendant_cache[name] = cached
        return cached

    def leaves_under(self, name: str) -> tuple[str, ...]:
        """Classes without subclasses at or below ``name`` (``(name,)`` if it is a leaf), sorted."""
        children = self._index.children
        if not children[self.check_class(name)]:
            return (name,)
        return tuple(sorted(d for d in self.descendants(name) if not children[d]))

    def is_a(self, name: str, ancestor: str) -> bool:
        """Whether ``name`` is ``ancestor`` or one of its subclasses (reflexive)."""
        self.check_class(ancestor)
        return name == self.check_class(ancestor) or ancestor in self.ancestors(name)

    def synset(self, name: str) -> str | None:
        """The WordNet synset id the class was made from (``"water_glass.n.02"``), if any."""
        return self._index.synset.get(self.check_class(name))

    def name_for_synset(self, synset: str) -> str:
        """The class name of a synset id; raises :class:`UnknownEntity` (segment "synset")."""
        try:
            return self._index.by_synset[synset]
        except KeyError:
            raise UnknownEntity(synset, "synset", self._index.by_synset) from None

    def labels(self, name: str) -> tuple[str, ...]:
        """Readable labels (``"water glass"``)."""
        return self._index.labels.get(self.check_class(name), ())

    def synonyms(self, name: str) -> tuple[str, ...]:
        """Other words for the class (WordNet lemma, BEHAVIOR categories, hand-added words)."""
        return self._index.synonyms.get(self.check_class(name), ())

    def properties(self, name: str) -> frozenset[str]:
        """bddl abilities of the class itself: ``"fillable"``, ``"openable"``, ``"liquid"``, ..."""
        return self._index.properties.get(self.check_class(name), frozenset())

    def classes_for_word(self, word: str) -> tuple[str, ...]:
        """Classes whose name, label or synonym is ``word`` (sorted).

        Spaces and hyphens count as underscores and case is ignored. Without WordNet's
        lemmatizer, a word with no match is tried again without a plural ending
        (``cups`` -> ``cup``, ``berries`` -> ``berry``).
        """
        key = _word_key(word)
        found = self._index.by_word.get(key)
        if found:
            return found
        for suffix, replacement in _PLURALS:
            if key.endswith(suffix) and len(key) > len(suffix) + 1:
                found = self._index.by_word.get(key[: -len(suffix)] + replacement)
                if found:
                    return found
        return ()

    # -- changes --------------------------------------------------------------------

    def add_class(
        self,
        name: str,
        parents: Iterable[str],
        *,
        labels: Iterable[str] = (),
        synonyms: Iterable[str] = (),
        synset: str | None = None,
        properties: Iterable[str] = (),
    ) -> None:
        """Add a class through owlready2 and save it in the store.

        Raises:
            PriorKnowledgeError: ``name`` is not PDDL-safe or no parent is given.
            DuplicateInstance: a class ``name`` exists already.
            UnknownClass: a parent is not a class.
        """
        parents = tuple(parents)
        if not isinstance(name, str) or not NAME_PATTERN.match(name):
            raise PriorKnowledgeError(f"class name {name!r} must match [a-z][a-z0-9_]*")
        if name in self._index.names:
            raise DuplicateInstance(name, "ontology class")
        if not parents:
            raise PriorKnowledgeError(f"class {name!r} needs at least one parent class")
        for p in parents:
            self.check_class(p)
        spec = ClassSpec(
            name=name,
            synset=synset,
            parents=parents,
            labels=tuple(labels) or (name.replace("_", " "),),
            synonyms=tuple(synonyms),
            properties=frozenset(properties),
        )
        with self._lock:
            self._writable()
            props = _annotation_properties(self._onto)
            with self._onto:
                bases = tuple(self._onto[p] for p in parents)
                cls = types.new_class(name, bases)
                _annotate(cls, spec, props)
            self._world.save()
            self.reload()

    def classify(self, java: str | os.PathLike[str] | None = None) -> bool:
        """Run OWL classification (HermiT) and adopt the inferred hierarchy.

        Needs Java (``java``, default ``owlready2.JAVA_EXE``). Without it, logs a warning
        once per ontology and keeps the asserted hierarchy.

        Returns:
            True when the reasoner ran, False when Java is missing.

        Raises:
            PriorKnowledgeError: the reasoner found the ontology inconsistent or failed.
        """
        exe = str(java) if java is not None else str(owlready2.JAVA_EXE)
        if shutil.which(exe) is None:
            if not self._java_warned:
                logger.warning(
                    "Java not found at %r: OWL classification skipped, using the asserted hierarchy", exe
                )
                self._java_warned = True
            return False
        start = time.perf_counter()
        with self._lock:
            self._writable()
            previous = owlready2.JAVA_EXE
            owlready2.JAVA_EXE = exe
            try:
                with self._onto:
                    owlready2.sync_reasoner_hermit(self._world, infer_property_values=False, debug=0)
            except owlready2.OwlReadyInconsistentOntologyError as exc:
                raise PriorKnowledgeError(f"{self._store_path}: the ontology is inconsistent: {exc}") from exc
            except (OSError, owlready2.OwlReadyError) as exc:
                raise PriorKnowledgeError(f"OWL classification with {exe!r} failed: {exc}") from exc
            finally:
                owlready2.JAVA_EXE = previous
            self._world.save()
            self.reload()
        logger.info("OWL classification took %.1f s", time.perf_counter() - start)
        return True


def _bfs(start: str, edges: dict[str, tuple[str, ...]]) -> tuple[str, ...]:
    seen = {start}
    out: list[str] = []
    queue = deque(edges[start])
    while queue:
        n = queue.popleft()
        if n in seen:
            continue
        seen.add(n)
        out.append(n)
        queue.extend(edges[n])
    return tuple(out)


def _annotation_properties(onto: owlready2.Ontology) -> dict[str, Any]:
    """The annotation properties of the prior ontology, created on first use."""
    props: dict[str, Any] = {}
    with onto:
        for local in (_SYNSET, _SYNONYM, _PROPERTY, _CAPABILITY, _FINGERPRINT):
            existing = onto[local]
            props[local] = (
                existing if existing is not None else types.new_class(local, (owlready2.AnnotationProperty,))
            )
    return props


def _annotate(cls: Any, spec: ClassSpec, props: dict[str, Any]) -> None:
    cls.label = [owlready2.locstr(label, "en") for label in spec.labels]
    if spec.synset:
        setattr(cls, _SYNSET, [spec.synset])
    if spec.synonyms:
        setattr(cls, _SYNONYM, list(spec.synonyms))
    if spec.properties:
        setattr(cls, _PROPERTY, sorted(spec.properties))
    if spec.capability:
        setattr(cls, _CAPABILITY, [True])


def _write_spec(world: owlready2.World, spec: TaxonomySpec) -> None:
    """Write every class of ``spec`` (parents before children) into ``world``."""
    onto = world.get_ontology(BASE_IRI)
    props = _annotation_properties(onto)
    made: dict[str, Any] = {}
    with onto:
        for c in spec.classes:
            bases = tuple(made[p] for p in c.parents) or (owlready2.Thing,)
            cls = types.new_class(c.name, bases)
            _annotate(cls, c, props)
            made[c.name] = cls
        setattr(onto.metadata, _FINGERPRINT, [spec.fingerprint])
    missing = [c for c in CAPABILITY_CLASSES if c not in made]
    if missing:
        raise PriorKnowledgeError(f"the taxonomy lacks the capability classes {missing}")


@contextlib.contextmanager
def _build_lock(path: Path) -> Iterator[None]:
    """Hold an exclusive lock on ``path``'s lock file (beside it) while the store is built."""
    path.parent.mkdir(parents=True, exist_ok=True)
    lock = path.with_name(f".{path.name}.lock")
    try:
        handle = lock.open("a")
    except OSError as exc:
        raise StoreError(
            f"{path.parent}: cannot build the prior knowledge there: {exc.strerror or exc}"
        ) from None
    with handle:
        fcntl.flock(handle, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(handle, fcntl.LOCK_UN)


def _store_error(path: Path, exc: Exception) -> StoreError:
    """Why the store at ``path`` did not open, with advice that loses nothing.

    A read-only folder and a store another process is writing both failed with "not a
    readable ontology store ... delete it to rebuild": advice that destroys data when the
    store was sound.
    """
    text = str(exc).lower()
    if "readonly" in text or "read-only" in text or "permission" in text:
        return StoreError(
            f"{path}: cannot be written ({exc}); check the permissions of the file and its folder"
        )
    if "locked" in text or "busy" in text:
        return StoreError(f"{path}: is in use by another process ({exc}); try again when it is done")
    return StoreError(
        f"{path}: not a readable ontology store ({exc}); move it aside (it is rebuilt from the "
        "shipped taxonomy on the next start)"
    )
