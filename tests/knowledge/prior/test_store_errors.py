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


def test_two_first_starts_on_one_new_home_build_once_and_both_open(tmp_path: Path) -> None:
    """Two processes opening a home that has no prior knowledge yet: one builds it, the other
    waits for the build lock, finds the store and opens it."""
    import subprocess
    import sys

    home = tmp_path / "new_home"
    code = (
        "import logging, sys; logging.basicConfig(level=logging.INFO, stream=sys.stderr);"
        "from knowledge.prior import Ontology;"
        f"o = Ontology.open({str(home)!r}); print(len(o.class_names())); o.close()"
    )
    procs = [
        subprocess.Popen(
            [sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
        )
        for _ in range(2)
    ]
    outs = [p.communicate(timeout=300) for p in procs]
    assert [p.returncode for p in procs] == [0, 0], [err[-500:] for _, err in outs]
    counts = {int(out.strip()) for out, _ in outs}
    assert len(counts) == 1 and counts.pop() > 100  # both read the one store
    builds = sum(err.count("building it from bddl") for _, err in outs)
    assert builds == 1, [err[-500:] for _, err in outs]
