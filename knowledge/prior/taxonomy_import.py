"""Read the object-class taxonomy out of bddl's generated data, ready to be written as OWL.

BEHAVIOR-1K's ``bddl`` package ships a WordNet-based hierarchy of about 3,500 synsets
with per-synset abilities (fillable, openable, liquid, sliceable, ...) and object
categories. This module selects the subtrees a kitchen robot needs, merges the tree in
``output_hierarchy_properties.json`` with the extra WordNet hypernyms listed in
``synsets.csv`` (so a class may have several parents), names every synset with
:func:`knowledge.prior.naming.assign_names`, adds the capability and location classes of
``knowledge/data/prior_taxonomy.yaml`` and hooks them up by that file's rules.

The result is a plain :class:`TaxonomySpec`; :mod:`knowledge.prior.ontology` writes it
into the owlready2 quadstore. Keeping the two apart lets tests check the selection and
naming without building a store.
"""

from __future__ import annotations

import csv
import hashlib
import importlib.metadata
import json
import logging
import re
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import yaml

from knowledge.prior.errors import TaxonomyError
from knowledge.prior.naming import NAME_PATTERN, assign_names, lemma
from knowledge.prior.yaml_loading import describe_yaml_error, safe_load_unique

if TYPE_CHECKING:
    import networkx as nx

logger = logging.getLogger(__name__)

__all__ = [
    "BUILDER_VERSION",
    "DEFAULT_TAXONOMY_CONFIG",
    "ClassSpec",
    "TaxonomySpec",
    "bddl_data_dir",
    "load_taxonomy",
    "taxonomy_fingerprint",
]

#: Bumped whenever the builder's output changes for the same inputs (stores are rebuilt).
BUILDER_VERSION = "1"

DEFAULT_TAXONOMY_CONFIG = Path(__file__).resolve().parent.parent / "data" / "prior_taxonomy.yaml"

_RULE_KEYS = {
    "capability_to_add",
    "under",
    "not_under",
    "any",
    "all",
    "none",
    "pattern",
    "not_pattern",
    "capability",
}


@dataclass(frozen=True)
class ClassSpec:
    """One class to write: its name, where it came from and its direct superclasses."""

    name: str
    synset: str | None
    parents: tuple[str, ...]
    labels: tuple[str, ...]
    synonyms: tuple[str, ...]
    properties: frozenset[str]
    capability: bool = False


@dataclass(frozen=True)
class TaxonomySpec:
    """All classes (parents before children) and a fingerprint of the inputs."""

    classes: tuple[ClassSpec, ...]
    fingerprint: str

    def by_name(self) -> dict[str, ClassSpec]:
        """Classes indexed by name."""
        return {c.name: c for c in self.classes}


def bddl_data_dir() -> Path:
    """The ``generated_data`` folder of the installed bddl package."""
    import bddl

    return Path(bddl.__file__).resolve().parent / "generated_data"


def taxonomy_fingerprint(config_path: Path = DEFAULT_TAXONOMY_CONFIG) -> str:
    """A short hash of what the taxonomy is built from (builder, bddl version, config file).

    Cheap enough to compute on every open, so a store built from older inputs is noticed.
    """
    try:
        bddl_version = importlib.metadata.version("bddl")
    except importlib.metadata.PackageNotFoundError:  # pragma: no cover - bddl is a dependency
        bddl_version = "unknown"
    digest = hashlib.sha256()
    digest.update(f"{BUILDER_VERSION}|{bddl_version}|".encode())
    digest.update(Path(config_path).read_bytes())
    return digest.hexdigest()[:16]


def _load_config(path: Path) -> dict[str, Any]:
    try:
        data = safe_load_unique(path.read_text(encoding="utf-8"))
    except OSError as exc:
        raise TaxonomyError(f"{path}: cannot read the taxonomy configuration: {exc}") from exc
    except yaml.YAMLError as exc:
        raise TaxonomyError(f"{path}: not valid YAML: {describe_yaml_error(exc)}") from exc
    if not isinstance(data, dict):
        raise TaxonomyError(f"{path}: the taxonomy configuration must be a mapping")
    return data


