"""The dumped domain.pddl / problem.pddl parse in Fast Downward's translator, in ``pddl``, and in UP."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

from domains.generate import build_model, inputs_from_memory, to_up
from domains.pddl import dump, problem_to_pddl
from tests.domains.cases import SET_TABLE

GOALS = {
    "ground": "(objectAt salad_bowl sideboard)",
    "quantified": SET_TABLE,
    "negated": "(forall (?d - door) (not (open ?d)))",
    "counting": "(at-least 2 (?p - plate) (objectAt ?p dining_table))",
}


def _dump(memory: Any, goal: str, out: Path, costs: bool = False) -> tuple[Path, Path, Any]:
    generated = to_up(build_model(inputs_from_memory(memory), goal), costs=costs)
    d, p = dump(generated, out)
    return d, p, generated


def translate(domain: Path, problem: Path, cwd: Path) -> subprocess.CompletedProcess[str]:
    """Fast Downward's translator on the two files, in its own process and directory."""
    return subprocess.run(
        [
            sys.executable,
            "-m",
            "fast_downward.translate",
            str(domain),
            str(problem),
            "--sas-file",
            str(cwd / "output.sas"),
        ],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=120,
    )


@pytest.mark.parametrize("kind", sorted(GOALS))
def test_dump_parses_in_fast_downward_translator(dinner_memory: Any, tmp_path: Path, kind: str) -> None:
    d, p, _ = _dump(dinner_memory, GOALS[kind], tmp_path / "pddl")
    run = translate(d, p, tmp_path)
    assert run.returncode == 0, run.stdout[-2000:] + run.stderr[-2000:]
    assert (tmp_path / "output.sas").stat().st_size > 0


def test_dump_with_costs_parses_in_fast_downward_translator(hypothesis_memory: Any, tmp_path: Path) -> None:
    d, p, _ = _dump(hypothesis_memory, SET_TABLE, tmp_path / "pddl", costs=True)
    assert ":action-costs" in d.read_text() and "(:metric minimize (total-cost))" in p.read_text()
    run = translate(d, p, tmp_path)
    assert run.returncode == 0, run.stderr[-2000:]


def parse_problem_with_pddl(path: Path) -> Any:
    """``pddl``'s problem parser, with the problem's own ``:requirements`` applied to its goal.

    pddl 0.5 checks goal features against an empty requirement set (its problem parser
    never hands ``:requirements`` to the goal's transformer) and has no rule for typed
    variables in goals; this subclass passes the requirements on, and the goal is dumped
    with its quantifiers expanded (``ground_goal=True``).
    """
    from pddl.parser.problem import ProblemParser, ProblemTransformer

    class Transformer(ProblemTransformer):  # type: ignore[misc]
        def requirements(self, args: Any) -> Any:
            self._domain_transformer.requirements(args)
            return super().requirements(args)

    class Parser(ProblemParser):  # type: ignore[misc]
        transformer_cls = Transformer

    return Parser()(path.read_text())


@pytest.mark.parametrize("kind", sorted(GOALS))
def test_dump_parses_in_the_pddl_package(dinner_memory: Any, tmp_path: Path, kind: str) -> None:
    import pddl

    generated = to_up(build_model(inputs_from_memory(dinner_memory), GOALS[kind]))
    # pddl 0.5's problem parser reads no quantified goals: the goal is written with its
    # quantifiers expanded over the objects (the same goal; Fast Downward parses both forms)
    d, p = dump(generated, tmp_path, ground_goal=True)
    domain = pddl.parse_domain(d)
    problem = pddl.parse_problem(p) if kind == "ground" else parse_problem_with_pddl(p)
    assert {a.name for a in domain.actions} == {a.name for a in generated.problem.actions}
    assert {o.name for o in problem.objects} == {o.name for o in generated.problem.all_objects}


def test_ground_goal_dump_means_the_same_goal(dinner_memory: Any, tmp_path: Path) -> None:
    generated = to_up(build_model(inputs_from_memory(dinner_memory), SET_TABLE))
    d, p = dump(generated, tmp_path / "g", ground_goal=True)
    goal = p.read_text().split("(:goal", 1)[1]
    assert "forall" not in goal and "exists" not in goal and "placesetting_2" in goal
    assert translate(d, p, tmp_path).returncode == 0


def test_up_reads_the_dump_back_equal(dinner_memory: Any, tmp_path: Path) -> None:
    from unified_planning.io import PDDLReader

    d, p, generated = _dump(dinner_memory, SET_TABLE, tmp_path)
    back = PDDLReader().parse_problem(str(d), str(p))
    original = generated.problem
    # PDDL is case-insensitive and UP's reader lowercases names
    assert {a.name for a in back.actions} == {a.name for a in original.actions}
    assert {o.name for o in back.all_objects} == {o.name for o in original.all_objects}
    assert {f.name for f in back.fluents} == {f.name.lower() for f in original.fluents}

    def true_atoms(problem: Any) -> set[str]:
        return {str(f).lower() for f, v in problem.explicit_initial_values.items() if v.is_true()}

    assert true_atoms(back) == true_atoms(original)
    for a in original.actions:
        b = back.action(a.name)
        assert [x.name for x in b.parameters] == [x.name for x in a.parameters]
        assert len(b.effects) == len(a.effects)


def test_requirements_name_what_is_used(dinner_memory: Any) -> None:
    generated = to_up(build_model(inputs_from_memory(dinner_memory), GOALS["counting"]))
    text = problem_to_pddl(generated)
    req = text.domain.split("(:requirements", 1)[1].split(")", 1)[0]
    for r in (
        ":typing",
        ":negative-preconditions",
        ":disjunctive-preconditions",
        ":universal-preconditions",
        ":existential-preconditions",
        ":equality",
    ):
        assert r in req
    assert ":action-costs" not in req and ":conditional-effects" not in req
    plain = problem_to_pddl(to_up(build_model(inputs_from_memory(dinner_memory), GOALS["ground"])))
    assert ":equality" not in plain.domain.split("(:requirements", 1)[1].split(")", 1)[0]


def test_dump_domain_command_writes_both_files(
    dinner_memory: Any, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from executive.cli import main

    out = tmp_path / "dump"
    code = main(
        ["dump-domain", "--goal", GOALS["ground"], "--out", str(out), "--memory", str(dinner_memory.home)]
    )
    assert code == 0
    assert "(:action grasp" in (out / "domain.pddl").read_text()
    assert "(objectAt salad_bowl sideboard)" in (out / "problem.pddl").read_text()
