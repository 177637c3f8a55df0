"""Safe YAML loading that rejects duplicate keys.

PyYAML keeps the last of two equal keys without a word, so a class listed twice in a
data file would silently lose its first model. Data files of the prior knowledge are
read with :func:`safe_load_unique`, which raises ``yaml.YAMLError`` with the line instead.
"""

from __future__ import annotations

from typing import Any

import yaml

__all__ = ["describe_yaml_error", "safe_load_unique"]


class _UniqueKeyLoader(yaml.SafeLoader):
    """SafeLoader whose mappings refuse a key that occurs twice."""


def _construct_mapping(loader: _UniqueKeyLoader, node: yaml.MappingNode) -> dict[Any, Any]:
    seen: set[Any] = set()
    for key_node, _value in node.value:
        key = loader.construct_object(key_node, deep=True)
        if key in seen:
            raise yaml.constructor.ConstructorError(
                "while reading a mapping",
                node.start_mark,
                f"found duplicate key {key!r}",
                key_node.start_mark,
            )
        seen.add(key)
    return loader.construct_mapping(node, deep=True)


_UniqueKeyLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)


def safe_load_unique(text: str) -> Any:
    """Parse YAML like ``yaml.safe_load`` but raise ``yaml.YAMLError`` on duplicate keys."""
    return yaml.load(text, Loader=_UniqueKeyLoader)


def describe_yaml_error(exc: yaml.YAMLError) -> str:
    """One line for a YAML error: the problem and its line (1-based) where known."""
    if isinstance(exc, yaml.MarkedYAMLError) and exc.problem_mark is not None:
        return f"{exc.problem} (line {exc.problem_mark.line + 1}, column {exc.problem_mark.column + 1})"
    return " ".join(str(exc).split())
