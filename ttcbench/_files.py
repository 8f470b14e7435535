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
from collections.abc import Callable, Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any, BinaryIO

import numpy as np
from numpy.typing import NDArray

__all__ = ["PREDICTION_COLUMNS", "TIMING_COLUMNS", "TMP_SUFFIX", "Timing", "atomic_write",
           "atomic_write_text", "fmt",
           "prediction_rows", "read_predictions", "read_timings", "timing_rows", "timings_of",
           "write_csv", "write_json"]

#: columns of predictions.csv, in order (deterministic: no timings, see timings.csv)
PREDICTION_COLUMNS = (
    "sequence", "segmenter", "model", "frame", "time_s", "fps", "detected", "touches_border",
    "size_meas", "size", "size_rate", "ttc_frames_pred", "collision_frame_pred",
    "ttc_frames_true", "collision_frame_true", "distance_m_true", "size_px_true",
)
#: columns of timings.csv: mean cost per cell, microseconds per frame
TIMING_COLUMNS = ("sequence", "segmenter", "model", "seg_frames", "seg_us_mean",
                  "model_frames", "model_us_mean")
_TEXT_COLUMNS = ("sequence", "segmenter", "model")
_INT_COLUMNS = ("frame", "detected", "touches_border")


#: suffix of the temporary files that atomic writes rename into place
TMP_SUFFIX = ".partial"


def atomic_write(path: Path, write: Callable[[BinaryIO], object]) -> None:
    """Call ``write`` on a temporary file beside ``path``, fsync it, rename it to ``path``.

    A reader (or a run killed at any moment) sees ``path`` either absent, as before, or
    complete; a failed write leaves no temporary file behind.
    """
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=TMP_SUFFIX, dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as fh:
            write(fh)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


def atomic_write_text(path: Path, text: str) -> None:
    """Write ``text`` (UTF-8) to ``path`` atomically (see :func:`atomic_write`)."""
    atomic_write(path, lambda fh: fh.write(text.encode()))


def fmt(value: Any, digits: int | None = 6) -> str:
    """CSV cell text: blank for nan/inf/None, integers without a point, floats rounded.

    Floats keep ``digits`` significant digits; ``None`` gives the shortest text that reads
    back exactly.
    """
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
        return repr(v) if digits is None else f"{v:.{digits}g}"
    return str(value)


def write_csv(path: Path, columns: Sequence[str], rows: Iterable[Sequence[Any]],
              digits: int | None = 6) -> None:
    """Write a CSV atomically (``digits=None``: lossless floats)."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(columns)
    for row in rows:
        w.writerow([fmt(v, digits) for v in row])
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


Cells = Mapping[tuple[str, str, str], Mapping[str, NDArray[np.float64]]]


def prediction_rows(cells: Cells) -> Iterable[list[Any]]:
    """Rows of predictions.csv, cell by cell, frame by frame."""
    numeric = PREDICTION_COLUMNS[3:]
    for (seq, seg, model), cols in cells.items():
        arrays = [cols[c] for c in numeric]
        for k in range(len(cols["frame"])):
            yield [seq, seg, model, *(int(a[k]) if c in _INT_COLUMNS else a[k]
                                      for c, a in zip(numeric, arrays, strict=True))]


Timing = tuple[int, float, int, float]


def _mean(values: NDArray[np.float64]) -> tuple[int, float]:
    ok = values[np.isfinite(values)]
    return int(ok.size), float(ok.mean()) if ok.size else math.nan


def timings_of(cells: Cells) -> dict[tuple[str, str, str], Timing]:
    """Per cell: (segmented frames, mean segmentation us, model frames, mean model us)."""
    return {key: (*_mean(cols["seg_us"]), *_mean(cols["model_us"]))
            for key, cols in cells.items()}


def timing_rows(timings: Mapping[tuple[str, str, str], Timing]) -> Iterable[list[Any]]:
    """Rows of timings.csv."""
    for (seq, seg, model), t in timings.items():
        yield [seq, seg, model, *t]


def read_timings(path: Path) -> dict[tuple[str, str, str], Timing]:
    """Read timings.csv back (lossless)."""
    out: dict[tuple[str, str, str], Timing] = {}
    with path.open(newline="") as fh:
        for row in csv.DictReader(fh):
            out[(row["sequence"], row["segmenter"], row["model"])] = (
                int(row["seg_frames"] or 0), float(row["seg_us_mean"] or "nan"),
                int(row["model_frames"] or 0), float(row["model_us_mean"] or "nan"))
    return out