def _read_hierarchy(data_dir: Path) -> tuple[dict[str, dict[str, Any]], set[tuple[str, str]]]:
    """Nodes (first occurrence) and (child, parent) edges of the bddl hierarchy tree."""
    path = data_dir / "output_hierarchy_properties.json"
    try:
        root = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        raise TaxonomyError(f"{path}: cannot read bddl's hierarchy: {exc}") from exc
    nodes: dict[str, dict[str, Any]] = {}
    edges: set[tuple[str, str]] = set()
    stack: list[tuple[dict[str, Any], str | None]] = [(root, None)]
    while stack:
        node, parent = stack.pop()
        name = node["name"]
        if name not in nodes:
            nodes[name] = node
        else:  # a synset under several parents: merge what each occurrence lists
            nodes[name].setdefault("categories", [])
            for cat in node.get("categories", []) or []:
                if cat not in nodes[name]["categories"]:
                    nodes[name]["categories"].append(cat)
        if parent is not None:
            edges.add((name, parent))
        stack.extend((child, name) for child in node.get("children", []) or [])
    return nodes, edges


def _read_csv_hypernyms(data_dir: Path, known: Mapping[str, object]) -> set[tuple[str, str]]:
    """(child, parent) pairs from synsets.csv where both ends are in the hierarchy."""
    path = data_dir / "synsets.csv"
    edges: set[tuple[str, str]] = set()
    try:
        with path.open(encoding="utf-8", newline="") as fh:
            for row in csv.DictReader(fh):
                child = row.get("synset", "")
                for parent in (row.get("hypernyms") or "").split(","):
                    parent = parent.strip()
                    if child in known and parent in known and parent != child:
                        edges.add((child, parent))
    except OSError as exc:
        raise TaxonomyError(f"{path}: cannot read bddl's synsets: {exc}") from exc
    return edges


def _label(synset: str) -> str:
    return re.sub(r"_+", " ", lemma(synset)).strip()


def _str_list(value: object, where: str) -> list[str]:
    if value is None:
        return []
    if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
        raise TaxonomyError(f"{where}: expected a list of strings, got {value!r}")
    return list(value)


