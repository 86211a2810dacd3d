"""YAML reading for every user file and ``--set`` value: ``yaml.safe_load`` with YAML 1.2
numbers, so ``1e-3`` and ``1e30`` are floats as users write them (YAML 1.1, PyYAML's default,
reads a float only with a dot: ``1.0e-3``), and bounded, since the files come from elsewhere:

- a document expands to at most :data:`MAX_NODES` nodes, aliases counted each time they are
  used (a "billion laughs" alias bomb is refused after composing its few nodes), and nests at
  most :data:`MAX_DEPTH` deep (no RecursionError); a recursive alias is refused;
- a key given twice in one mapping is refused (PyYAML keeps the last one silently);
- :func:`load_yaml_file` reads UTF-8 only and turns every problem into one line naming the file.

Each refusal is a :class:`YamlLimitError`, a ``yaml.YAMLError`` whose text is one line.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import yaml
from yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode

from gps_sumo.errors import ConfigError

MAX_NODES = 100_000
MAX_DEPTH = 64
MAX_FILE_BYTES = 16 * 2**20
_MERGE_TAG = "tag:yaml.org,2002:merge"


class YamlLimitError(yaml.MarkedYAMLError):
    """A document refused by the bounds above; ``str()`` is one line (``line L, column C: ...``)."""

    def __str__(self) -> str:
        mark = self.problem_mark
        where = f"line {mark.line + 1}, column {mark.column + 1}: " if mark is not None else ""
        return f"{where}{self.problem}"


class NumberLoader(yaml.SafeLoader):
    """``yaml.SafeLoader`` whose implicit floats follow YAML 1.2 (``1e-3``, ``-2E+5``, ``.5``)."""


NumberLoader.yaml_implicit_resolvers = {
    k: [(tag, regex) for tag, regex in v if tag != "tag:yaml.org,2002:float"]
    for k, v in yaml.SafeLoader.yaml_implicit_resolvers.items()
}
NumberLoader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"""^(?:[-+]?(?:[0-9][0-9_]*)\.[0-9_]*(?:[eE][-+]?[0-9]+)?
                    |[-+]?(?:[0-9][0-9_]*)(?:[eE][-+]?[0-9]+)
                    |[-+]?\.[0-9_]+(?:[eE][-+]?[0-9]+)?
                    |[-+]?\.(?:inf|Inf|INF)
                    |\.(?:nan|NaN|NAN))$""", re.X),
    list("-+0123456789."),
)


def _children(node: Node) -> list[Node]:
    if isinstance(node, MappingNode):
        return [n for pair in node.value for n in pair]
    if isinstance(node, SequenceNode):
        return list(node.value)
    return []


def _check_expansion(root: Node) -> None:
    """YamlLimitError unless the node graph (aliases share nodes) expands to at most MAX_NODES
    nodes, MAX_DEPTH deep, without a cycle; iterative, linear in the graph's size."""
    done: dict[int, tuple[int, int]] = {}  # id -> (expanded nodes, height)
    open_: set[int] = set()
    stack: list[tuple[Node, bool]] = [(root, False)]
    while stack:
        node, finished = stack.pop()
        key = id(node)
        if finished:
            open_.discard(key)
            kids = [done[id(k)] for k in _children(node)]
            size = 1 + sum(k[0] for k in kids)
            height = 1 + max((k[1] for k in kids), default=0)
            if size > MAX_NODES:
                raise YamlLimitError(problem=f"expands to more than {MAX_NODES} nodes "
                                     "(aliases counted each time they are used)",
                                     problem_mark=node.start_mark)
            if height > MAX_DEPTH:
                raise YamlLimitError(problem=f"nests deeper than {MAX_DEPTH} levels "
                                     "(aliases included)", problem_mark=node.start_mark)
            done[key] = (size, height)
            continue
        if key in done:
            continue
        open_.add(key)
        stack.append((node, True))
        for kid in _children(node):
            if id(kid) in open_:
                raise YamlLimitError(problem="recursive alias (a node that contains itself)",
                                     problem_mark=kid.start_mark)
            if id(kid) not in done:
                stack.append((kid, False))


class BoundedLoader(NumberLoader):
    """NumberLoader with the bounds of this module (expansion, depth, duplicate keys)."""

    def __init__(self, stream: Any) -> None:
        super().__init__(stream)
        self._depth = 0

    def compose_node(self, parent: Node | None, index: Any) -> Node:
        """As PyYAML's, refusing nesting deeper than MAX_DEPTH before Python's stack runs out."""
        self._depth += 1
        try:
            if self._depth > MAX_DEPTH:
                raise YamlLimitError(problem=f"nests deeper than {MAX_DEPTH} levels",
                                     problem_mark=self.peek_event().start_mark)
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1

    def compose_document(self) -> Node:
        """The document's node graph, checked by :func:`_check_expansion`."""
        node = super().compose_document()
        _check_expansion(node)
        return node

    def construct_mapping(self, node: MappingNode, deep: bool = False) -> dict[Any, Any]:
        """As PyYAML's, refusing a key given twice (keys merged in by ``<<`` may be overridden)."""
        seen: set[Any] = set()
        for key_node, _ in node.value:
            if key_node.tag == _MERGE_TAG or not isinstance(key_node, ScalarNode):
                continue
            key = self.construct_object(key_node)
            if key in seen:
                raise YamlLimitError(problem=f"duplicate key {key!r}",
                                     problem_mark=key_node.start_mark)
            seen.add(key)
        return super().construct_mapping(node, deep)


def load_yaml(text: str | bytes) -> Any:
    """``text`` parsed like ``yaml.safe_load``, with YAML 1.2 floats, within this module's bounds
    (raises ``yaml.YAMLError``; a refusal is a one-line :class:`YamlLimitError`)."""
    return yaml.load(text, Loader=BoundedLoader)


def yaml_problem(exc: yaml.YAMLError) -> str:
    """One line for a YAML error: ``line L, column C: what is wrong``."""
    if isinstance(exc, YamlLimitError):
        return str(exc)
    mark = getattr(exc, "problem_mark", None)
    where = f"line {mark.line + 1}, column {mark.column + 1}: " if mark is not None else ""
    problem = getattr(exc, "problem", None) or (str(exc).splitlines() or ["invalid"])[0]
    return f"{where}{problem}"


def read_utf8(path: Path, error: type[Exception] = ConfigError) -> str:
    """The text of ``path``; ``error("<path>: ...")`` if it is unreadable, over MAX_FILE_BYTES
    or not UTF-8."""
    path = Path(path)
    try:
        with open(path, "rb") as f:
            data = f.read(MAX_FILE_BYTES + 1)
    except OSError as exc:
        raise error(f"{path}: cannot read ({exc.strerror or exc})") from None
    if len(data) > MAX_FILE_BYTES:
        raise error(f"{path}: larger than {MAX_FILE_BYTES // 2**20} MiB")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise error(f"{path}: not UTF-8 text (byte 0x{data[exc.start]:02x} at offset "
                    f"{exc.start})") from None


def load_yaml_file(path: Path, error: type[Exception] = ConfigError) -> Any:
    """The YAML document in ``path`` (None if empty); ``error("<path>: ...")``, one line, if it
    cannot be read, is not UTF-8, is not valid YAML or breaks this module's bounds."""
    text = read_utf8(path, error)
    try:
        return load_yaml(text)
    except yaml.YAMLError as exc:
        raise error(f"{path}: invalid YAML ({yaml_problem(exc)})") from None
