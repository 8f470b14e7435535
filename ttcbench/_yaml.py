"""One guarded YAML loader for every YAML the tool reads: configs, registries, camera files.

The safe loader (no Python tags), refusing what would hang the tool or flood the terminal:
a document that aliases expand to more than ``MAX_NODES`` values (an alias bomb), nesting
too deep for the parser, a duplicate key; every error is one line of at most ``MAX_LINE``
characters that names the file (and line and column where YAML knows them).
"""

from __future__ import annotations

from typing import Any

import yaml

from ttcbench.errors import TTCBenchError

__all__ = ["MAX_LINE", "MAX_NODES", "clip", "load_yaml"]

#: a document expanding (through YAML aliases) to more values than this is refused
MAX_NODES = 1_000_000
#: error lines are cut to this many characters
MAX_LINE = 300


def clip(text: str, limit: int = MAX_LINE) -> str:
    """``text`` on one line, cut to ``limit`` characters (an error is one readable line)."""
    one = " ".join(str(text).split())
    return one if len(one) <= limit else one[: limit - 3] + "..."


class _StrictLoader(yaml.SafeLoader):
    """The safe loader, refusing duplicate keys (a second ``models:`` silently won before)."""

    error: type[TTCBenchError] = TTCBenchError

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict[Any, Any]:
        seen: set[Any] = set()
        for key_node, _ in node.value:
            if key_node.tag == "tag:yaml.org,2002:merge":
                continue
            key = self.construct_object(key_node, deep=deep)
            if isinstance(key, (str, int, float, bool)) and key in seen:
                mark = key_node.start_mark
                raise self.error(f"{mark.name}:{mark.line + 1}:{mark.column + 1}: duplicate key "
                                 f"{clip(repr(key), 80)} (each key may appear once in a "
                                 "mapping)")
            if isinstance(key, (str, int, float, bool)):
                seen.add(key)
        return super().construct_mapping(node, deep=deep)


def _expanded_size(node: yaml.Node, memo: dict[int, int]) -> int:
    """Nodes of the document once every alias is expanded (counted on the shared graph)."""
    if id(node) in memo:
        return memo[id(node)]
    memo[id(node)] = 1  # a recursive alias counts once instead of looping
    total = 1
    if isinstance(node, yaml.SequenceNode):
        total += sum(_expanded_size(n, memo) for n in node.value)
    elif isinstance(node, yaml.MappingNode):
        total += sum(_expanded_size(k, memo) + _expanded_size(v, memo) for k, v in node.value)
    memo[id(node)] = min(total, MAX_NODES + 1)
    return memo[id(node)]


def load_yaml(text: str, name: str, error: type[TTCBenchError]) -> Any:
    """The document in ``text`` (None when empty); a problem raises ``error`` naming ``name``."""
    loader: _StrictLoader | None = None
    try:
        loader = type("_Loader", (_StrictLoader,), {"error": error})(text)
        loader.name = name
        node = loader.get_single_node()
        if node is not None and _expanded_size(node, {}) > MAX_NODES:
            raise error(f"{name}: the document expands to more than {MAX_NODES} values "
                        "through YAML aliases; refusing it")
        return None if node is None else loader.construct_document(node)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        where = f"{name}:{mark.line + 1}:{mark.column + 1}" if mark else name
        raise error(f"{where}: YAML syntax error: {clip(exc.problem or str(exc))}") from None
    except yaml.YAMLError as exc:
        raise error(f"{name}: YAML error: {clip(str(exc))}") from None
    except RecursionError:
        raise error(f"{name}: the document is nested too deeply") from None
    finally:
        if loader is not None:
            loader.dispose()
