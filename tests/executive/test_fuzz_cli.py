"""Fuzzing the command line: every input is accepted or refused with one line, quickly, and
memory on disk does not change.

Each example runs one verb in this process (``executive.cli.main``) on a memory folder a
writing command has used, with an input drawn by hypothesis: goals, goal files, scenario
files, sentences, SPARQL and argument lists. For every input:

- the exit status is 0 (accepted), 1 (a task that cannot be done: no plan) or 2 (refused);
- nothing on stderr is a traceback or an internal error, and a refusal is one line
  (argparse's usage lines may come before it);
- it is accepted or refused within 10 s, and raises the process's resident memory by less
  than 1 GiB while it runs (sampled every 5 ms);
- every table's rows and every store file's content stay as they were (SQLite's -wal and
  -shm files aside).

Verbs that simulate are checked up to their acceptance or rejection: the robot is replaced
by a stand-in that stops the verb when it would start, so nothing simulates here. The
number of examples per verb is ``TASKEXEC_FUZZ_EXAMPLES`` (default 15 in CI; the fuzz
bench runs more).
"""

from __future__ import annotations

import contextlib
import hashlib
import io
import os
import sqlite3
import threading
import time
from collections.abc import Iterator
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from executive.cli import main

EXAMPLES = int(os.environ.get("TASKEXEC_FUZZ_EXAMPLES", "15"))
MAX_SECONDS = 10.0
MAX_GROWTH = 1 << 30  #: [bytes] resident memory one input may add while it runs
#: where the fuzz bench asks for the largest growth seen (one line per input: bytes)
REPORT = os.environ.get("TASKEXEC_FUZZ_REPORT")
FUZZ = settings(
    max_examples=EXAMPLES,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
    database=None,
)

#: words of the dinner's memory and of the goal language, for inputs that get past the lexer
NAMES = [
    "green_cup",
    "red_cup",
    "salad_bowl",
    "sideboard",
    "counter",
    "dining_table",
    "fridge_door",
    "left_hand",
    "right_hand",
    "robot",
    "human_hand",
    "juice",
    "cup",
    "unicorn",
    "placesetting_1",
]
PREDICATES = ["objectAt", "inHand", "robotAt", "handEmpty", "open", "contains", "mixed", "cleaned", "nope"]
KEYWORDS = ["and", "or", "not", "exists", "forall", "at-least", "imply", "?c", "?x", "- cup", "-", "(", ")"]


class _Started(BaseException):
    """A simulating verb accepted its input and would start the robot now (not an Exception:
    the command line's handler of bugs must not take it for one)."""


def _state(home: Path) -> dict[str, object]:
    """Every store file's hash and every table's rows (what a fuzzed input must not change)."""
    out: dict[str, object] = {}
    for p in sorted(home.iterdir()):
        if p.is_file() and not p.name.endswith(("-wal", "-shm")) and not p.name.startswith("."):
            out[p.name] = hashlib.sha256(p.read_bytes()).hexdigest()
    conn = sqlite3.connect(f"{(home / 'longterm.sqlite3').resolve().as_uri()}?mode=ro", uri=True)
    try:
        for (table,) in conn.execute("SELECT name FROM sqlite_master WHERE type = 'table'"):
            out[f"rows:{table}"] = conn.execute(f"SELECT * FROM {table} ORDER BY 1").fetchall()
    finally:
        conn.close()
    return out


