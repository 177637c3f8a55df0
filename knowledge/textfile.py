"""Reading a text file a person gave (a goal, a scenario, a chart): UTF-8 only, bounded in size.

Every loader of such files reads through :func:`read_user_text` and turns a
:class:`TextFileError` into its own error naming the file, so that bytes of another
encoding, a binary file or a huge one give one line, not a decoding traceback or an
exhausted machine.
"""

from __future__ import annotations

from pathlib import Path

import yaml

from knowledge.errors import KnowledgeError

__all__ = [
    "MAX_TEXT_BYTES",
    "MAX_YAML_NODES",
    "TextFileError",
    "load_yaml_bounded",
    "read_user_text",
    "yaml_node_problem",
]

#: [bytes] the largest text file taskexec reads from a person: the shipped dinner scenario
#: is 8 kB, a statechart 20 kB
MAX_TEXT_BYTES = 1_000_000


#: the most nodes a YAML document may stand for once its aliases (``*name``) are expanded:
#: aliases of aliases ten levels deep made a 2 kB scenario expand to 2.3 GB; the shipped
#: dinner scenario has 1,500
MAX_YAML_NODES = 200_000


class TextFileError(KnowledgeError):
    """A file that cannot be read as a person's text; ``reason`` says why, without the file's name."""

    def __init__(self, path: Path, reason: str) -> None:
        self.path = path
        self.reason = reason
        super().__init__(f"{path}: {reason}")


def read_user_text(path: str | Path, *, max_bytes: int = MAX_TEXT_BYTES) -> str:
    """The text of ``path``, decoded as UTF-8 (a leading byte-order mark is dropped).

    Raises:
        TextFileError: the file cannot be opened, is not a regular file, is larger than
            ``max_bytes``, or is not UTF-8 text (the first bad byte and its offset named).
    """
    p = Path(path)
    try:
        with p.open("rb") as f:
            data = f.read(max_bytes + 1)
    except IsADirectoryError:
        raise TextFileError(p, "is a directory, not a file") from None
    except OSError as exc:
        raise TextFileError(p, f"cannot read: {exc.strerror or exc}") from None
    if len(data) > max_bytes:
        raise TextFileError(p, f"is larger than {max_bytes} bytes; taskexec reads text files up to that size")
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise TextFileError(
            p, f"is not UTF-8 text (byte 0x{data[exc.start]:02x} at offset {exc.start}); save it as UTF-8"
        ) from None


def yaml_node_problem(node: yaml.Node) -> str | None:
    """Why a composed YAML document is too large to build, counting each alias as the copy
    it becomes (shared nodes are counted once per use, memoized: linear in the document)."""
    sizes: dict[int, int] = {}

    def size(n: yaml.Node) -> int:
        known = sizes.get(id(n))
        if known is not None:
            return known
        sizes[id(n)] = 1  # a node inside itself (a recursive alias) counts once
        total = 1
        if isinstance(n, yaml.MappingNode):
            total += sum(size(k) + size(v) for k, v in n.value)
        elif isinstance(n, yaml.SequenceNode):
            total += sum(size(v) for v in n.value)
        total = min(total, MAX_YAML_NODES + 1)
        sizes[id(n)] = total
        return total

    if size(node) > MAX_YAML_NODES:
        return f"stands for more than {MAX_YAML_NODES} YAML nodes once its aliases are expanded"
    return None


def load_yaml_bounded(loader: yaml.SafeLoader) -> tuple[object, str | None]:
    """Compose the single document of ``loader``, check its expanded size, then construct it.

    Returns ``(data, None)``, or ``(None, why)`` when the document is too large (nothing is
    constructed then). YAML errors propagate; the loader is disposed of.
    """
    try:
        node = loader.get_single_node()
        if node is None:
            return None, None
        problem = yaml_node_problem(node)
        if problem is not None:
            return None, problem
        return loader.construct_document(node), None
    finally:
        loader.dispose()
