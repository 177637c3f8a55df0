"""The fuzz bench: its own arguments (the suite it runs is tests/executive/test_fuzz_cli.py)."""

from __future__ import annotations

import pytest


def test_the_fuzz_bench_refuses_a_bad_example_count() -> None:
    from bench.fuzz_bench import main

    with pytest.raises(SystemExit) as info:
        main(["--examples", "0"])
    assert info.value.code == 2
