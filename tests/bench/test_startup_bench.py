"""The start-up bench measures what it names and reports each target."""

from __future__ import annotations

import pytest


@pytest.mark.slow
def test_one_run_of_the_start_up_bench_reports_every_command(capsys: pytest.CaptureFixture[str]) -> None:
    from bench.startup_bench import main

    assert main(["--runs", "1", "--no-write"]) == 0
    out = capsys.readouterr().out
    rows = {line.split("|")[1].strip(): line for line in out.splitlines() if line.startswith("| `")}
    assert set(rows) == {
        "`python -c pass`",
        "`taskexec --help`",
        "`taskexec --version`",
        "`taskexec parse`",
        "`taskexec parse, new folder`",
    }, rows
    for name in ("`taskexec --help`", "`taskexec parse`"):
        cells = [c.strip() for c in rows[name].split("|")[1:-1]]
        assert float(cells[1]) > 0 and cells[2] == "1" and ("met" in cells[4]), cells


def test_a_bad_run_count_is_refused() -> None:
    from bench.startup_bench import main

    with pytest.raises(SystemExit) as info:
        main(["--runs", "0"])
    assert info.value.code == 2
