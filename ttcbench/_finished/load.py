"""Finished runs read back from their folders: cells, options, provenance, policies."""

from __future__ import annotations

import sys
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path

import pydantic

from ttcbench._api.params import format_validation_error
from ttcbench._cell import Cell, CellKey, CellMeta, read_predictions, read_timings
from ttcbench._cell.parquet import read_predictions_parquet
from ttcbench._record import RunRecord, read_record
from ttcbench._score.metrics import MetricsOptions
from ttcbench._score.policies import PolicyMaker
from ttcbench.errors import DataError, PluginError

__all__ = ["PREDICTION_FILES", "LoadedRun", "load_run", "missing_predictions_hint",
           "predictions_file", "recorded_policies"]


@dataclass
class LoadedRun:
    """A run folder's cells (with costs), ``run.json`` and the options it was scored with."""

    path: Path
    record: RunRecord
    cells: dict[CellKey, Cell]
    options: MetricsOptions
    segmenters: list[str]
    models: list[str]


def _meta_reader(record: RunRecord) -> Callable[[str, float], CellMeta]:
    """Sequence metadata from ``run.json``: scenario and seed of each sequence."""

    def meta_of(sequence: str, fps: float) -> CellMeta:
        info = record.sequence(sequence)
        seed = info.seed if info is not None else record.seeds.get(sequence)
        return CellMeta(fps=fps, scenario=info.scenario if info is not None else sequence,
                        seed=seed, split=info.split if info is not None else "test")

    return meta_of


def missing_predictions_hint(out_dir: Path) -> str:
    """How to get the predictions of a run folder that has the tables but not them."""
    try:
        name = read_record(out_dir / "run.json").name if (out_dir / "run.json").is_file() \
            else None
    except DataError:
        name = None
    if not name:
        return ""
    return (f": the run's tables are there but not its per-frame predictions (the reference "
            f"run of a large suite does not commit them); write them with: ttcbench run "
            f"{name} --out {out_dir}")


#: the files a run's per-frame predictions are read from, the first found
PREDICTION_FILES = ("predictions.parquet", "predictions.csv")


def predictions_file(out_dir: Path) -> Path:
    """The run's predictions (Parquet, else CSV); one line naming the folder if neither."""
    for name in PREDICTION_FILES:
        if (out_dir / name).is_file():
            return out_dir / name
    raise DataError(f"no predictions.parquet or predictions.csv in '{out_dir}'"
                    f"{missing_predictions_hint(out_dir)}")


def load_run(out_dir: Path) -> LoadedRun:
    """Read a run folder (its predictions, costs and ``run.json``); exit 2 if broken.

    The predictions are ``predictions.parquet`` (costs inside) or, from a run that has no
    Parquet file, ``predictions.csv`` with ``timings.csv``. A folder without ``run.json``
    (predictions alone) is read with the default options.
    """
    preds = predictions_file(out_dir)
    run_json = out_dir / "run.json"
    if run_json.is_file():
        record = read_record(run_json)
    else:
        record = RunRecord(name=out_dir.name, ranked_by=MetricsOptions().rank_by)
    if preds.suffix == ".parquet":
        cells, costs = read_predictions_parquet(preds, _meta_reader(record))
    else:
        cells = read_predictions(preds, _meta_reader(record))
        timings = out_dir / "timings.csv"
        costs = read_timings(timings) if timings.is_file() else {}
    if not cells:
        raise DataError(f"'{preds}' holds no predictions")
    if costs:
        cells = {k: replace(c, costs=costs.get(k)) for k, c in cells.items()}
    try:
        options = MetricsOptions.model_validate(record.metrics)
    except pydantic.ValidationError as exc:
        raise DataError(f"{run_json}: metrics: "
                        f"{format_validation_error(exc, MetricsOptions)}") from None
    segs = [s.label for s in record.segmenters]
    models = [m.label for m in record.models]
    return LoadedRun(out_dir, record, cells, options,
                     segs or list(dict.fromkeys(k.segmenter for k in cells)),
                     models or list(dict.fromkeys(k.model for k in cells)))


def recorded_policies(record: RunRecord) -> list[tuple[str, PolicyMaker]]:
    """The run's policies, rebuilt from ``run.json`` with the installed plugins."""
    entries = record.policies
    if not entries:
        return []
    from ttcbench._api.host import load_plugins
    from ttcbench._run.resolve import plugin_spec
    from ttcbench.errors import ConfigError

    host = load_plugins()
    out: list[tuple[str, PolicyMaker]] = []
    for i, entry in enumerate(entries):
        label = entry.label
        try:
            spec = plugin_spec(host, "policy", entry.plugin or label, dict(entry.params),
                               f"run.json: policies[{i}]", label=label)
        except (ConfigError, PluginError) as exc:
            print(f"ttcbench: warning: policy '{label}' left out: {exc}", file=sys.stderr)
            continue
        out.append((label, spec.build))
    return out
