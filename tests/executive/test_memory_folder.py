"""The memory folder on disk: reading commands change nothing, a closed pipe or Ctrl-C ends a
command cleanly and says what memory kept, and two commands at once both finish."""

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


def _executions(home: Path) -> tuple[int, int]:
    """Long-term memory's trials (summed over the operators) and experiment rows."""
    import sqlite3

    conn = sqlite3.connect(home / "longterm.sqlite3")
    try:
        trials = conn.execute("SELECT COALESCE(SUM(trials), 0) FROM operators").fetchone()[0]
        experiments = conn.execute("SELECT COUNT(*) FROM experiments").fetchone()[0]
    finally:
        conn.close()
    return int(trials), int(experiments)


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


def test_ctrl_c_during_a_run_says_what_memory_kept_and_leaves_it_whole(memory_home: Path) -> None:
    """SIGINT part way through a run is the person's stop: the robot stops, the report says
    so (status 1), a line says what long-term memory kept, and every execution kept is
    whole (its trial counted and its experiment stored)."""
    import signal
    import time

    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "executive.cli",
            "run",
            "--memory",
            str(memory_home),
            "--goal",
            "(objectAt green_cup counter)",
        ],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
        env={**os.environ, "MUJOCO_GL": "egl"},
        # a shell without job control starts background commands with SIGINT ignored, and
        # Python then never raises KeyboardInterrupt: the child gets the default back
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    assert proc.stderr is not None
    deadline = time.monotonic() + 240
    seen = []
    for line in proc.stderr:  # the progress lines: wait until the first step has ended
        seen.append(line)
        if line.lstrip().startswith("[") or time.monotonic() > deadline:
            break
    proc.send_signal(signal.SIGINT)
    _, rest = proc.communicate(timeout=120)
    err = "".join(seen) + rest
    assert proc.returncode == 1, err
    assert "stopped by the person" in err, err
    last = err.strip().splitlines()[-1]
    assert last.startswith("taskexec run: stopped; "), err
    assert "long-term memory kept what ended before: " in last and "execution" in last, last
    trials, experiments = _executions(memory_home)
    assert trials == experiments >= 1


def test_ctrl_c_in_a_writing_command_names_what_memory_kept(
    dinner_memory: object, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    """`taskexec do` has no monitor to stop the robot: Ctrl-C ends it with status 130 and the
    line says what long-term memory kept."""
    import sim.robot_interface
    from executive.cli_common import saying_what_memory_kept
    from executive.errors import Interrupted

    with (
        pytest.raises(Interrupted, match="nothing was written to long-term memory"),
        saying_what_memory_kept(dinner_memory),  # type: ignore[arg-type]
    ):
        raise KeyboardInterrupt

    def interrupted(*args: object, **kw: object) -> object:
        raise KeyboardInterrupt

    monkeypatch.setattr(sim.robot_interface, "open_sim_robot", interrupted)
    home = dinner_memory.home  # type: ignore[attr-defined]
    assert main(["do", "move", "robot", "sideboard", "counter", "--memory", str(home)]) == 130
    err = capsys.readouterr().err.strip().splitlines()[-1]
    assert err == "taskexec do: interrupted; nothing was written to long-term memory", err


def test_two_commands_at_once_on_one_folder_both_finish_and_lose_nothing(used_home: Path) -> None:
    """Two `taskexec do` processes on one memory folder, started together: both run their
    step, and long-term memory holds both executions."""
    before = _executions(used_home)
    argv = [sys.executable, "-m", "executive.cli", "do", "move", "robot", "sideboard", "counter"]
    procs = [
        subprocess.Popen(
            [*argv, "--memory", str(used_home), "--seed", str(seed)],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            env={**os.environ, "MUJOCO_GL": "egl"},
        )
        for seed in (0, 1)
    ]
    outs = [p.communicate(timeout=300) for p in procs]
    assert [p.returncode for p in procs] == [0, 0], [err[-400:] for _, err in outs]
    assert _executions(used_home) == (before[0] + 2, before[1] + 2)