@pytest.fixture(scope="module")
def used_home(prior_store: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A memory folder a writing command used once."""
    import shutil

    home = tmp_path_factory.mktemp("fuzz-home")
    shutil.copy2(prior_store / "prior.sqlite3", home / "prior.sqlite3")
    with contextlib.redirect_stdout(io.StringIO()):
        assert main(["plan", "--memory", str(home), "--goal", "(objectAt green_cup counter)"]) == 0
    return home


@pytest.fixture
def no_robot(monkeypatch: pytest.MonkeyPatch) -> None:
    """The simulated robot replaced by a stand-in that stops the verb when it would start."""
    import executive.monitor.robot_session
    import sim.robot_interface

    def started(*args: object, **kw: object) -> object:
        raise _Started

    monkeypatch.setattr(sim.robot_interface, "open_sim_robot", started)
    monkeypatch.setattr(executive.monitor.robot_session, "RobotSession", started)


def _resident() -> int:
    """[bytes] this process's resident memory now."""
    with open("/proc/self/statm", encoding="ascii") as fh:
        return int(fh.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


@contextlib.contextmanager
def _peak_growth() -> Iterator[list[int]]:
    """The most resident memory grew over its start while the block ran (sampled every 5 ms);
    the list's one item is set when the block ends."""
    start, peak, done = _resident(), [0], threading.Event()

    def sample() -> None:
        while not done.wait(0.005):
            peak[0] = max(peak[0], _resident() - start)

    sampler = threading.Thread(target=sample, daemon=True)
    sampler.start()
    try:
        yield peak
    finally:
        done.set()
        sampler.join()
        peak[0] = max(peak[0], _resident() - start)


def _run(argv: list[str]) -> tuple[int, str, float, int]:
    """Run the command line; its status, its stderr, its wall time and how much resident
    memory it added at most (a start of the robot is status 0: the input was accepted)."""
    err, out = io.StringIO(), io.StringIO()
    t0 = time.perf_counter()
    with _peak_growth() as grown, contextlib.redirect_stderr(err), contextlib.redirect_stdout(out):
        try:
            status = main(argv)
        except _Started:
            status = 0
    seconds = time.perf_counter() - t0
    if REPORT:
        with open(REPORT, "a", encoding="ascii") as fh:
            fh.write(f"{grown[0]}\n")
    return status, err.getvalue(), seconds, grown[0]


def _check(home: Path, argv: list[str], before: dict[str, object]) -> None:
    status, err, seconds, grown = _run([*argv, "--memory", str(home)])
    assert status in (0, 1, 2), (argv, status, err)
    assert "Traceback" not in err and "internal error" not in err, (argv, err)
    if status == 2:
        lines = [line for line in err.strip().splitlines() if line.strip()]
        assert lines and lines[-1].startswith("taskexec") and "error" in lines[-1], (argv, err)
        assert all(not line.startswith("taskexec") for line in lines[:-1]), (argv, err)  # one line of ours
    assert seconds < MAX_SECONDS, (argv, seconds)
    assert grown < MAX_GROWTH, (argv, grown)
    assert _state(home) == before, argv


def _sexpr(depth: int = 3) -> st.SearchStrategy[str]:
    atom = st.sampled_from(NAMES + PREDICATES + KEYWORDS + ["0", "3", "99999999999", "'", '"', ";", "#"])
    return st.recursive(
        atom,
        lambda inner: st.lists(inner, min_size=0, max_size=4).map(lambda xs: "(" + " ".join(xs) + ")"),
        max_leaves=12,
    )


GOALS = st.one_of(_sexpr(), st.text(max_size=60))
SENTENCES = st.one_of(
    st.lists(
        st.sampled_from(
            [
                "bring",
                "me",
                "the",
                "a",
                "put",
                "on",
                "juice",
                "cup",
                "red",
                "table",
                "two",
                "cups",
                "please",
                "set",
                "it",
                "and",
                "jüice",
                "–",
                "--",
                "DROP",
                "'",
                "2²",
                "ß",
                "水",
            ]
        ),
        max_size=9,
    ).map(" ".join),
    st.text(max_size=60),
)
SPARQL = st.one_of(
    st.builds(
        lambda sel, where, tail: f"SELECT {sel} WHERE {{ {where} }} {tail}",
        st.sampled_from(["?c", "*", "?x ?y", "(COUNT(*) AS ?n)", ""]),
        st.sampled_from(
            ["?c a owl:Class", "?x ?p ?y", "?x ?p ?y . ?y ?q ?z", "SERVICE <http://x> { ?a ?b ?c }", ""]
        ),
        st.sampled_from(["", "LIMIT 3", "LIMIT -1", "ORDER BY ?c", "}", "LOAD <file:///etc/passwd>"]),
    ),
    st.text(max_size=60),
)


@FUZZ
@given(goal=GOALS)
def test_fuzzed_goals_to_plan(used_home: Path, goal: str) -> None:
    before = _state(used_home)
    _check(used_home, ["plan", "--no-replace", "--goal", goal], before)


@FUZZ
@given(sentence=SENTENCES)
def test_fuzzed_sentences_to_parse_and_run(used_home: Path, no_robot: None, sentence: str) -> None:
    before = _state(used_home)
    _check(used_home, ["parse", sentence], before)
    _check(used_home, ["run", "--", sentence], before)


@FUZZ
@given(sparql=SPARQL)
def test_fuzzed_sparql_to_memory_query(used_home: Path, sparql: str) -> None:
    before = _state(used_home)
    _check(used_home, ["memory", "query", sparql, "--timeout", "5"], before)


ARGS = st.lists(
    st.sampled_from(
        [
            *NAMES,
            "grasp",
            "move",
            "place",
            "pour",
            "--seed",
            "-1",
            "nan",
            "1e400",
            "--before",
            "",
            "--json",
            "--timeout",
            "0",
            "--max-replans",
            "-3",
            "--planner",
            "nope",
            "--yes",
            "--no",
            "--inject",
            "bogus@0",
        ]
    ),
    max_size=7,
)


@FUZZ
@given(verb=st.sampled_from(["do", "plan", "run", "demo", "dump-domain", "parse"]), args=ARGS)
def test_fuzzed_argument_lists(used_home: Path, no_robot: None, verb: str, args: list[str]) -> None:
    before = _state(used_home)
    _check(used_home, [verb, *args], before)


@contextlib.contextmanager
def _file(tmp: Path, name: str, content: bytes) -> Iterator[Path]:
    path = tmp / name
    path.write_bytes(content)
    try:
        yield path
    finally:
        path.unlink(missing_ok=True)


GOAL_FILES = st.one_of(
    st.binary(max_size=200),
    st.builds(
        lambda goal, aff: f"goal: {goal!r}\naffordances: {aff}\n".encode(),
        GOALS,
        st.sampled_from(
            ["{}", "{juice: [drink]}", "{juice: drink}", "[1, 2]", "&a [*a]", "!!python/object:os.system ls"]
        ),
    ),
)


@FUZZ
@given(content=GOAL_FILES)
def test_fuzzed_goal_files(used_home: Path, tmp_path: Path, content: bytes) -> None:
    before = _state(used_home)
    with _file(tmp_path, "goal.yaml", content) as path:
        _check(used_home, ["plan", "--no-replace", "--goal-file", str(path)], before)


SCENARIOS = st.one_of(
    st.binary(max_size=200),
    st.builds(
        lambda extra: f"scenario: fuzz\nextends: dinner\n{extra}".encode(),
        st.sampled_from(
            [
                "world:\n  objects:\n    - {name: green_cup, class: nonsense}\n",
                "world:\n  furniture:\n    - {name: box, class: box, position: [0, 2.1], size: [1, 1, 1]}\n",
                "world:\n  objects:\n    - {name: twin, class: cup, on: sideboard, xy: [-0.3, 2.05]}\n",
                "remove:\n  objects: [nothing_here]\n",
                "description: &a [*a, *a]\n",
                "world: [1, 2, 3]\n",
                "beliefs:\n  time: .nan\n",
            ]
        ),
    ),
)


@FUZZ
@given(content=SCENARIOS)
def test_fuzzed_scenario_files(used_home: Path, tmp_path: Path, content: bytes) -> None:
    before = _state(used_home)
    with _file(tmp_path, "scenario.yaml", content) as path:
        _check(used_home, ["plan", "--scenario", str(path), "--goal", "(objectAt green_cup counter)"], before)
