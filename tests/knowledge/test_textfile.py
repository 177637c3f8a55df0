"""Reading a person's text files: UTF-8, bounded size, YAML bounded once expanded."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

import knowledge.textfile as textfile
from knowledge.textfile import MAX_YAML_NODES, TextFileError, load_yaml_bounded, read_user_text


def test_the_reader_imports_nothing_of_taskexec_but_the_root_error() -> None:
    """The statechart engine may use it only because of this."""
    tree = ast.parse(Path(textfile.__file__).read_text(encoding="utf-8"))
    modules = {n.module for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)}
    assert {
        m for m in modules if m and m.split(".")[0] in ("knowledge", "domains", "skills", "sim", "executive")
    } == {"knowledge.errors"}


@settings(max_examples=80, deadline=None)
@given(st.binary(max_size=200))
def test_any_bytes_are_read_as_utf8_or_refused_with_the_offset(
    tmp_path_factory: pytest.TempPathFactory, data: bytes
) -> None:
    path = tmp_path_factory.mktemp("text") / "f.yaml"
    path.write_bytes(data)
    try:
        text = read_user_text(path)
    except TextFileError as exc:
        assert "not UTF-8 text" in exc.reason and "offset" in exc.reason
    else:
        assert text == data.decode("utf-8-sig")


def test_size_folders_and_missing_files_are_named(tmp_path: Path) -> None:
    big = tmp_path / "big.yaml"
    big.write_bytes(b"x" * 11)
    with pytest.raises(TextFileError, match="larger than 10 bytes"):
        read_user_text(big, max_bytes=10)
    with pytest.raises(TextFileError, match="is a directory"):
        read_user_text(tmp_path)
    with pytest.raises(TextFileError, match="cannot read"):
        read_user_text(tmp_path / "missing.yaml")


def test_yaml_is_built_only_when_small_once_expanded() -> None:
    lines = ["a0: &a0 [x, x, x, x, x, x, x, x, x, x]"]
    lines += [f"a{i}: &a{i} [{', '.join([f'*a{i - 1}'] * 10)}]" for i in range(1, 7)]
    data, problem = load_yaml_bounded(yaml.SafeLoader("\n".join(lines)))  # 10^7 nodes expanded
    assert data is None and problem is not None and str(MAX_YAML_NODES) in problem
    small = "\n".join(lines[:3])  # 1,000 expanded: fine, and built as safe_load builds it
    assert load_yaml_bounded(yaml.SafeLoader(small)) == (yaml.safe_load(small), None)
