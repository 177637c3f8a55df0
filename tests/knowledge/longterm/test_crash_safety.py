"""A writer killed in the middle of a transaction leaves the previous state intact.

Real processes and real SIGKILLs: the writer runs in a subprocess, tells the test when it
is deep inside a large multi-row transaction (its pages already spilled into the WAL), and
is killed there. The store is then reopened and must hold exactly what it held before.
"""

from __future__ import annotations

import os
import signal
import sqlite3
import subprocess
import sys
import textwrap
import threading
from pathlib import Path

import pytest

from knowledge.longterm import Experiment, LongTermMemory, load_operator_file

pytestmark = pytest.mark.skipif(not hasattr(signal, "SIGKILL"), reason="needs POSIX signals")

REPO = Path(__file__).parents[3]
OPERATORS = REPO / "knowledge" / "data" / "kitchen_operators.yaml"

BULK_WRITER = textwrap.dedent(
    """
    import sys, time, os
    from pathlib import Path
    from knowledge.longterm import LongTermMemory

    memory = LongTermMemory(Path(sys.argv[1]))
    signal_after = int(sys.argv[2])

    def rows():
        i = 0
        started = time.monotonic()
        while True:
            yield ("cup", f"ghost_{i}", (i * 1e-3, 1.0, 0.8), float(i))
            i += 1
            if i == signal_after:
                print("inside the transaction", flush=True)
            if i > signal_after:
                time.sleep(0.001)  # keep the transaction open until the test kills us
                if time.monotonic() - started > 60:
                    os._exit(3)  # never commit, even if nobody kills us

    memory.record_observations(rows())
    print("committed", flush=True)  # must never happen
    """
)

TRIAL_WRITER = textwrap.dedent(
    """
    import sys
    from pathlib import Path
    from knowledge.longterm import LongTermMemory

    memory = LongTermMemory(Path(sys.argv[1]))
    for i in range(1, 100000):
        memory.record_trial("grasp", i % 2 == 0)
        print(i, flush=True)
    """
)


def _populate(path: Path) -> LongTermMemory:
    memory = LongTermMemory(path)
    memory.put_operators(load_operator_file(OPERATORS))
    memory.record_observations(("cup", f"cup_{i}", (0.1 * i, 2.0, 0.8), float(i)) for i in range(100))
    for success in (True, True, False):
        memory.record_trial("grasp", success)
    memory.record_experiment(
        Experiment(
            "grasp",
            ("robot", "left_hand", "red_cup", "sideboard"),
            ("(robotAt robot sideboard)",),
            ("(inHand red_cup left_hand)",),
            ("(inHand red_cup left_hand)",),
            "success",
            12.0,
        )
    )
    return memory


def _readline(proc: subprocess.Popen[str], timeout: float) -> str:
    out: list[str] = []
    reader = threading.Thread(target=lambda: out.append(proc.stdout.readline() if proc.stdout else ""))
    reader.start()
    reader.join(timeout)
    if not out:
        proc.kill()
        pytest.fail(f"writer said nothing within {timeout} s")
    return out[0].strip()


def _spawn(script: str, *args: str) -> subprocess.Popen[str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(REPO), env.get("PYTHONPATH", "")]))
    return subprocess.Popen(
        [sys.executable, "-c", script, *args],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=env,
    )


def test_writer_killed_mid_transaction_leaves_previous_state(tmp_path: Path) -> None:
    path = tmp_path / "longterm.sqlite3"
    memory = _populate(path)
    before = (memory.observations(), memory.operators(), memory.experiments())
    memory.close()
    wal = Path(str(path) + "-wal")
    wal_before = wal.stat().st_size if wal.exists() else 0

    proc = _spawn(BULK_WRITER, str(path), "60000")
    try:
        assert _readline(proc, 60) == "inside the transaction"
        # The uncommitted rows are on disk already (SQLite spilled them into the WAL) ...
        assert wal.stat().st_size > wal_before + 500_000
        # ... and a reader meanwhile still sees the committed state.
        with LongTermMemory(path) as reader:
            assert len(reader.observations()) == 100
        os.kill(proc.pid, signal.SIGKILL)
    finally:
        proc.kill()
        proc.wait(10)
    assert proc.returncode == -signal.SIGKILL

    with LongTermMemory(path) as after:
        assert (after.observations(), after.operators(), after.experiments()) == before
        after.record_observation("cup", "cup_new", (0.0, 0.0, 0.8), 200.0)
        assert len(after.observations()) == 101
    conn = sqlite3.connect(path)
    assert conn.execute("PRAGMA integrity_check").fetchall() == [("ok",)]
    conn.close()


def test_commits_survive_a_killed_writer(tmp_path: Path) -> None:
    path = tmp_path / "longterm.sqlite3"
    _populate(path).close()
    proc = _spawn(TRIAL_WRITER, str(path))
    last = 0
    try:
        while last < 150:
            last = int(_readline(proc, 30))
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait(10)
        # Lines printed before the kill: some still in the pipe, some already in the reader's
        # buffer (communicate() would read the raw pipe and miss those).
        assert proc.stdout is not None
        rest = proc.stdout.read().split()
    finally:
        proc.kill()
        proc.wait(10)
    if rest:
        last = int(rest[-1])
    with LongTermMemory(path) as after:
        grasp = after.operator("grasp")
    # Every trial the writer reported committed is there; the one in flight may or may not be.
    extra = grasp.trials - 3
    assert last <= extra <= last + 1
    assert grasp.successes == 2 + extra // 2
