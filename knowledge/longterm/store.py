"""The SQLite file behind the long-term memory: opening, schema versions, transactions.

Long-term memory is what the robot learned itself (where objects usually are, how often an
operator worked), so losing or mangling it on a crash is expensive. This module is the only
place that talks to :mod:`sqlite3` about files and durability; the record modules
(:mod:`observations`, :mod:`operators`, :mod:`experiments`) only run statements on the
connection they are handed, inside a :func:`transaction`.

Durability choices:

* **WAL journal.** A writer appends to ``longterm.sqlite3-wal``; the main file only changes
  at checkpoints, and a reader sees the last committed state while a writer is busy. A
  writer killed mid-transaction leaves frames without a commit marker in the WAL, which the
  next opener ignores: the previous state is what it reads.
* **synchronous=NORMAL by default** (``FULL`` on request). With WAL, NORMAL never
  corrupts the database, and a committed transaction survives the *process* dying (SIGKILL,
  a crash), because the WAL write has reached the operating system before ``COMMIT``
  returns. Only a power loss or kernel crash can roll back the last few commits, since
  NORMAL syncs the WAL at checkpoints rather than at every commit. Observations arrive at
  perception rate, and an fsync per commit would cost more than losing a few seconds of
  observations on power loss; ``synchronous="FULL"`` is there for callers who disagree.
* **Explicit transactions.** The connection runs in autocommit mode
  (``isolation_level=None``) and every write goes through :func:`transaction`, which issues
  ``BEGIN IMMEDIATE`` (take the write lock up front, so two writers fail fast instead of
  deadlocking on lock upgrade) and ``COMMIT``, or ``ROLLBACK`` on any exception.

A file is accepted only if it is empty (a new store is created in it) or carries the
``meta`` table with ``application = taskexec-longterm``; anything else, a damaged file,
or a schema newer than this code raises :class:`~knowledge.errors.StoreError`.
"""

from __future__ import annotations

import logging
import sqlite3
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Literal

from knowledge.errors import StoreError, StoreNotReady

__all__ = [
    "APPLICATION",
    "MIGRATIONS",
    "SCHEMA_VERSION",
    "Store",
    "Synchronous",
]

logger = logging.getLogger(__name__)

#: Marker in the ``meta`` table that identifies a taskexec long-term store.
APPLICATION = "taskexec-longterm"

Synchronous = Literal["NORMAL", "FULL"]

Migration = Callable[[sqlite3.Connection], None]


def _schema_v1(conn: sqlite3.Connection) -> None:
    """Version 1: observations, operator library, execution experiments."""
    conn.execute(
        """CREATE TABLE observations (
            id INTEGER PRIMARY KEY,
            class_name TEXT NOT NULL,
            instance TEXT NOT NULL,
            x REAL NOT NULL, y REAL NOT NULL, z REAL NOT NULL,
            time REAL NOT NULL)"""
    )
    conn.execute("CREATE INDEX observations_by_class ON observations(class_name)")
    conn.execute(
        """CREATE TABLE operators (
            name TEXT PRIMARY KEY,
            parameters TEXT NOT NULL,
            precondition TEXT NOT NULL,
            effects TEXT NOT NULL,
            statechart TEXT NOT NULL,
            trials INTEGER NOT NULL CHECK (trials >= 0),
            successes INTEGER NOT NULL CHECK (successes >= 0 AND successes <= trials),
            cost REAL NOT NULL)"""
    )
    conn.execute(
        """CREATE TABLE experiments (
            id INTEGER PRIMARY KEY,
            operator TEXT NOT NULL REFERENCES operators(name),
            arguments TEXT NOT NULL,
            state_before TEXT NOT NULL,
            predicted TEXT NOT NULL,
            perceived TEXT NOT NULL,
            outcome TEXT NOT NULL,
            time REAL NOT NULL)"""
    )
    conn.execute("CREATE INDEX experiments_by_operator ON experiments(operator)")


def _schema_v2(conn: sqlite3.Connection) -> None:
    """Version 2: each operator's mapping of parameters onto its chart's inputs.

    JSON ``[[parameter, input], ...]``; a store from version 1 gets ``[]``, and the shipped
    operators' mappings are written when the memory seeds the library from its file.
    """
    conn.execute("ALTER TABLE operators ADD COLUMN inputs TEXT NOT NULL DEFAULT '[]'")


#: Migration ``i`` brings a store from schema version ``i`` to ``i + 1``. Append, never edit.
MIGRATIONS: tuple[Migration, ...] = (_schema_v1, _schema_v2)

