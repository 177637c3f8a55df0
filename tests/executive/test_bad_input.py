"""Bad input on the command line: one line naming it and status 2, never a traceback, and
no short input that exhausts the machine; a failure inside taskexec is status 1."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from executive.cli import main

GOAL = "(objectAt green_cup counter)"


def _alias_bomb(first_line: str) -> str:
    """YAML whose last value is 10^9 nodes once its aliases are expanded (90 aliases)."""
    lines = [first_line, "a0: &a0 [x, x, x, x, x, x, x, x, x, x]"]
    lines += [f"a{i}: &a{i} [{', '.join([f'*a{i - 1}'] * 10)}]" for i in range(1, 10)]
    return "\n".join([*lines, "description: *a9", ""])


def _error_line(capsys: pytest.CaptureFixture[str], verb: str) -> str:
    """The one error line on stderr (argparse's usage lines may precede it); no traceback."""
    err = capsys.readouterr().err
    assert "Traceback" not in err, err
    lines = [line for line in err.splitlines() if line.startswith(f"taskexec {verb}") and ": error: " in line]
    assert len(lines) == 1, err
    return lines[0]


@pytest.mark.parametrize(
    ("goal", "says"),
    [
        ("(not " * 500 + GOAL + ")" * 500, "nested deeper than 64 levels"),
        ("(at-least 99999999999 (?c - cup) (objectAt ?c counter))", "counts at most 100 things"),
        ("(at-least ²  (?c - cup) (objectAt ?c counter))", "positive whole number"),
        ("(and " + GOAL * 5000 + ")", "a goal may have at most 100000"),
    ],
)
def test_a_goal_the_parser_refuses_is_one_line(
    goal: str, says: str, memory_home: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["plan", "--no-replace", "--memory", str(memory_home), "--goal", goal]) == 2
    assert says in _error_line(capsys, "plan")


def test_a_goal_false_in_every_state_is_unsolvable_with_its_reason(
    memory_home: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """(or) is PDDL's false: unified-planning raised an internal error on it, with a stack."""
    goal = f"(and {GOAL} (or))"
    assert main(["plan", "--memory", str(memory_home), "--goal", goal]) == 1
    out = capsys.readouterr()
    assert "Traceback" not in out.err + out.out
    assert "status: unsolvable" in out.out and "is false whatever the world is" in out.out


def test_a_count_far_beyond_memory_is_refused_before_guessing(
    memory_home: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """(at-least 100 ...) with three cups known made 97 hypothetical cups and ran for minutes."""
    goal = "(at-least 100 (?c - cup) (objectAt ?c counter))"
    assert main(["plan", "--memory", str(memory_home), "--goal", goal]) == 2
    assert "memory knows 3" in _error_line(capsys, "plan")


@pytest.mark.parametrize(
    ("name", "content", "says"),
    [
        ("binary.pddl", b"\xff\xfe(objectAt", "not UTF-8 text (byte 0xff at offset 0)"),
        ("latin1.yaml", b"goal: '(objectAt caf\xe9 counter)'\n", "not UTF-8 text (byte 0xe9"),
        ("bomb.yaml", _alias_bomb(f"goal: '{GOAL}'").encode(), "more than 200000 YAML nodes"),
        ("deep.yaml", ("goal: " + "[" * 5000 + "]" * 5000 + "\n").encode(), "goal file"),
    ],
)
def test_a_goal_file_that_cannot_be_read_is_one_line(
    name: str,
    content: bytes,
    says: str,
    tmp_path: Path,
    memory_home: Path,
    capsys: pytest.CaptureFixture[str],
) -> None:
    path = tmp_path / name
    path.write_bytes(content)
    assert main(["plan", "--memory", str(memory_home), "--goal-file", str(path)]) == 2
    line = _error_line(capsys, "plan")
    assert says in line and str(path) in line


@pytest.mark.parametrize(
    ("content", "says"),
    [
        (b"scenario: x\ndescription: caf\xe9\n", "not UTF-8 text (byte 0xe9 at offset 28)"),
        (_alias_bomb("scenario: bomb").encode(), "more than 200000 YAML nodes"),
    ],
)
def test_a_scenario_file_that_cannot_be_read_is_one_line(
    content: bytes, says: str, tmp_path: Path, memory_home: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "scenario.yaml"
    path.write_bytes(content)
    assert main(["memory", "show", "--memory", str(memory_home), "--scenario", str(path)]) == 2
    assert says in _error_line(capsys, "memory")


def test_a_folder_as_scenario_is_called_a_folder(
    tmp_path: Path, memory_home: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["memory", "show", "--memory", str(memory_home), "--scenario", str(tmp_path)]) == 2
    assert "is a directory" in _error_line(capsys, "memory")


@pytest.mark.parametrize(
    ("args", "says"),
    [
        (["run", "--goal", GOAL, "--seed", "-1"], "argument --seed: -1 is outside"),
        (["do", "move", "robot", "sideboard", "counter", "--seed", "2**40"], "not a whole number"),
        (["sim", "render", "--out", "x", "--seed", "99999999999"], "is outside 0..4294967295"),
        (["do", "move", "robot", "sideboard", "counter", "--before", ""], "an empty step"),
        (["do", "move", "robot", "sideboard", "counter", "--before", "grasp 'x"], "No closing quotation"),
        (["plan", "--goal", GOAL, "--timeout", "nan"], "not a finite number of seconds"),
        (["plan", "--goal", GOAL, "--timeout", "-3"], "not a finite number of seconds"),
    ],
)
def test_a_bad_argument_is_refused_before_anything_runs(
    args: list[str], says: str, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(args) == 2
    assert says in _error_line(capsys, args[0])


def test_outputs_that_cannot_be_written_are_refused_before_any_work(
    tmp_path: Path, memory_home: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    a_file = tmp_path / "a-file"
    a_file.write_text("keep me", encoding="utf-8")
    memory = ["--memory", str(memory_home)]
    cases = [
        (["run", *memory, "--goal", GOAL, "--out", str(a_file)], "is a file, not a folder"),
        (["demo", *memory, "--out", str(a_file)], "is a file, not a folder"),
        (["sim", "render", "--out", str(a_file)], "is a file, not a folder"),
        (["dump-domain", *memory, "--out", str(a_file)], "is a file, not a folder"),
        (["memory", "export", *memory, "--out", str(tmp_path)], "is a directory; give a file name"),
        (["memory", "export", *memory, "--out", str(a_file / "x.ttl")], "is a file, not a folder"),
        (["statechart", "render", "GraspObject", "--out", str(tmp_path)], "is a directory"),
    ]
    for args, says in cases:
        verb = args[0]
        assert main(args) == 2, args
        assert says in _error_line(capsys, verb), args
    assert a_file.read_text(encoding="utf-8") == "keep me"


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only folders")
def test_an_unwritable_output_folder_is_refused(
    tmp_path: Path, memory_home: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    locked = tmp_path / "locked"
    locked.mkdir()
    locked.chmod(0o500)
    try:
        assert main(["memory", "export", "--memory", str(memory_home), "--out", str(locked / "m.ttl")]) == 2
        assert "not writable" in _error_line(capsys, "memory")
    finally:
        locked.chmod(0o700)


def test_a_failure_inside_taskexec_is_status_1_and_one_line(
    memory_home: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """Not the user's fault: status 1, the exception's type named, the stack only with -v."""
    import domains.planning

    def broken(*_args: object, **_kw: object) -> None:
        raise ZeroDivisionError("a bug")

    monkeypatch.setattr(domains.planning, "plan_goal", broken)
    args = ["plan", "--no-replace", "--memory", str(memory_home), "--goal", GOAL]
    assert main(args) == 1
    err = capsys.readouterr().err
    assert "Traceback" not in err
    assert (
        err.strip() == "taskexec plan: internal error: ZeroDivisionError: a bug (run with -v for the stack)"
    )
    assert main([*args, "-v"]) == 1
    assert "Traceback" in capsys.readouterr().err


def test_version_is_printed_and_exits_0(capsys: pytest.CaptureFixture[str]) -> None:
    from importlib.metadata import version

    assert main(["--version"]) == 0
    assert capsys.readouterr().out.strip() == f"taskexec {version('taskexec')}"


@pytest.mark.parametrize(
    ("sparql", "extra", "says"),
    [
        ("SELECT ?s WHERE { SERVICE <http://example.org/sparql> { ?s ?p ?o } }", [], "SERVICE is refused"),
        ("SELECT ?s WHERE { SERVICE <file:///etc/passwd> { ?s ?p ?o } }", [], "SERVICE is refused"),
        ("LOAD <file:///etc/passwd>", [], "SPARQL query failed"),
        ("SELECT * WHERE { ?a ?b ?c }", ["--max-rows", "5"], "more than 5 result rows"),
        (
            "SELECT * WHERE { ?a ?b ?c . ?d ?e ?f . ?g ?h ?i FILTER(?a = <x:nothing>) }",
            ["--timeout", "0.5"],
            "ran past 0.5 s and was stopped",
        ),
    ],
)
def test_a_query_reads_memory_only_and_within_limits(
    sparql: str, extra: list[str], says: str, memory_home: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A three-way cross join ran without end, and SERVICE fetched http and file URLs."""
    assert main(["memory", "query", "--memory", str(memory_home), sparql, *extra]) == 2
    assert says in _error_line(capsys, "memory")


def test_a_memory_folder_that_cannot_be_one_is_named(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """These were tracebacks (FileExistsError, FileNotFoundError); an empty --memory made the
    databases in the current folder."""
    a_file = tmp_path / "a-file"
    a_file.write_text("", encoding="utf-8")
    assert main(["memory", "show", "--memory", str(a_file)]) == 2
    assert "is a file, not a memory folder" in _error_line(capsys, "memory")
    assert main(["memory", "show", "--memory", str(a_file / "below")]) == 2
    assert "cannot create the memory folder" in _error_line(capsys, "memory")
    monkeypatch.chdir(tmp_path)
    assert main(["memory", "show", "--memory", ""]) == 2
    assert "argument --memory: empty" in _error_line(capsys, "memory")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a-file"]  # nothing made here
    monkeypatch.setenv("TASKEXEC_HOME", str(a_file))
    assert main(["memory", "show"]) == 2
    assert _error_line(capsys, "memory").endswith(f"TASKEXEC_HOME {a_file}: is a file, not a memory folder")


def test_svg_without_graphviz_writes_nothing_and_says_so(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """It wrote DOT text into the .svg file and exited 0. Graphviz is hidden from the lookup
    here (installed or not: the Debian package graphviz)."""
    import shutil

    real_which = shutil.which
    monkeypatch.setattr(
        shutil, "which", lambda name, *a, **kw: None if name == "dot" else real_which(name, *a, **kw)
    )
    out = tmp_path / "chart.svg"
    assert main(["statechart", "render", "GraspObject", "--format", "svg", "--out", str(out)]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "SVG needs Graphviz's dot program" in err[0]
    assert not out.exists()


def test_with_json_an_error_is_a_json_object_on_stdout_too(
    memory_home: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    import json

    assert (
        main(["plan", "--json", "--memory", str(memory_home), "--goal", "(objectAt green_cupx counter)"]) == 2
    )
    out = capsys.readouterr()
    body = json.loads(out.out)
    assert body["success"] is False and body["status"] == 2 and body["error"]["kind"] == "input"
    assert "green_cupx" in body["error"]["message"]
    assert "green_cupx" in out.err  # the one line on stderr as without --json


@pytest.mark.parametrize(
    ("sentence", "goal"),
    [
        ("bring me the jüice", "(inHand juice human_hand)"),
        ("bring me the JUİCE", "(inHand juice human_hand)"),
    ],
)
def test_accented_letters_do_not_split_words(
    sentence: str, goal: str, memory_home: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """ "jüice" was read as "j" and "ice", and the robot planned to hand over ice."""
    assert main(["parse", "--memory", str(memory_home), sentence]) == 0
    out = capsys.readouterr().out
    assert f"goal: {goal}" in out and "not certain" not in out


def test_other_scripts_stay_words_and_uncertainty_points_at_what_there_is(
    memory_home: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    main(["parse", "--memory", str(memory_home), "bring me the чай"])
    out = capsys.readouterr().out
    assert "'чай'" in out  # one word, as written
    assert "see questions" not in out or "question:" in out  # no pointer at questions never asked


@pytest.mark.parametrize("flag", ["--help", "--version"])
def test_help_and_version_import_no_verbs_dependencies(flag: str) -> None:
    """`taskexec --help` took 1.2-1.9 s: the verbs' modules imported unified-planning (for the
    planner names), the replacement manager and the memory at registration."""
    import subprocess
    import sys

    code = (
        "import sys\n"
        "from executive.cli import main\n"
        f"try:\n    main([{flag!r}])\nexcept SystemExit:\n    pass\n"
        "heavy = ('unified_planning', 'mujoco', 'owlready2', 'rdflib', 'lark', 'skills.statechart')\n"
        "print([m for m in heavy if m in sys.modules])\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip().splitlines()[-1] == "[]", out


def test_the_statechart_verb_offers_the_renderer_s_formats() -> None:
    from executive.commands.statechart import FORMATS
    from skills.statechart.render import FORMATS as RENDERED

    assert FORMATS == RENDERED


def test_parsing_a_sentence_imports_no_planner() -> None:
    """`taskexec parse` took 2 s on a first call: the goal language's package imported
    unified-planning and its planners on the way."""
    import subprocess
    import sys

    code = (
        "import sys\n"
        "import domains.goal.ast, domains.goal.parser, executive.language\n"
        "print([m for m in ('unified_planning', 'mujoco', 'scipy') if m in sys.modules])\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip().splitlines()[-1] == "[]", out
