"""Finished runs read back from their folders: cells, options, provenance, policies."""

from __future__ import annotations

import json
import sys
from collections.abc import Mapping
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import pydantic

from ttcbench._api.params import format_validation_error
from ttcbench._cell import Cell, CellKey, CellMeta, read_predictions, read_timings
from ttcbench._score.metrics import MetricsOptions
from ttcbench._score.policies import PolicyMaker
from ttcbench.errors import DataError, PluginError

__all__ = ["LoadedRun", "load_run", "recorded_policies"]


@dataclass
class LoadedRun:
    """A run folder's cells (with costs), ``run.json`` and the options it was scored with."""

    path: Path
    record: dict[str, Any]
    cells: dict[CellKey, Cell]
    options: MetricsOptions
    segmenters: list[str]
    models: list[str]


def _meta_reader(record: Mapping[str, Any]) -> Any:
    """Sequence metadata from ``run.json``: scenario and seed of each sequence."""
    known = {s["name"]: s for s in record.get("sequences", []) if isinstance(s, dict)}
    seeds = record.get("seeds", {})

    def meta_of(sequence: str, fps: float) -> CellMeta:
        info = known.get(sequence, {})
        seed = info.get("seed", seeds.get(sequence))
        return CellMeta(fps=fps, scenario=str(info.get("scenario", sequence)),
                        seed=int(seed) if seed is not None else None)

    return meta_of


def _read_record(path: Path) -> dict[str, Any]:
    try:
        record = json.loads(path.read_text())
    except (OSError, ValueError) as exc:
        raise DataError(f"cannot read '{path}': {exc}") from None
    if not isinstance(record, dict):
        raise DataError(f"'{path}' is not a run record (expected a JSON object)")
    return record


def load_run(out_dir: Path) -> LoadedRun:
    """Read a run folder (``predictions.csv``, ``timings.csv``, ``run.json``); exit 2 if broken."""
    preds = out_dir / "predictions.csv"
    if not preds.is_file():
        raise DataError(f"no predictions.csv in '{out_dir}'")
    run_json = out_dir / "run.json"
    record = _read_record(run_json) if run_json.is_file() else {}
    cells: dict[CellKey, Cell] = read_predictions(preds, _meta_reader(record))
    if not cells:
        raise DataError(f"'{preds}' holds no predictions")
    timings = out_dir / "timings.csv"
    if timings.is_file():
        costs = read_timings(timings)
        cells = {k: replace(c, costs=costs.get(k)) for k, c in cells.items()}
    try:
        options = MetricsOptions.model_validate(record.get("metrics", {}))
    except pydantic.ValidationError as exc:
        raise DataError(f"{run_json}: metrics: "
                        f"{format_validation_error(exc, MetricsOptions)}") from None
    segs = [s["label"] for s in record.get("segmenters", [])]
    models = [m["label"] for m in record.get("models", [])]
    return LoadedRun(out_dir, record, cells, options,
                     segs or list(dict.fromkeys(k.segmenter for k in cells)),
                     models or list(dict.fromkeys(k.model for k in cells)))


def recorded_failures(record: Mapping[str, Any]) -> dict[tuple[str, str], str]:
    """The leaderboard status of each segmenter x model whose cells failed in the run.

    ``run.json``'s ``failed`` entries (``segmenter``, ``model``, ``status``); malformed
    entries are skipped.
    """
    out: dict[tuple[str, str], str] = {}
    for entry in record.get("failed", []) or []:
        if isinstance(entry, dict) and all(isinstance(entry.get(k), str)
                                           for k in ("segmenter", "model", "status")):
            out[(entry["segmenter"], entry["model"])] = entry["status"]
    return out


def recorded_policies(record: Mapping[str, Any]) -> list[tuple[str, PolicyMaker]]:
    """The run's policies, rebuilt from ``run.json`` with the installed plugins."""
    entries = [p for p in record.get("policies", []) if isinstance(p, dict)]
    if not entries:
        return []
    from ttcbench._api.host import load_plugins
    from ttcbench._run.resolve import plugin_spec
    from ttcbench.errors import ConfigError

    host = load_plugins()
    out: list[tuple[str, PolicyMaker]] = []
    for i, entry in enumerate(entries):
        label = str(entry.get("label", entry.get("plugin")))
        try:
            spec = plugin_spec(host, "policy", str(entry.get("plugin")),
                               dict(entry.get("params") or {}), f"run.json: policies[{i}]",
                               label=label)
        except (ConfigError, PluginError) as exc:
            print(f"ttcbench: warning: policy '{label}' left out: {exc}", file=sys.stderr)
            continue
        out.append((label, spec.build))
    return out
