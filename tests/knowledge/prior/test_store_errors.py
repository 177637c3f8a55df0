"""A store that does not open says why, and never advises deleting a sound one."""

from __future__ import annotations

import shutil
import sqlite3
from pathlib import Path

import owlready2
import pytest

from knowledge.errors import StoreError
from knowledge.prior import Ontology
from knowledge.prior.paths import PRIOR_STORE_NAME


@pytest.mark.parametrize(
    ("raised", "says"),
    [
        ("attempt to write a readonly database", "cannot be written"),
        ("database is locked", "is in use by another process"),
    ],
)
def test_a_sound_store_that_cannot_open_now_is_not_called_unreadable(
    raised: str, says: str, prior_store: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A read-only folder and a store another first run was writing both answered "not a
    readable ontology store ... delete it to rebuild"."""
    home = tmp_path / "home"
    home.mkdir()
    shutil.copy2(prior_store / PRIOR_STORE_NAME, home / PRIOR_STORE_NAME)
    before = (home / PRIOR_STORE_NAME).read_bytes()

    def refuse(*_args: object, **_kw: object) -> None:
        raise sqlite3.OperationalError(raised)

    monkeypatch.setattr(owlready2, "World", refuse)
    with pytest.raises(StoreError, match=says) as info:
        Ontology.open(home)
    assert "delete" not in str(info.value)
    assert (home / PRIOR_STORE_NAME).read_bytes() == before


def test_a_damaged_store_is_to_be_moved_aside_not_deleted(tmp_path: Path) -> None:
    (tmp_path / PRIOR_STORE_NAME).write_bytes(b"not a database at all" * 100)
    with pytest.raises(StoreError, match="not a readable ontology store") as info:
        Ontology.open(tmp_path)
    assert "move it aside" in str(info.value) and "delete" not in str(info.value)
