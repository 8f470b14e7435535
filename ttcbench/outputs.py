"""Result files: atomic writes, ``predictions.csv``, ``leaderboard.csv``, ``run.json``.

Every file is written to a temporary name in the same folder and renamed into place, so that a
file in the output is either absent or complete, whatever interrupts the run.
"""

from __future__ import annotations

import contextlib
import csv
import io
import json
import math
import os
import tempfile
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = ["PREDICTION_COLUMNS", "atomic_write_text", "fmt", "read_predictions",
           "write_csv", "write_json"]

#: columns of predictions.csv, in order
PREDICTION_COLUMNS = (
    "sequence", "segmenter", "model", "frame", "time_s", "detected", "touches_border",
    "size_meas", "size", "size_rate", "ttc_frames_pred", "collision_frame_pred",
    "ttc_frames_true", "collision_frame_true", "distance_m_true", "size_px_true",
    "seg_us", "model_us",
)
_TEXT_COLUMNS = ("sequence", "segmenter", "model")


def atomic_write_text(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` via a temporary file and a rename."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w", newline="") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


def fmt(value: Any, digits: int = 6) -> str:
    """CSV cell text: blank for nan/inf/None, integers without a point, floats rounded."""
    if value is None:
        return ""
    if isinstance(value, (bool, np.bool_)):
        return "1" if value else "0"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        v = float(value)
        if not math.isfinite(v):
            return ""
        if v == int(v) and abs(v) < 1e15:
            return str(int(v))
        return f"{v:.{digits}g}"
    return str(value)


def write_csv(path: Path, columns: Sequence[str], rows: Iterable[Sequence[Any]]) -> None:
    """Write a CSV atomically."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(columns)
    for row in rows:
        w.writerow([fmt(v) for v in row])
    atomic_write_text(path, buf.getvalue())


def write_json(path: Path, data: Mapping[str, Any]) -> None:
    """Write JSON atomically (sorted keys, indented)."""
    atomic_write_text(path, json.dumps(data, indent=2, sort_keys=True, default=str) + "\n")


def read_predictions(path: Path) -> dict[tuple[str, str, str], dict[str, NDArray[np.float64]]]:
    """Read ``predictions.csv`` back into per-cell numeric columns."""
    cells: dict[tuple[str, str, str], dict[str, list[float]]] = {}
    with path.open(newline="") as fh:
        for row in csv.DictReader(fh):
            key = (row["sequence"], row["segmenter"], row["model"])
            cell = cells.setdefault(key, {c: [] for c in PREDICTION_COLUMNS
                                          if c not in _TEXT_COLUMNS})
            for col, values in cell.items():
                text = row.get(col, "")
                values.append(float(text) if text not in ("", None) else math.nan)
    return {k: {c: np.asarray(v) for c, v in cols.items()} for k, cols in cells.items()}