#: The schema version this code writes.
SCHEMA_VERSION = len(MIGRATIONS)


class Store:
    """One SQLite connection to a long-term store file, shared safely between threads.

    Args:
        path: the database file; created (with its folder) if it does not exist.
        synchronous: ``"NORMAL"`` (default) or ``"FULL"``; see the module docstring.
        read_only: open an existing, up-to-date store for reading only (SQLite's
            ``mode=ro``): nothing is created, configured or migrated, and every write fails.

    Raises:
        StoreError: the file is not a taskexec store, is damaged, or has a newer schema.
    """

    def __init__(self, path: Path, *, synchronous: Synchronous = "NORMAL", read_only: bool = False) -> None:
        if synchronous not in ("NORMAL", "FULL"):
            raise StoreError(f"synchronous must be 'NORMAL' or 'FULL', got {synchronous!r}")
        self.path = Path(path)
        self._lock = threading.RLock()
        if read_only:
            self._conn: sqlite3.Connection | None = self._open_read_only()
            return
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise StoreError(f"{self.path}: cannot create the folder for the long-term store: {exc}") from exc
        if self.path.is_dir():
            raise StoreError(f"{self.path}: is a folder; the long-term store must be a file path")
        try:
            conn = sqlite3.connect(
                str(self.path), isolation_level=None, check_same_thread=False, timeout=10.0
            )
        except sqlite3.Error as exc:
            raise StoreError(f"{self.path}: cannot open the long-term store: {exc}") from exc
        self._conn = conn
        try:
            self._configure(conn, synchronous)
            self._check_integrity(conn)
            self._migrate()
        except sqlite3.Error as exc:
            conn.close()
            self._conn = None
            raise StoreError(
                f"{self.path}: not a taskexec long-term store, or the file is damaged ({exc})"
            ) from exc
        except StoreError:
            conn.close()
            self._conn = None
            raise

    def _open_read_only(self) -> sqlite3.Connection:
        if not self.path.is_file():
            raise StoreNotReady(
                f"{self.path}: no long-term store there yet (a read-only open does not create one)"
            )
        uri = self.path.resolve().as_uri()
        try:
            try:
                conn = sqlite3.connect(
                    f"{uri}?mode=ro", uri=True, isolation_level=None, check_same_thread=False
                )
                self._check_integrity(conn)
            except sqlite3.OperationalError:
                # a WAL store in a folder that cannot be written: SQLite cannot make the
                # shared-memory file a reader needs; read the file as it stands
                conn = sqlite3.connect(
                    f"{uri}?immutable=1", uri=True, isolation_level=None, check_same_thread=False
                )
                self._check_integrity(conn)
            version = self._read_version(conn)
        except sqlite3.Error as exc:
            raise StoreError(f"{self.path}: cannot read the long-term store: {exc}") from exc
        if version != SCHEMA_VERSION:
            conn.close()
            raise StoreNotReady(
                f"{self.path}: the long-term store has schema version {version}, this taskexec "
                f"writes {SCHEMA_VERSION}; a command that writes memory (plan, run) updates it"
            )
        return conn

    def _configure(self, conn: sqlite3.Connection, synchronous: Synchronous) -> None:
        mode = conn.execute("PRAGMA journal_mode=WAL").fetchone()[0]
        if str(mode).lower() != "wal":
            raise StoreError(f"{self.path}: SQLite refused WAL journal mode (got {mode!r})")
        conn.execute(f"PRAGMA synchronous={synchronous}")
        conn.execute("PRAGMA foreign_keys=ON")

    def _check_integrity(self, conn: sqlite3.Connection) -> None:
        rows = conn.execute("PRAGMA quick_check").fetchall()
        if [tuple(r) for r in rows] != [("ok",)]:
            problems = "; ".join(str(r[0]) for r in rows[:3])
            raise StoreError(f"{self.path}: the long-term store is damaged: {problems}")

    @staticmethod
    def _tables(conn: sqlite3.Connection) -> set[str]:
        rows = conn.execute("SELECT name FROM sqlite_master WHERE type = 'table'").fetchall()
        return {str(r[0]) for r in rows}

    def _read_version(self, conn: sqlite3.Connection) -> int | None:
        """Schema version of the file, None for an empty database; StoreError if foreign."""
        tables = self._tables(conn)
        if not tables:
            return None
        if "meta" not in tables:
            raise StoreError(
                f"{self.path}: not a taskexec long-term store (it holds the tables "
                f"{', '.join(sorted(tables))} but no 'meta' table); pass another path"
            )
        meta = dict(conn.execute("SELECT key, value FROM meta").fetchall())
        if meta.get("application") != APPLICATION:
            raise StoreError(
                f"{self.path}: not a taskexec long-term store (application is "
                f"{meta.get('application')!r}, expected {APPLICATION!r})"
            )
        try:
            version = int(meta.get("schema_version", ""))
        except ValueError:
            raise StoreError(
                f"{self.path}: schema_version {meta.get('schema_version')!r} is not a number"
            ) from None
        if version > SCHEMA_VERSION:
            raise StoreError(
                f"{self.path}: store has schema version {version}, newer than this taskexec "
                f"understands ({SCHEMA_VERSION}); upgrade taskexec"
            )
        if version < 0:
            raise StoreError(f"{self.path}: schema_version {version} is negative")
        return version

    def _migrate(self) -> None:
        # Read first: a store that is up to date needs no write lock, so opening it while
        # another process is writing does not wait for that writer.
        with self.reading() as conn:
            if self._read_version(conn) == SCHEMA_VERSION:
                return
        with self.transaction() as conn:
            version = self._read_version(conn)  # again, under the write lock
            if version is None:
                conn.execute("CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL)")
                conn.execute(
                    "INSERT INTO meta VALUES ('application', ?), ('schema_version', '0')", (APPLICATION,)
                )
                logger.info("created a new long-term store at %s", self.path)
                version = 0
            for step in range(version, SCHEMA_VERSION):
                MIGRATIONS[step](conn)
                logger.info("migrated long-term store %s to schema version %d", self.path, step + 1)
            conn.execute("UPDATE meta SET value = ? WHERE key = 'schema_version'", (str(SCHEMA_VERSION),))

    @property
    def schema_version(self) -> int:
        """The schema version recorded in the file."""
        with self.reading() as conn:
            return int(conn.execute("SELECT value FROM meta WHERE key = 'schema_version'").fetchone()[0])

    @property
    def synchronous(self) -> str:
        """The connection's durability setting as SQLite reports it (``"NORMAL"`` or ``"FULL"``)."""
        with self._lock:
            value = int(self._connection().execute("PRAGMA synchronous").fetchone()[0])
        return {0: "OFF", 1: "NORMAL", 2: "FULL", 3: "EXTRA"}.get(value, str(value))

    @contextmanager
    def transaction(self) -> Iterator[sqlite3.Connection]:
        """Run the block as one write transaction: all of it is committed, or none of it.

        Any exception inside the block rolls back and propagates; SQLite errors are turned
        into :class:`StoreError`.
        """
        with self._lock:
            conn = self._connection()
            try:
                conn.execute("BEGIN IMMEDIATE")
            except sqlite3.Error as exc:
                raise StoreError(f"{self.path}: cannot start a write transaction: {exc}") from exc
            try:
                yield conn
            except BaseException as exc:
                conn.execute("ROLLBACK")
                if isinstance(exc, sqlite3.Error):
                    raise StoreError(f"{self.path}: write failed and was rolled back: {exc}") from exc
                raise
            else:
                try:
                    conn.execute("COMMIT")
                except sqlite3.Error as exc:
                    conn.execute("ROLLBACK")
                    raise StoreError(f"{self.path}: commit failed and was rolled back: {exc}") from exc

    @contextmanager
    def reading(self) -> Iterator[sqlite3.Connection]:
        """Run the block's queries under the connection lock, as one consistent read."""
        with self._lock:
            conn = self._connection()
            try:
                conn.execute("BEGIN DEFERRED")
                try:
                    yield conn
                finally:
                    conn.execute("COMMIT")
            except sqlite3.Error as exc:
                raise StoreError(f"{self.path}: read failed: {exc}") from exc

    def _connection(self) -> sqlite3.Connection:
        if self._conn is None:
            raise StoreError(f"{self.path}: the long-term store was closed")
        return self._conn

    def close(self) -> None:
        """Close the connection; later calls raise StoreError.

        No explicit checkpoint: SQLite checkpoints and removes the WAL itself when the last
        connection to the file closes, and skips that without waiting when another process
        still writes (an explicit ``wal_checkpoint(TRUNCATE)`` would wait for that writer).
        """
        with self._lock:
            if self._conn is None:
                return
            self._conn.close()
            self._conn = None
