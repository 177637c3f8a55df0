"""Mine common-sense object locations from the initial states of bddl's activity definitions.

The dissertation mined "OBJECT (be)? PREP LOCATION" from text corpora (Kaiser et al.,
2014). bddl ships about a thousand BEHAVIOR activities whose ``:init`` sections say
where things start out (``(inside milk__carton.n.01_1 electric_refrigerator.n.01_1)``),
which is the same kind of evidence, written by people, and available offline. This
module counts ``(object synset, relation, location synset)`` over every
``activity_definitions/*/problem0.bddl`` and writes the counts as a JSON table, mined once
and shipped in ``executive/replacement/data/``::

    python -m executive.replacement.common_sense_mining            # rewrite the shipped table
    python -m executive.replacement.common_sense_mining --out F    # somewhere else

Negated atoms (``(not (inside ...))``) are skipped; instance suffixes (``_1``) are
removed, so a synset is counted once per instance that starts there.
"""

from __future__ import annotations

import argparse
import json
import logging
import re
from collections import Counter
from collections.abc import Iterable, Sequence
from importlib import resources
from pathlib import Path

from executive.replacement.errors import ActivityFileError, CommonSenseTableError

__all__ = [
    "LOCATION_RELATIONS",
    "TABLE_PATH",
    "activity_files",
    "initial_state_atoms",
    "main",
    "mine",
    "read_table",
    "write_table",
]

logger = logging.getLogger(__name__)

#: bddl relations that say where an object is (``inroom`` names rooms, not places; skipped).
LOCATION_RELATIONS: tuple[str, ...] = ("ontop", "inside", "under", "nextto", "overlaid", "touching", "beside")

#: The shipped table.
TABLE_PATH = Path(__file__).parent / "data" / "common_sense_locations.json"
_TABLE_VERSION = 1

_TOKEN = re.compile(r"\(|\)|[^\s()]+")
_INSTANCE = re.compile(r"^(?P<synset>.+\.n\.\d+)_\d+$")


def activity_files(root: Path | None = None) -> list[Path]:
    """Every ``problem0.bddl`` under bddl's ``activity_definitions`` (or ``root``), sorted."""
    if root is None:
        root = Path(str(resources.files("bddl") / "activity_definitions"))
    return sorted(root.glob("*/problem0.bddl"))


def _parse(text: str) -> list[object]:
    """Nested lists of tokens; an unbalanced text raises :class:`ActivityFileError`."""
    stack: list[list[object]] = [[]]
    for tok in _TOKEN.findall(text):
        if tok == "(":
            stack.append([])
        elif tok == ")":
            if len(stack) == 1:
                raise ActivityFileError("unbalanced ')': a ')' closes no '('")
            done = stack.pop()
            stack[-1].append(done)
        elif not tok.startswith(";"):
            stack[-1].append(tok)
    if len(stack) != 1:
        raise ActivityFileError(f"unclosed '(': {len(stack) - 1} '(' never closed by a ')'")
    return stack[0]


def _synset(instance: str) -> str | None:
    m = _INSTANCE.match(instance.lstrip("?"))
    return m.group("synset") if m else None


def initial_state_atoms(
    text: str, relations: Sequence[str] = LOCATION_RELATIONS
) -> list[tuple[str, str, str]]:
    """``(object synset, relation, location synset)`` for each positive location atom of ``:init``."""
    out: list[tuple[str, str, str]] = []
    for top in _parse(text):
        if not isinstance(top, list):
            continue
        for section in top:
            if not (isinstance(section, list) and section and section[0] == ":init"):
                continue
            for atom in section[1:]:
                if not (isinstance(atom, list) and len(atom) == 3 and atom[0] in relations):
                    continue
                obj, loc = _synset(str(atom[1])), _synset(str(atom[2]))
                if obj and loc:
                    out.append((obj, str(atom[0]), loc))
    return out


def mine(files: Iterable[Path]) -> tuple[Counter[tuple[str, str, str]], int]:
    """Counts of ``(object, relation, location)`` over ``files``, and how many files were read."""
    counts: Counter[tuple[str, str, str]] = Counter()
    n = 0
    for path in files:
        try:
            atoms = initial_state_atoms(path.read_text(encoding="utf-8"))
        except ValueError as exc:
            logger.warning("skipping %s: %s", path, exc)
            continue
        counts.update(atoms)
        n += 1
    return counts, n


def write_table(counts: Counter[tuple[str, str, str]], files: int, path: Path = TABLE_PATH) -> None:
    """Write the table as JSON rows ``[object, relation, location, count]``, sorted."""
    rows = [[o, r, loc, c] for (o, r, loc), c in sorted(counts.items())]
    data = {
        "version": _TABLE_VERSION,
        "source": "bddl activity_definitions/*/problem0.bddl, :init section",
        "files": files,
        "relations": list(LOCATION_RELATIONS),
        "rows": rows,
    }
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(data, indent=0, separators=(",", ":")) + "\n", encoding="utf-8")


def read_table(path: Path = TABLE_PATH) -> Counter[tuple[str, str, str]]:
    """The counts of a table written by :func:`write_table`.

    Raises:
        CommonSenseTableError: missing file, not JSON, wrong version or malformed rows.
    """
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError) as exc:
        raise CommonSenseTableError(
            f"{path}: cannot read the common-sense location table ({exc}); "
            "regenerate it with 'python -m executive.replacement.common_sense_mining'"
        ) from exc
    if (
        not isinstance(data, dict)
        or data.get("version") != _TABLE_VERSION
        or not isinstance(data.get("rows"), list)
    ):
        raise CommonSenseTableError(f"{path}: expected version {_TABLE_VERSION} with a list of rows")
    counts: Counter[tuple[str, str, str]] = Counter()
    for i, row in enumerate(data["rows"]):
        if not (
            isinstance(row, list)
            and len(row) == 4
            and all(isinstance(x, str) for x in row[:3])
            and isinstance(row[3], int)
            and row[3] > 0
        ):
            raise CommonSenseTableError(
                f"{path}: rows[{i}] must be [object, relation, location, count > 0], got {row!r}"
            )
        counts[(row[0], row[1], row[2])] += row[3]
    return counts


def main(argv: list[str] | None = None) -> int:
    """Command line: mine bddl and write the table (default: the shipped file)."""
    parser = argparse.ArgumentParser(
        prog="python -m executive.replacement.common_sense_mining", description=__doc__.split("\n")[0]
    )
    parser.add_argument("--out", type=Path, default=TABLE_PATH, help="where to write the JSON table")
    parser.add_argument("--root", type=Path, default=None, help="bddl activity_definitions folder")
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    counts, n = mine(activity_files(args.root))
    write_table(counts, n, args.out)
    logger.info("%d (object, relation, location) triples from %d activities -> %s", len(counts), n, args.out)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
