"""Command-line edits of a run configuration: ``--set key=value`` and ``--sequences`` & co.

``--set`` edits the YAML document before it is validated, so an override meets the same checks
(and error messages) as the file: ``metrics.lead_s=[1, 2]``, ``run.cell_timeout_s=30``,
``sequences.red-cylinder.synthetic.frames=60``, ``models.imm.p_switch=0.05``. A path walks
mappings by key and lists by index or, for lists of named items, by name: a sequence's
``name``, a plugin entry's plugin name (when it is listed once). The value is YAML
(``[1, 2]``, ``true``, ``0.5``, ``red``).

``--sequences``, ``--segmenters``, ``--models`` keep the configured items whose name or label
matches one of the shell patterns (``fnmatch``: ``'inverse-kalman*'``, ``'*-s1'``). The
recorded configuration (``run.json``, the folder's fingerprint) is the one that ran: the
entries not selected are dropped from it, so ``--resume`` and ``compare`` see the subset.
"""

from __future__ import annotations

import copy
import fnmatch
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any

from ttcbench._api.suggest import did_you_mean
from ttcbench._yaml import clip, load_yaml
from ttcbench.errors import ConfigError

__all__ = ["PLUGIN_LISTS", "Selection", "add_plugins", "apply_overrides", "parse_addition",
           "select"]


@dataclass(frozen=True)
class Selection:
    """Shell patterns per list; an empty tuple keeps every item.

    The last ``added_segmenters`` segmenters and ``added_models`` models (the ones added on
    the command line, ``--add-models``) are kept whatever the patterns say.
    """

    sequences: tuple[str, ...] = ()
    segmenters: tuple[str, ...] = ()
    models: tuple[str, ...] = ()
    added_segmenters: int = 0
    added_models: int = 0


def apply_overrides(data: Any, overrides: Sequence[str]) -> Any:
    """``data`` with every ``KEY.PATH=VALUE`` of ``overrides`` set (a copy; errors name it)."""
    if not overrides:
        return data
    if not isinstance(data, dict):
        raise ConfigError("--set: the config is not a mapping")
    out = copy.deepcopy(data)
    for item in overrides:
        key, sep, text = item.partition("=")
        if not sep or not key.strip():
            raise ConfigError(f"--set '{item}': expected KEY.PATH=VALUE")
        value = load_yaml(text, f"--set '{item}'", ConfigError)
        _assign(out, key.strip().split("."), value, item)
    return out


def parse_addition(text: str, flag: str) -> dict[str, Any]:
    """``NAME[:KEY=VALUE,...]`` (values in YAML) as a config's plugin entry ``{NAME: {...}}``.

    Commas inside brackets, braces or quotes belong to the value (``window=[1, 2]``).
    """
    name, _, rest = text.partition(":")
    name = name.strip()
    if not name:
        raise ConfigError(f"{flag} {_quoted(text)}: expected NAME or NAME:KEY=VALUE,...")
    params: dict[str, Any] = {}
    for pair in _split_commas(rest) if rest.strip() else []:
        key, sep, value = pair.partition("=")
        if not sep or not key.strip():
            raise ConfigError(f"{flag} {_quoted(text)}: '{pair.strip()}' is not KEY=VALUE")
        params[key.strip()] = load_yaml(value, f"{flag} {_quoted(text)}", ConfigError)
    return {name: params}


def _split_commas(text: str) -> list[str]:
    parts, depth, quote, start = [], 0, "", 0
    for i, ch in enumerate(text):
        if quote:
            quote = "" if ch == quote else quote
        elif ch in "'\"":
            quote = ch
        elif ch in "[{":
            depth += 1
        elif ch in "]}":
            depth -= 1
        elif ch == "," and depth == 0:
            parts.append(text[start:i])
            start = i + 1
    return [*parts, text[start:]]


def add_plugins(data: Any, kind: str, entries: Sequence[dict[str, Any]]) -> Any:
    """``data`` with ``entries`` appended to its ``kind`` list (``models``, ``segmenters``).

    How a plugin joins a shipped suite from the command line (``--add-models``): the suite's
    own entries, figures and sequences stay as they are.
    """
    if not entries:
        return data
    if not isinstance(data, dict):
        raise ConfigError(f"--add-{kind}: the config is not a mapping")
    out = copy.deepcopy(data)
    listed = out.get(kind)
    if listed is not None and not isinstance(listed, list):
        raise ConfigError(f"--add-{kind}: the config's '{kind}' is not a list")
    out[kind] = [*(listed or []), *copy.deepcopy(list(entries))]
    return out


def _assign(node: Any, path: list[str], value: Any, item: str) -> None:
    for depth, part in enumerate(path):
        where = ".".join(path[:depth]) or "the config"
        last = depth == len(path) - 1
        if isinstance(node, dict):
            if last:
                node[part] = value
                return
            if part not in node or not isinstance(node[part], (dict, list)):
                if part in node:
                    raise ConfigError(f"--set '{item}': {where}.{part} is a value, not a "
                                      "section")
                node[part] = {}
            node = node[part]
        elif isinstance(node, list):
            i = _index(node, part, where, item)
            if last and depth == 1 and path[0] in PLUGIN_LISTS:
                node[i] = _entry_with(node[i], value, f"{path[0]}[{i}]", item)
                return
            if last:
                node[i] = value
                return
            if isinstance(node[i], str):  # a plugin named without parameters: give it some
                node[i] = {node[i]: {}}
            node = node[i]
            plugins = depth == 1 and path[0] in PLUGIN_LISTS
            if plugins and isinstance(node, dict) and len(node) == 1:
                (plugin, params), = node.items()  # {plugin: params}: walk into the params
                if params is None:
                    node[plugin] = params = {}
                if path[depth + 1] != plugin:
                    node = params
        else:
            raise ConfigError(f"--set '{item}': {where} is a value, not a section")


