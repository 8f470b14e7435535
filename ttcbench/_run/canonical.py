"""A config document as plain data: what ``run.json`` records and reads back unchanged.

YAML gives more than JSON holds: sets (``!!set``, in hash order), bytes (``!!binary``),
timestamps, keys that are not strings, recursive aliases (``&a [*a]``) and strings that are
not Unicode (a lone surrogate such as U+D800). Each would fail or change after all the cells
have run, when the record and the tables are written; :func:`canonical` refuses them (or
writes a timestamp as its ISO text) with one line naming the key, before any work.
Non-finite numbers are kept as values: the record writes them as ``NaN`` / ``Infinity``.
"""

from __future__ import annotations

import datetime as dt
from typing import Any

from ttcbench._yaml import clip
from ttcbench.errors import ConfigError

__all__ = ["canonical"]


def canonical(value: Any, where: str = "") -> Any:
    """``value`` as JSON-representable data (a copy); :class:`ConfigError` naming the key."""
    return _walk(value, where, set())


def _at(where: str, key: object) -> str:
    return f"{where}.{key}" if where else str(key)


def _walk(value: Any, where: str, open_ids: set[int]) -> Any:
    if isinstance(value, (dict, list, tuple)):
        if id(value) in open_ids:
            raise ConfigError(f"{where or 'the config'}: a recursive YAML alias (a value that "
                              "contains itself)")
        open_ids.add(id(value))
        try:
            if isinstance(value, dict):
                return {_key(k, where): _walk(v, _at(where, k), open_ids)
                        for k, v in value.items()}
            return [_walk(v, f"{where}[{i}]", open_ids) for i, v in enumerate(value)]
        finally:
            open_ids.discard(id(value))
    return _scalar(value, where)


def _key(key: Any, where: str) -> str:
    if not isinstance(key, str):
        raise ConfigError(f"{where or 'the config'}: key {clip(repr(key), 60)} is a "
                          f"{type(key).__name__}; keys must be strings (quote it)")
    return _text(key, where)


def _scalar(value: Any, where: str) -> Any:
    if value is None or isinstance(value, (bool, int, float)):
        return value
    if isinstance(value, str):
        return _text(value, where)
    if isinstance(value, (dt.date, dt.datetime)):
        return value.isoformat()  # what JSON can hold of a YAML timestamp
    if isinstance(value, (set, frozenset)):
        raise ConfigError(f"{where}: a set (!!set) has no order; write a list")
    if isinstance(value, (bytes, bytearray)):
        raise ConfigError(f"{where}: binary data (!!binary) is not a config value")
    raise ConfigError(f"{where}: a {type(value).__name__} is not a config value")


def _text(text: str, where: str) -> str:
    try:
        text.encode("utf-8")
    except UnicodeEncodeError as exc:
        raise ConfigError(f"{where}: {clip(repr(text), 60)} is not Unicode text ({exc.reason} "
                          f"at character {exc.start})") from None
    return text
