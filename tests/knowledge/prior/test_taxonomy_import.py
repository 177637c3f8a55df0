"""Selecting and hooking up the bddl taxonomy, and the errors for a bad configuration."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from knowledge.prior.errors import TaxonomyError
from knowledge.prior.taxonomy_import import DEFAULT_TAXONOMY_CONFIG, TaxonomySpec, load_taxonomy


@pytest.fixture(scope="module")
def spec() -> TaxonomySpec:
    return load_taxonomy()


def test_parents_come_before_children_and_parents_are_direct(spec: TaxonomySpec) -> None:
    seen: set[str] = set()
    by_name = spec.by_name()
    for c in spec.classes:
        assert set(c.parents) <= seen, c.name
        seen.add(c.name)

    # no parent is implied by another parent (transitive reduction)
    def ancestors(name: str) -> set[str]:
        out: set[str] = set()
        stack = list(by_name[name].parents)
        while stack:
            p = stack.pop()
            if p not in out:
                out.add(p)
                stack.extend(by_name[p].parents)
        return out

    for c in spec.classes[::50]:
        for p in c.parents:
            assert not any(p in ancestors(q) for q in c.parents if q != p), c.name


def test_ancestors_of_imported_classes_are_imported(spec: TaxonomySpec) -> None:
    names = {c.name for c in spec.classes}
    assert all(set(c.parents) <= names for c in spec.classes)
    roots = [c.name for c in spec.classes if not c.parents]
    assert roots == ["entity"]


def test_fingerprint_changes_with_the_configuration(tmp_path: Path, spec: TaxonomySpec) -> None:
    from knowledge.prior.taxonomy_import import taxonomy_fingerprint

    changed = tmp_path / "t.yaml"
    changed.write_text(DEFAULT_TAXONOMY_CONFIG.read_text(encoding="utf-8") + "# x\n", encoding="utf-8")
    assert taxonomy_fingerprint(changed) != spec.fingerprint == taxonomy_fingerprint()


def _config(tmp_path: Path, **changes: object) -> Path:
    data = yaml.safe_load(DEFAULT_TAXONOMY_CONFIG.read_text(encoding="utf-8"))
    data.update(changes)
    path = tmp_path / "taxonomy.yaml"
    path.write_text(yaml.safe_dump(data), encoding="utf-8")
    return path


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"import_roots": ["no_such.n.01"]}, "no_such.n.01"),
        ({"rules": [{"capability_to_add": "graspable", "undr": ["food.n.01"]}]}, "unknown key 'undr'"),
        ({"rules": [{"capability_to_add": "edible"}]}, "'edible' is not a capability"),
        ({"extra_parents": {"countertop.n.01": ["countr"]}}, "unknown class 'countr'"),
        ({"names": {"plate.n.04": "sideboard"}}, "new capability class"),
    ],
)
def test_bad_configuration_names_file_and_field(
    tmp_path: Path, changes: dict[str, object], message: str
) -> None:
    path = _config(tmp_path, **changes)
    with pytest.raises(TaxonomyError, match=message) as info:
        load_taxonomy(path)
    assert str(path) in str(info.value)