#: the config's lists of plugin entries (``NAME`` or ``{NAME: {params}}``)
PLUGIN_LISTS = ("segmenters", "models", "policies")


def _entry_with(entry: Any, value: Any, where: str, item: str) -> Any:
    """A plugin entry given new parameters; a value that would replace the plugin is refused.

    ``models.scalar-kalman={process_std: 2}`` made a plugin named ``process_std`` and
    ``models.-1=NAME`` silently replaced the last model: a mapping is merged into the entry's
    parameters, anything else is refused with what to write instead.
    """
    plugin = _item_name(entry)
    if isinstance(value, dict) and plugin is not None:
        params = entry.get(plugin) if isinstance(entry, dict) else None
        return {plugin: {**(params if isinstance(params, dict) else {}), **value}}
    raise ConfigError(f"--set '{item}' would replace {where} ('{plugin}') with "
                      f"{clip(repr(value), 60)}: give its parameters as a mapping "
                      f"({where.split('[')[0]}.{plugin}={{KEY: VALUE}}) or one of them "
                      f"({where.split('[')[0]}.{plugin}.KEY=VALUE); add a plugin with "
                      f"--add-{where.split('[')[0]} NAME; to replace one, edit the config")


def _index(items: list[Any], part: str, where: str, item: str) -> int:
    """The position of ``part`` in a list: an index, a sequence name, a plugin's name."""
    if part.lstrip("-").isdigit():
        i = int(part)
        if not -len(items) <= i < len(items):
            raise ConfigError(f"--set '{item}': {where} has {len(items)} items (got index {i})")
        return i
    names = [_item_name(x) for x in items]
    hits = [i for i, n in enumerate(names) if n == part]
    if len(hits) == 1:
        return hits[0]
    known = [n for n in names if n]
    if hits:
        raise ConfigError(f"--set '{item}': '{part}' is listed {len(hits)} times in {where}; "
                          "use its index")
    raise ConfigError(f"--set '{item}': no item '{part}' in {where} (items: "
                      f"{', '.join(known) or 'none named'}){did_you_mean(part, known)}")


def _item_name(x: Any) -> str | None:
    if isinstance(x, str):
        return x
    if isinstance(x, dict):
        if isinstance(x.get("name"), str):
            return str(x["name"])
        if len(x) == 1:
            return str(next(iter(x)))
    return None


def select(config: Any, selection: Selection) -> Any:
    """``config`` (a :class:`RunConfig`) keeping only the items the patterns match."""
    if not (selection.sequences or selection.segmenters or selection.models):
        return config
    sequences = _keep("--sequences", [s.name for s in config.sequences], selection.sequences)
    segmenters = _keep("--segmenters", [s.label for s in config.segmenters],
                       selection.segmenters, selection.added_segmenters)
    models = _keep("--models", [m.label for m in config.models], selection.models,
                   selection.added_models)
    raw = copy.deepcopy(config.raw)
    raw["segmenters"] = [e for e, k in zip(raw["segmenters"], segmenters, strict=True) if k]
    raw["models"] = [e for e, k in zip(raw["models"], models, strict=True) if k]
    raw["sequences"] = _raw_sequences(raw["sequences"], config.sequences, sequences)
    kept = [m.label for m, k in zip(config.models, models, strict=True) if k]
    kept_segs = [s.label for s, k in zip(config.segmenters, segmenters, strict=True) if k]
    figures = [f for f in config.output.filter_figures
               if f.segmenter in kept_segs and f.model in kept]
    return replace(
        config, raw=raw, output=config.output.model_copy(update={"filter_figures": figures}),
        sequences=[s for s, k in zip(config.sequences, sequences, strict=True) if k],
        segmenters=[s for s, k in zip(config.segmenters, segmenters, strict=True) if k],
        models=[m for m, k in zip(config.models, models, strict=True) if k])


def _keep(flag: str, names: list[str], patterns: tuple[str, ...], added: int = 0
          ) -> list[bool]:
    if not patterns:
        return [True] * len(names)
    for p in patterns:
        if not any(fnmatch.fnmatchcase(n, p) for n in names):
            raise ConfigError(f"{flag} {_quoted(p)} matches none of: {', '.join(names)}"
                              f"{did_you_mean(p, names)}")
    first_added = len(names) - added
    return [k >= first_added or any(fnmatch.fnmatchcase(n, p) for p in patterns)
            for k, n in enumerate(names)]


def _quoted(text: str) -> str:
    """``text`` in quotes, with control characters escaped (an error stays one line)."""
    return "'" + text.encode("unicode_escape").decode("ascii").replace("'", "\\'") + "'"


def _raw_sequences(entries: list[Any], specs: list[Any], keep: list[bool]) -> list[Any]:
    """The sequence entries that still have a selected sequence (seed lists cut to those)."""
    out = []
    for i, entry in enumerate(entries):
        mine = [(s, k) for s, k in zip(specs, keep, strict=True) if s.entry == i]
        if not any(k for _, k in mine):
            continue
        if isinstance(entry, dict) and entry.get("seeds") is not None:
            entry = {**entry, "seeds": [s.meta.seed for s, k in mine if k]}
        out.append(entry)
    return out
