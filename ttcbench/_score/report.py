"""Writing a run's tables and plots, and ``ttcbench report DIR``, which rebuilds them.

The leaderboard, per-sequence table and plots are derived from the per-frame cells alone, so
they can be rebuilt from ``predictions.csv`` (plus ``timings.csv`` for costs and ``run.json``
for the metric options and the order of segmenters and models).
"""

from __future__ import annotations

import json
import re
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ttcbench._files import (
    PREDICTION_COLUMNS,
    TIMING_COLUMNS,
    Timing,
    atomic_write_text,
    fmt,
    prediction_rows,
    read_predictions,
    read_timings,
    timing_rows,
    timings_of,
    write_csv,
)
from ttcbench._run.config import MetricsOptions
from ttcbench._score.leaderboard import build_leaderboard, build_per_sequence, write_tables
from ttcbench.errors import DataError

__all__ = ["SHORT_SEQUENCE_FRAMES", "forecasts_markdown", "rebuild", "scenarios_markdown",
           "write_results"]

Cells = Mapping[tuple[str, str, str], Mapping[str, NDArray[np.float64]]]


def write_results(out_dir: Path, cells: Cells, options: MetricsOptions,
                  segmenters: Sequence[str], models: Sequence[str], *, plots: str = "all",
                  failed: Mapping[tuple[str, str], str] | None = None,
                  timings: Mapping[tuple[str, str, str], Timing] | None = None,
                  ) -> list[dict[str, Any]]:
    """Write predictions, timings, leaderboard, per-sequence table and plots.

    Without ``timings`` they are computed from the cells' per-frame costs and written to
    ``timings.csv``; given (``ttcbench report``), they are used as read and never rewritten,
    so costs do not drift by re-averaging averages.
    """
    # lossless, so that `ttcbench report` recomputes exactly the same tables
    write_csv(out_dir / "predictions.csv", PREDICTION_COLUMNS, prediction_rows(cells),
              digits=None)
    if timings is None and cells and all("seg_us" in c for c in cells.values()):
        timings = timings_of(cells)
        write_csv(out_dir / "timings.csv", TIMING_COLUMNS, timing_rows(timings), digits=None)
    if timings is not None:
        # score the costs from the per-cell means, exactly as `ttcbench report` reads them
        cells = _with_costs({k: dict(v) for k, v in cells.items()}, timings)
    board = build_leaderboard(cells, options, segmenters, models, failed)
    per_sequence = build_per_sequence(cells, options)
    write_tables(out_dir, board, per_sequence)
    scenarios = scenarios_markdown(per_sequence)
    if scenarios:
        atomic_write_text(out_dir / "scenarios.md", scenarios)
    short = forecasts_markdown(cells)
    if short:
        atomic_write_text(out_dir / "forecasts.md", short)
    if plots != "none":
        from ttcbench._score.plots import plot_run

        plot_run(out_dir, cells, board, options.rank_by, per_sequence=plots == "all")
    return board


#: sequences up to this length get a frame-by-frame table of collision forecasts
SHORT_SEQUENCE_FRAMES = 60


def forecasts_markdown(cells: Cells) -> str:
    """Frame-by-frame collision-frame forecasts of every model on the short sequences."""
    parts = []
    for seq, seg in dict.fromkeys((s, g) for s, g, _ in cells):
        mine = {m: c for (s, g, m), c in cells.items() if s == seq and g == seg}
        first = next(iter(mine.values()))
        if len(first["frame"]) > SHORT_SEQUENCE_FRAMES:
            continue
        truth = first["collision_frame_true"]
        known = truth[np.isfinite(truth)]
        head = f"### {seq} / {seg}: forecast collision frame"
        if known.size:
            head += f" (true: {fmt(float(known[0]))})"
        lines = [head, "", "| frame | " + " | ".join(mine) + " |",
                 "|---|" + "---|" * len(mine)]
        for k, frame in enumerate(first["frame"]):
            vals = [fmt(round(float(c["collision_frame_pred"][k]), 2)) or "-"
                    for c in mine.values()]
            lines.append(f"| {int(frame)} | " + " | ".join(vals) + " |")
        parts.append("\n".join(lines) + "\n")
    return "\n".join(parts)


