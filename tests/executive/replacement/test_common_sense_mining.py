"""Mining bddl's initial states: the parser, and that the shipped table matches a re-mine."""

from __future__ import annotations

from collections import Counter
from pathlib import Path

import pytest

from executive.replacement import CommonSenseTableError
from executive.replacement.common_sense_mining import (
    TABLE_PATH,
    activity_files,
    initial_state_atoms,
    mine,
    read_table,
    write_table,
)
from executive.replacement.errors import ActivityFileError

PROBLEM = """
(define (problem demo-0)
    (:domain omnigibson)
    (:objects milk__carton.n.01_1 milk__carton.n.01_2 - milk__carton.n.01
              electric_refrigerator.n.01_1 - electric_refrigerator.n.01 floor.n.01_1 - floor.n.01)
    (:init
        (inside milk__carton.n.01_1 electric_refrigerator.n.01_1)
        (inside milk__carton.n.01_2 electric_refrigerator.n.01_1)
        (not (ontop milk__carton.n.01_1 floor.n.01_1))
        (inroom floor.n.01_1 kitchen)
        (ontop electric_refrigerator.n.01_1 floor.n.01_1))
    (:goal (and (ontop ?milk__carton.n.01_1 ?floor.n.01_1)))
)
"""


def test_initial_state_atoms_counts_instances_and_skips_negations_and_goals() -> None:
    atoms = initial_state_atoms(PROBLEM)
    assert Counter(atoms) == Counter(
        {
            ("milk__carton.n.01", "inside", "electric_refrigerator.n.01"): 2,
            ("electric_refrigerator.n.01", "ontop", "floor.n.01"): 1,
        }
    )


def test_unbalanced_file_is_skipped(tmp_path: Path) -> None:
    (tmp_path / "a").mkdir()
    (tmp_path / "a" / "problem0.bddl").write_text(PROBLEM)
    (tmp_path / "b").mkdir()
    (tmp_path / "b" / "problem0.bddl").write_text("(define (problem x) (:init (ontop a.n.01_1 b.n.01_1)")
    counts, n = mine(activity_files(tmp_path))
    assert n == 1 and sum(counts.values()) == 3


@pytest.mark.parametrize(
    ("text", "says"),
    [
        ("(a (b c)", r"unclosed '\(': 1 '\(' never closed"),
        ("(a b))", r"unbalanced '\)': a '\)' closes no '\('"),
    ],
)
def test_unbalanced_text_names_the_parenthesis(text: str, says: str) -> None:
    with pytest.raises(ActivityFileError, match=says):
        initial_state_atoms(text)


def test_shipped_table_equals_a_fresh_mine_of_bddl() -> None:
    files = activity_files()
    assert len(files) > 900
    shipped = read_table()
    few, _ = mine(files[:25])
    assert few and all(shipped[k] >= v for k, v in few.items())
    everything, _ = mine(files)
    assert everything == shipped


def test_table_round_trip_and_damaged_table(tmp_path: Path) -> None:
    counts = Counter({("a.n.01", "ontop", "b.n.01"): 3})
    path = tmp_path / "t.json"
    write_table(counts, 1, path)
    assert read_table(path) == counts
    path.write_text('{"version": 1, "rows": [["a.n.01", "ontop", "b.n.01", 0]]}')
    with pytest.raises(CommonSenseTableError, match=r"rows\[0\]"):
        read_table(path)
    with pytest.raises(CommonSenseTableError, match="regenerate"):
        read_table(tmp_path / "missing.json")
    assert TABLE_PATH.is_file()
