"""The benchmark runner: every sequence x segmenter x model, scored and written out.

Each sequence is segmented once per segmenter and the measurement series is reused by every
model. The outputs (see :mod:`ttcbench.outputs`) are written atomically at the end.
"""

from __future__ import annotations

import platform
import subprocess
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from importlib import metadata
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from . import __version__
from .config import RunConfig
from .leaderboard import build_leaderboard, write_leaderboard
from .outputs import PREDICTION_COLUMNS, write_csv, write_json
from .pipeline import (
    build_model,
    build_segmenter,
    run_model,
    segment_sequence,
    truth_columns,
)

__all__ = ["RunResult", "run"]

Cell = dict[str, NDArray[np.float64]]
CellKey = tuple[str, str, str]


@dataclass
class RunResult:
    """What a run produced: per-cell columns, the ranked leaderboard, timings."""

    out_dir: Path
    cells: dict[CellKey, Cell]
    leaderboard: list[dict[str, Any]]
    timings: dict[str, float] = field(default_factory=dict)


def _cell_columns(series: Any, res: Any, truth: dict[str, NDArray[np.float64]],
                  fps: float) -> Cell:
    n = len(series)
    frames = np.arange(n, dtype=float)
    return {
        "frame": frames, "time_s": frames / fps,
        "detected": (~np.isnan(series.size)).astype(float),
        "touches_border": series.touches_border.astype(float),
        "size_meas": series.size, "size": res.size, "size_rate": res.size_rate,
        "ttc_frames_pred": res.ttc_frames, "collision_frame_pred": res.collision_frame,
        **truth, "seg_us": series.seg_us, "model_us": res.model_us,
    }


def _prediction_rows(cells: dict[CellKey, Cell]) -> list[list[Any]]:
    rows: list[list[Any]] = []
    numeric = PREDICTION_COLUMNS[3:]
    for (seq, seg, model), cols in cells.items():
        for k in range(len(cols["frame"])):
            row: list[Any] = [seq, seg, model]
            for c in numeric:
                v = cols[c][k]
                row.append(int(v) if c in ("frame", "detected", "touches_border") else v)
            rows.append(row)
    return rows


def _git_revision() -> str | None:
    try:
        out = subprocess.run(["git", "rev-parse", "HEAD"], capture_output=True, text=True,
                             timeout=5, check=False)
    except (OSError, subprocess.SubprocessError):
        return None
    return out.stdout.strip() or None


def _provenance(config: RunConfig, timings: dict[str, float],
                versions: dict[str, str]) -> dict[str, Any]:
    seeds = {s.name: s.source_spec.params.get("seed") for s in config.sequences
             if "seed" in s.source_spec.params}

    def spec(p: Any) -> dict[str, Any]:
        return {"plugin": p.name, "label": p.label, "params": p.params,
                "distribution": p.info.distribution, "version": p.info.version}

    libs: dict[str, str | None] = {}
    for lib in ("numpy", "opencv-python-headless", "pluggy", "pydantic", "PyYAML"):
        try:
            libs[lib] = metadata.version(lib)
        except metadata.PackageNotFoundError:
            libs[lib] = None
    return {
        "name": config.name,
        "config": config.raw,
        "sequences": [{"name": s.name, **spec(s.source_spec),
                       "target": {"color": s.target.color, "roi": s.target.roi}}
                      for s in config.sequences],
        "segmenters": [spec(s) for s in config.segmenters],
        "models": [spec(m) for m in config.models],
        "metrics": config.metrics.model_dump(mode="json"),
        "seeds": seeds,
        "versions": {"ttcbench": __version__, "python": sys.version.split()[0],
                     **libs, **versions},
        "git_revision": _git_revision(),
        "machine": {"platform": platform.platform(), "processor": platform.machine()},
        "timings_s": timings,
    }


def run(config: RunConfig, out_dir: Path, *, versions: dict[str, str] | None = None,
        progress: Callable[[int, int, str], None] | None = None) -> RunResult:
    """Run every cell of ``config`` and write the outputs into ``out_dir``.

    Parameters
    ----------
    config : RunConfig
        A validated configuration (see :func:`ttcbench.config.load_config`).
    out_dir : Path
        Output folder, created if needed.
    versions : dict, optional
        Plugin distribution versions for the provenance record.
    progress : callable, optional
        Called as ``progress(done, total, label)`` after each cell.
    """
    t_start = time.perf_counter()
    cells: dict[CellKey, Cell] = {}
    total = len(config.sequences) * len(config.segmenters) * len(config.models)
    seg_s = model_s = 0.0
    horizon = config.metrics.horizon_frames
    for seq in config.sequences:
        source = seq.source
        camera = source.camera
        truth = truth_columns(source.ground_truth(), len(source))
        for seg_spec in config.segmenters:
            t0 = time.perf_counter()
            segmenter = build_segmenter(seg_spec.info.cls, seq.target,  # type: ignore[arg-type]
                                        seg_spec.params)
            series = segment_sequence(source, segmenter)
            seg_s += time.perf_counter() - t0
            for model_spec in config.models:
                t1 = time.perf_counter()
                model = build_model(model_spec.info.cls, camera,  # type: ignore[arg-type]
                                    model_spec.params)
                res = run_model(series, model, horizon)
                model_s += time.perf_counter() - t1
                key = (seq.name, seg_spec.label, model_spec.label)
                cells[key] = _cell_columns(series, res, truth, camera.fps)
                if progress is not None:
                    progress(len(cells), total, "/".join(key))
    board = build_leaderboard(cells, config.metrics, [s.label for s in config.segmenters],
                              [m.label for m in config.models])
    out_dir.mkdir(parents=True, exist_ok=True)
    write_csv(out_dir / "predictions.csv", PREDICTION_COLUMNS, _prediction_rows(cells))
    write_leaderboard(out_dir, board)
    timings = {"segmentation": round(seg_s, 3), "models": round(model_s, 3),
               "total": round(time.perf_counter() - t_start, 3)}
    write_json(out_dir / "run.json", _provenance(config, timings, versions or {}))
    return RunResult(out_dir, cells, board, timings)