def load_taxonomy(config_path: Path = DEFAULT_TAXONOMY_CONFIG, data_dir: Path | None = None) -> TaxonomySpec:
    """Select, name and hook up the taxonomy described by ``config_path``.

    Raises:
        TaxonomyError: the configuration or bddl's files are unreadable or inconsistent
            (unknown synset, unknown parent name, a cycle).
    """
    import networkx as nx  # here: the graph work runs only when the store is built

    config_path = Path(config_path)
    data_dir = data_dir or bddl_data_dir()
    config = _load_config(config_path)
    src = str(config_path)
    nodes, tree_edges = _read_hierarchy(data_dir)
    graph: nx.DiGraph = nx.DiGraph()  # edge child -> parent
    graph.add_nodes_from(nodes)
    graph.add_edges_from(tree_edges)
    if not nx.is_directed_acyclic_graph(graph):
        raise TaxonomyError(f"{data_dir}: bddl's hierarchy contains a cycle")
    for child, parent in sorted(_read_csv_hypernyms(data_dir, nodes)):
        if not graph.has_edge(child, parent) and not nx.has_path(graph, parent, child):
            graph.add_edge(child, parent)

    # Selection: whole subtrees of the roots, the extras, and every ancestor.
    roots = _str_list(config.get("import_roots"), f"{src}: import_roots")
    extras = _str_list(config.get("import_extra"), f"{src}: import_extra")
    selected: set[str] = set()
    for synset in roots + extras:
        if synset not in graph:
            raise TaxonomyError(f"{src}: synset {synset!r} is not in bddl's hierarchy")
        selected.add(synset)
        if synset in roots:
            selected |= nx.ancestors(graph, synset)  # edges point child -> parent: the subtree
    for synset in list(selected):
        selected |= nx.descendants(graph, synset)  # ... and here every superclass
    sub: nx.DiGraph = graph.subgraph(selected).copy()

    # Names.
    capabilities = config.get("capabilities") or {}
    if not isinstance(capabilities, dict):
        raise TaxonomyError(f"{src}: capabilities must be a mapping")
    bindings = {str(k): str(v) for k, v in (config.get("names") or {}).items()}
    reserved: list[str] = []
    for cap, spec in capabilities.items():
        spec = spec or {}
        if not isinstance(cap, str) or not NAME_PATTERN.match(cap):
            raise TaxonomyError(f"{src}: capabilities.{cap}: not a PDDL-safe class name")
        if not isinstance(spec, dict):
            raise TaxonomyError(f"{src}: capabilities.{cap}: expected a mapping, got {spec!r}")
        bound = spec.get("synset")
        if bound:
            if bound not in sub:
                raise TaxonomyError(f"{src}: capabilities.{cap}.synset: {bound!r} is not imported")
            other = [s for s, n in bindings.items() if n == cap and s != bound]
            if other:
                raise TaxonomyError(f"{src}: capabilities.{cap}: name also bound to {other[0]!r} in names")
            bindings[str(bound)] = cap
        else:
            reserved.append(cap)
    clash = sorted(set(bindings.values()) & set(reserved))
    if clash:
        raise TaxonomyError(f"{src}: names binds {clash[0]!r}, which is a new capability class")
    names = assign_names(sub.nodes, bindings, reserved)
    synset_of = {n: s for s, n in names.items()}

    parents: dict[str, set[str]] = {names[s]: {names[p] for p in sub.successors(s)} for s in sub.nodes}
    props: dict[str, frozenset[str]] = {
        names[s]: frozenset((nodes[s].get("abilities") or {}).keys()) for s in sub.nodes
    }
    labels: dict[str, list[str]] = {names[s]: [_label(s)] for s in sub.nodes}
    synonyms: dict[str, list[str]] = {names[s]: [] for s in sub.nodes}
    for s in sub.nodes:
        raw = re.sub(r"_+", "_", lemma(s).lower())
        words = [raw, *(nodes[s].get("categories") or [])]
        synonyms[names[s]].extend(w for w in words if w)
    capability_names = frozenset(capabilities)

    def resolve(name: str, where: str) -> str:
        if name in parents or name in reserved:
            return name
        raise TaxonomyError(f"{where}: unknown class {name!r}")

    for cap in reserved:
        spec = capabilities[cap] or {}
        parents[cap] = set()
        props[cap] = frozenset()
        labels[cap] = [str(spec.get("label") or cap.replace("_", " "))]
        synonyms[cap] = []
    for cap, spec in capabilities.items():
        spec = spec or {}
        for p in _str_list(spec.get("parents"), f"{src}: capabilities.{cap}.parents"):
            parents[cap].add(resolve(p, f"{src}: capabilities.{cap}.parents"))
        synonyms[cap].extend(_str_list(spec.get("synonyms"), f"{src}: capabilities.{cap}.synonyms"))
        if spec.get("label") and spec.get("synset"):
            labels[cap].append(str(spec["label"]))
    for synset, extra in (config.get("extra_parents") or {}).items():
        where = f"{src}: extra_parents.{synset}"
        if synset not in names:
            raise TaxonomyError(f"{where}: synset is not imported")
        for p in _str_list(extra, where):
            parents[names[synset]].add(resolve(p, where))
    for synset, words in (config.get("synonyms") or {}).items():
        where = f"{src}: synonyms.{synset}"
        if synset not in names:
            raise TaxonomyError(f"{where}: synset is not imported")
        synonyms[names[synset]].extend(_str_list(words, where))

    for i, rule in enumerate(config.get("rules") or []):
        _apply_rule(rule, f"{src}: rules[{i}]", parents, props, synset_of, names, capability_names)

    final: nx.DiGraph = nx.DiGraph()
    final.add_nodes_from(parents)
    final.add_edges_from((c, p) for c, ps in parents.items() for p in ps)
    if not nx.is_directed_acyclic_graph(final):
        cycle = nx.find_cycle(final)
        raise TaxonomyError(f"{src}: the rules make a cycle through {cycle[0][0]!r}")
    # Keep only direct superclasses: a parent implied by another parent is dropped.
    reduced = nx.transitive_reduction(final)
    parents = {c: set(reduced.successors(c)) for c in parents}
    order = list(nx.lexicographical_topological_sort(final.reverse(copy=False)))
    specs = []
    for name in order:
        seen = {name}
        syn = tuple(sorted(set(synonyms[name]) - seen))
        specs.append(
            ClassSpec(
                name=name,
                synset=synset_of.get(name),
                parents=tuple(sorted(parents[name])),
                labels=tuple(dict.fromkeys(labels[name])),
                synonyms=syn,
                properties=props[name],
                capability=name in capability_names,
            )
        )
    logger.info("taxonomy: %d classes selected from %d bddl synsets", len(specs), len(nodes))
    return TaxonomySpec(tuple(specs), taxonomy_fingerprint(config_path))


