"""Commands that only read memory change nothing on disk; a closed pipe ends them quietly."""

from __future__ import annotations

import hashlib
import os
import subprocess
import sys
from pathlib import Path

import pytest

from executive.cli import EXIT_BROKEN_PIPE, main
from knowledge.errors import StoreError, StoreNotReady
from knowledge.longterm.store import Store
from knowledge.prior import Ontology


def _hashes(home: Path) -> dict[str, tuple[str, int]]:
    """Each store file's content hash and modification time (SQLite's -wal/-shm aside)."""
    return {
        p.name: (hashlib.sha256(p.read_bytes()).hexdigest(), p.stat().st_mtime_ns)
        for p in sorted(home.iterdir())
        if p.is_file() and not p.name.endswith(("-wal", "-shm"))
    }


@pytest.fixture
def used_home(memory_home: Path) -> Path:
    """A home a writing command opened once (long-term memory seeded)."""
    assert main(["plan", "--memory", str(memory_home), "--goal", "(objectAt green_cup counter)"]) == 0
    return memory_home


@pytest.mark.parametrize(
    "argv",
    [
        ["memory", "show"],
        ["memory", "show", "--json"],
        ["memory", "query", "SELECT ?c WHERE { ?c a owl:Class } LIMIT 3"],
        ["memory", "export"],
        ["parse", "bring me the juice"],
    ],
)
def test_a_reading_command_leaves_every_store_file_as_it_was(
    used_home: Path, argv: list[str], capsys: pytest.CaptureFixture[str]
) -> None:
    before = _hashes(used_home)
    assert main([*argv, "--memory", str(used_home)]) == 0
    assert capsys.readouterr().out  # it did answer
    assert _hashes(used_home) == before  # owlready2 rewrote prior.sqlite3's statistics on every open


def test_a_reading_command_on_a_new_home_builds_it_first(tmp_path: Path, prior_store: Path) -> None:
    """Nothing to read yet: the command opens memory as a writing one would, once."""
    import shutil

    home = tmp_path / "new"
    home.mkdir()
    shutil.copy2(prior_store / "prior.sqlite3", home / "prior.sqlite3")  # the slow part, prebuilt
    assert main(["memory", "show", "--memory", str(home)]) == 0
    assert (home / "longterm.sqlite3").is_file()


def test_read_only_stores_refuse_to_be_made_and_to_be_written(tmp_path: Path, used_home: Path) -> None:
    with pytest.raises(StoreNotReady, match="no long-term store there yet"):
        Store(tmp_path / "none.sqlite3", read_only=True)
    assert not (tmp_path / "none.sqlite3").exists()
    with pytest.raises(StoreNotReady, match="no prior knowledge there yet"):
        Ontology.open(tmp_path, read_only=True)
    store = Store(used_home / "longterm.sqlite3", read_only=True)
    try:
        with pytest.raises(StoreError, match=r"readonly database"), store.transaction() as conn:
            conn.execute("UPDATE meta SET value = 'x' WHERE key = 'application'")
    finally:
        store.close()


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only folders")
def test_a_read_only_home_can_be_shown(used_home: Path, capsys: pytest.CaptureFixture[str]) -> None:
    for p in used_home.iterdir():
        p.chmod(0o444)
    used_home.chmod(0o555)
    try:
        assert main(["memory", "show", "--memory", str(used_home)]) == 0
        assert "classes in the ontology" in capsys.readouterr().out
    finally:
        used_home.chmod(0o755)
        for p in used_home.iterdir():
            p.chmod(0o644)


def test_a_reader_that_goes_away_ends_the_command_quietly(used_home: Path) -> None:
    """`taskexec memory export | head -1`: status 141 as for SIGPIPE, and no traceback."""
    proc = subprocess.Popen(
        [sys.executable, "-m", "executive.cli", "memory", "export", "--memory", str(used_home)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
    )
    assert proc.stdout is not None and proc.stderr is not None
    proc.stdout.close()  # before it writes: it starts in about a second
    err = proc.stderr.read().decode()
    assert proc.wait(timeout=120) == EXIT_BROKEN_PIPE
    assert "Traceback" not in err and "error" not in err, err
