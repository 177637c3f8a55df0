"""The SQLite store: creation, persistence across restarts, schema versions, bad files."""

from __future__ import annotations

import math
import sqlite3
import threading
from pathlib import Path

import pytest

from knowledge.errors import InvalidPose, StoreError
from knowledge.longterm import SCHEMA_VERSION, LongTermMemory, ObservationError, load_operator_file
from knowledge.longterm.store import APPLICATION, MIGRATIONS, Store

OPERATORS = Path(__file__).parents[3] / "knowledge" / "data" / "kitchen_operators.yaml"


@pytest.fixture
def path(tmp_path: Path) -> Path:
    return tmp_path / "memory" / "longterm.sqlite3"


def test_new_store_is_created_with_wal_and_current_schema(path: Path) -> None:
    with LongTermMemory(path) as memory:
        assert memory.schema_version == SCHEMA_VERSION
        assert memory.observations() == []
    conn = sqlite3.connect(path)
    assert conn.execute("PRAGMA journal_mode").fetchone()[0] == "wal"
    meta = dict(conn.execute("SELECT key, value FROM meta").fetchall())
    assert meta == {"application": APPLICATION, "schema_version": str(SCHEMA_VERSION)}


def test_contents_persist_across_restarts(path: Path) -> None:
    memory = LongTermMemory(path)
    memory.put_operators(load_operator_file(OPERATORS))
    memory.record_observation("cup", "red_cup", (1.0, 2.0, 0.8), 3.5)
    memory.record_trial("grasp", True)
    memory.record_trial("grasp", False)
    memory.close()
    with LongTermMemory(path) as again:
        assert [(o.instance, o.position, o.time) for o in again.observations()] == [
            ("red_cup", (1.0, 2.0, 0.8), 3.5)
        ]
        grasp = again.operator("grasp")
        assert (grasp.trials, grasp.successes) == (2, 1)
        assert len(again.operators()) == 9


def test_a_store_that_was_never_closed_reopens_with_its_commits(path: Path) -> None:
    first = LongTermMemory(path)
    first.record_observation("cup", "red_cup", (0.0, 0.0, 0.0), 1.0)
    second = LongTermMemory(path)  # the first still holds its connection, as after a crash
    assert len(second.observations()) == 1
    second.close()
    first.close()


def test_closed_store_refuses_use(path: Path) -> None:
    memory = LongTermMemory(path)
    memory.close()
    with pytest.raises(StoreError, match="closed"):
        memory.observations()


def test_file_that_is_not_sqlite_is_rejected(tmp_path: Path) -> None:
    bad = tmp_path / "longterm.sqlite3"
    bad.write_bytes(b"this is a shopping list, not a database\n" * 200)
    with pytest.raises(StoreError, match=r"longterm\.sqlite3.*not a taskexec long-term store"):
        LongTermMemory(bad)
    assert bad.read_bytes().startswith(b"this is a shopping list")


def test_sqlite_file_of_another_application_is_rejected(tmp_path: Path) -> None:
    other = tmp_path / "other.sqlite3"
    conn = sqlite3.connect(other)
    conn.execute("CREATE TABLE recipes (name TEXT)")
    conn.commit()
    conn.close()
    with pytest.raises(StoreError, match="recipes"):
        LongTermMemory(other)


def test_meta_of_another_application_is_rejected(tmp_path: Path) -> None:
    other = tmp_path / "other.sqlite3"
    conn = sqlite3.connect(other)
    conn.execute("CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL)")
    conn.execute("INSERT INTO meta VALUES ('application', 'someone-else'), ('schema_version', '1')")
    conn.commit()
    conn.close()
    with pytest.raises(StoreError, match="someone-else"):
        LongTermMemory(other)


def test_newer_schema_is_rejected(path: Path) -> None:
    LongTermMemory(path).close()
    conn = sqlite3.connect(path)
    conn.execute("UPDATE meta SET value = ? WHERE key = 'schema_version'", (str(SCHEMA_VERSION + 1),))
    conn.commit()
    conn.close()
    with pytest.raises(StoreError, match="newer"):
        LongTermMemory(path)


def test_store_at_version_zero_is_migrated(tmp_path: Path) -> None:
    old = tmp_path / "old.sqlite3"
    conn = sqlite3.connect(old)
    conn.execute("CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL)")
    conn.execute("INSERT INTO meta VALUES ('application', ?), ('schema_version', '0')", (APPLICATION,))
    conn.commit()
    conn.close()
    with LongTermMemory(old) as memory:
        assert memory.schema_version == SCHEMA_VERSION
        memory.record_observation("cup", "c", (0, 0, 0), 0.0)
        assert len(memory.observations()) == 1