def _apply_rule(
    rule: object,
    where: str,
    parents: dict[str, set[str]],
    props: Mapping[str, frozenset[str]],
    synset_of: Mapping[str, str],
    names: Mapping[str, str],
    capability_names: frozenset[str],
) -> None:
    """Add ``rule['capability_to_add']`` as a parent of every class the rule matches."""
    import networkx as nx  # here: the graph work runs only when the store is built

    if not isinstance(rule, dict):
        raise TaxonomyError(f"{where}: a rule must be a mapping")
    unknown = set(rule) - _RULE_KEYS
    if unknown:
        raise TaxonomyError(f"{where}: unknown key {sorted(unknown)[0]!r}; valid keys: {sorted(_RULE_KEYS)}")
    cap = str(rule.get("capability_to_add"))
    if cap not in capability_names:
        raise TaxonomyError(
            f"{where}.capability_to_add: {cap!r} is not a capability; known: {sorted(capability_names)}"
        )
    under = set()
    for s in _str_list(rule.get("under"), f"{where}.under"):
        if s not in names:
            raise TaxonomyError(f"{where}.under: synset {s!r} is not imported")
        under.add(names[s])
    not_under = set()
    for s in _str_list(rule.get("not_under"), f"{where}.not_under"):
        if s not in names:
            raise TaxonomyError(f"{where}.not_under: synset {s!r} is not imported")
        not_under.add(names[s])
    any_of = set(_str_list(rule.get("any"), f"{where}.any"))
    all_of = set(_str_list(rule.get("all"), f"{where}.all"))
    none_of = set(_str_list(rule.get("none"), f"{where}.none"))
    try:
        patterns = [re.compile(p) for p in _str_list(rule.get("pattern"), f"{where}.pattern")]
    except re.error as exc:
        raise TaxonomyError(f"{where}.pattern: not a regular expression: {exc}") from exc
    try:
        anti = [re.compile(p) for p in _str_list(rule.get("not_pattern"), f"{where}.not_pattern")]
    except re.error as exc:
        raise TaxonomyError(f"{where}.not_pattern: not a regular expression: {exc}") from exc
    required_caps = _str_list(rule.get("capability"), f"{where}.capability")
    for c in required_caps:
        if c not in capability_names:
            raise TaxonomyError(f"{where}.capability: {c!r} is not a capability")

    graph: nx.DiGraph = nx.DiGraph()
    graph.add_nodes_from(parents)
    graph.add_edges_from((p, c) for c, ps in parents.items() for p in ps)  # parent -> child
    order = list(nx.lexicographical_topological_sort(graph))
    below = {u: set(nx.descendants(graph, u)) | {u} for u in under}
    excluded = set().union(*(set(nx.descendants(graph, u)) | {u} for u in not_under))
    members = {c: set(nx.descendants(graph, c)) | {c} for c in [*required_caps, str(cap)]}
    above_cap = set(nx.ancestors(graph, cap))
    has_cap = members[str(cap)]
    added = 0
    for name in order:
        if name in has_cap:
            continue
        if any(p in has_cap for p in parents[name]):
            has_cap.add(name)
            continue
        if name in above_cap or name in capability_names:
            continue
        p = props.get(name, frozenset())
        synset = synset_of.get(name)
        if under and not any(name in b for b in below.values()):
            continue
        if name in excluded:
            continue
        if any_of and not (p & any_of):
            continue
        if all_of and not all_of <= p:
            continue
        if none_of and p & none_of:
            continue
        if patterns and not (synset and any(rx.search(synset) for rx in patterns)):
            continue
        if anti and synset and any(rx.search(synset) for rx in anti):
            continue
        if required_caps and not all(name in members[c] for c in required_caps):
            continue
        parents[name].add(str(cap))
        has_cap.add(name)
        added += 1
    logger.debug("%s: %s added to %d classes", where, cap, added)