_SEED_SUFFIX = re.compile(r"-s\d+$")


def scenarios_markdown(per_sequence: Sequence[Mapping[str, Any]]) -> str:
    """A table per scenario: sequences that differ only by their ``-s<seed>`` suffix.

    For every segmenter x model: the median RTE over the seeds, and the false alarms and missed
    warnings summed over them.
    """
    if not any(_SEED_SUFFIX.search(str(r["sequence"])) for r in per_sequence):
        return ""
    pairs = list(dict.fromkeys((r["segmenter"], r["model"]) for r in per_sequence))
    groups: dict[str, dict[tuple[str, str], list[Mapping[str, Any]]]] = {}
    for r in per_sequence:
        scen = _SEED_SUFFIX.sub("", str(r["sequence"]))
        groups.setdefault(scen, {}).setdefault((r["segmenter"], r["model"]), []).append(r)
    head = "| scenario | seeds | " + " | ".join(f"{g} / {m}" for g, m in pairs) + " |"
    lines = ["Median RTE over the seeds; [false alarms, missed warnings] when not zero.", "",
             head, "|---|---|" + "---|" * len(pairs)]
    for scen, by_pair in groups.items():
        cells = []
        for pair in pairs:
            rows = by_pair.get(pair, [])
            rte = np.array([float(r["rte_median"]) for r in rows], float)
            text = fmt(round(float(np.nanmedian(rte)), 3)) if np.isfinite(rte).any() else "-"
            fa = sum(int(r["false_alarms"]) for r in rows)
            missed = sum(int(r["missed_warnings"]) for r in rows)
            cells.append(text + (f" [{fa}, {missed}]" if fa or missed else ""))
        n = max(len(v) for v in by_pair.values())
        lines.append(f"| {scen} | {n} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def _with_costs(cells: dict[tuple[str, str, str], dict[str, NDArray[np.float64]]],
                timings: Mapping[tuple[str, str, str], Timing]) -> Cells:
    for key, (n_seg, seg_us, n_model, model_us) in timings.items():
        if key in cells:
            cells[key]["seg_us"] = np.full(n_seg, seg_us)
            cells[key]["model_us"] = np.full(n_model, model_us)
    return cells


def rebuild(out_dir: Path, *, plots: str | None = None) -> list[dict[str, Any]]:
    """Rebuild the tables and plots of ``out_dir`` from its predictions.

    ``plots`` is ``all``, ``summary`` or ``none``; by default the run's own setting.
    """
    preds = out_dir / "predictions.csv"
    if not preds.is_file():
        raise DataError(f"no predictions.csv in '{out_dir}'")
    cells = read_predictions(preds)
    if not cells:
        raise DataError(f"'{preds}' holds no predictions")
    timings_csv = out_dir / "timings.csv"
    timings = read_timings(timings_csv) if timings_csv.is_file() else None
    options, segs, models = MetricsOptions(), [], []
    run_json = out_dir / "run.json"
    if run_json.is_file():
        record = json.loads(run_json.read_text())
        options = MetricsOptions.model_validate(record.get("metrics", {}))
        if plots is None:
            plots = record.get("config", {}).get("output", {}).get("plots", "all")
        segs = [s["label"] for s in record.get("segmenters", [])]
        models = [m["label"] for m in record.get("models", [])]
    segs = segs or list(dict.fromkeys(g for _, g, _ in cells))
    models = models or list(dict.fromkeys(m for _, _, m in cells))
    return write_results(out_dir, cells, options, segs, models, plots=plots or "all",
                         timings=timings)