def test_store_at_version_one_gets_operator_inputs(tmp_path: Path) -> None:
    old = tmp_path / "v1.sqlite3"
    conn = sqlite3.connect(old)
    conn.execute("CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL)")
    conn.execute("INSERT INTO meta VALUES ('application', ?), ('schema_version', '1')", (APPLICATION,))
    MIGRATIONS[0](conn)
    conn.execute(
        "INSERT INTO operators VALUES ('grasp', '[[\"?h\", \"hand\"]]', '', "
        "'[[\"(handEmpty ?h)\", true]]', 'GraspObject', 4, 3, 1.0)"
    )
    conn.commit()
    conn.close()
    with LongTermMemory(old) as memory:
        assert memory.schema_version == SCHEMA_VERSION
        grasp = memory.operator("grasp")
        assert (grasp.inputs, grasp.trials) == ((), 4)  # nothing mapped until the file is loaded
        memory.put_operators(load_operator_file(OPERATORS))
        grasp = memory.operator("grasp")
        assert grasp.input_map == {"?h": "hand", "?o": "object", "?l": "location"} and grasp.trials == 4


def test_damaged_file_is_rejected(path: Path) -> None:
    with LongTermMemory(path) as memory:
        memory.record_observations(("cup", f"cup_{i}", (i, 0.0, 0.0), float(i)) for i in range(5000))
    data = bytearray(path.read_bytes())
    page = 4096
    assert len(data) > 6 * page
    data[2 * page : 5 * page] = b"\xa5" * (3 * page)  # scribble over b-tree pages
    path.write_bytes(bytes(data))
    with pytest.raises(StoreError, match=r"damaged|malformed"):
        LongTermMemory(path)


def test_folder_path_is_rejected(tmp_path: Path) -> None:
    with pytest.raises(StoreError, match="folder"):
        LongTermMemory(tmp_path)


@pytest.mark.parametrize("mode", ["NORMAL", "FULL"])
def test_synchronous_mode_is_applied(path: Path, mode: str) -> None:
    store = Store(path, synchronous=mode)  # type: ignore[arg-type]
    assert store.synchronous == mode
    store.close()


def test_unknown_synchronous_mode_is_rejected(path: Path) -> None:
    with pytest.raises(StoreError, match="synchronous"):
        Store(path, synchronous="OFF")  # type: ignore[arg-type]


def test_failed_transaction_leaves_nothing(path: Path) -> None:
    store = Store(path)
    with pytest.raises(RuntimeError), store.transaction() as conn:
        conn.execute(
            "INSERT INTO observations (class_name, instance, x, y, z, time) VALUES ('a','b',0,0,0,0)"
        )
        raise RuntimeError("stop")
    with store.reading() as conn:
        assert conn.execute("SELECT COUNT(*) FROM observations").fetchone()[0] == 0
    store.close()


def test_bad_observation_in_a_batch_rolls_back_the_batch(path: Path) -> None:
    with LongTermMemory(path) as memory:
        memory.record_observation("cup", "kept", (0, 0, 0), 0.0)
        batch = [
            ("cup", "a", (1, 0, 0), 1.0),
            ("cup", "b", (math.nan, 0, 0), 2.0),
            ("cup", "c", (2, 0, 0), 3.0),
        ]
        with pytest.raises(InvalidPose, match="'b'"):
            memory.record_observations(batch)
        assert [o.instance for o in memory.observations()] == ["kept"]


@pytest.mark.parametrize(
    ("args", "error"),
    [
        (("", "cup_1", (0, 0, 0), 0.0), ObservationError),
        (("cup", "  ", (0, 0, 0), 0.0), ObservationError),
        (("cup", "cup_1", (0, 0), 0.0), InvalidPose),
        (("cup", "cup_1", (0, 0, math.inf), 0.0), InvalidPose),
        (("cup", "cup_1", (0, 0, 0), math.nan), ObservationError),
        (("cup", "cup_1", (0, 0, 0), "noon"), ObservationError),
    ],
)
def test_bad_observations_are_rejected_and_not_stored(
    path: Path, args: tuple, error: type[Exception]
) -> None:
    with LongTermMemory(path) as memory:
        with pytest.raises(error):
            memory.record_observation(*args)
        assert memory.observations() == []


def test_observations_filter_by_class_and_descendants(path: Path) -> None:
    with LongTermMemory(path) as memory:
        memory.record_observations(
            [("cup", "c1", (0, 0, 0), 0.0), ("mug", "m1", (1, 0, 0), 1.0), ("plate", "p1", (2, 0, 0), 2.0)]
        )
        assert [o.instance for o in memory.observations("cup")] == ["c1"]
        assert [o.instance for o in memory.observations("cup", descendants=lambda c: ["mug"])] == ["c1", "m1"]
        assert len(memory.observations()) == 3


def test_concurrent_trials_from_threads_and_connections_are_all_counted(path: Path) -> None:
    setup = LongTermMemory(path)
    setup.put_operators(load_operator_file(OPERATORS))
    other = LongTermMemory(path)  # a second connection to the same file

    def work(memory: LongTermMemory, success: bool) -> None:
        for _ in range(50):
            memory.record_trial("place", success)

    threads = [threading.Thread(target=work, args=(m, s)) for m, s in ((setup, True), (other, False)) * 2]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    place = setup.operator("place")
    assert (place.trials, place.successes) == (200, 100)
    other.close()
    setup.close()
