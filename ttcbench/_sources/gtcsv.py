"""Ground-truth CSV files.

Columns ``frame`` (0-based) and ``ttc_frames`` are required, a blank cell means undefined;
``collision_frame``, ``distance_m`` and ``size_px`` are optional.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np

from ttcbench._api.values import GroundTruth
from ttcbench.errors import DataError

__all__ = ["read_ground_truth", "write_ground_truth"]

_OPTIONAL = ("collision_frame", "distance_m", "size_px")


def _number(text: str | None, path: Path, line: int, column: str) -> float:
    if text is None or text.strip() == "":
        return math.nan
    try:
        return float(text)
    except ValueError:
        raise DataError(f"{path}:{line}: column '{column}' must be a number or blank "
                        f"(got {text!r})") from None


def read_ground_truth(path: Path, n_frames: int) -> GroundTruth:
    """Read a ground-truth CSV that must list frames 0..n_frames-1 exactly once each."""
    if not path.is_file():
        raise DataError(f"ground truth file not found: {path}")
    try:
        return _read(path, n_frames)
    except UnicodeDecodeError:
        raise DataError(f"{path}: not a text CSV (UTF-8); expected columns frame, "
                        "ttc_frames") from None
    except csv.Error as exc:
        raise DataError(f"{path}: not a readable CSV: {exc}") from None


def _read(path: Path, n_frames: int) -> GroundTruth:
    with path.open(newline="", encoding="utf-8-sig") as fh:
        reader = csv.DictReader(fh)
        fields = reader.fieldnames or []
        missing = [c for c in ("frame", "ttc_frames") if c not in fields]
        if missing:
            raise DataError(f"{path}: missing column(s) {', '.join(missing)}; "
                            f"expected at least frame, ttc_frames (found: {', '.join(fields)})")
        cols: dict[str, np.ndarray] = {c: np.full(n_frames, np.nan) for c in
                                       ("ttc_frames", *_OPTIONAL)}
        seen: set[int] = set()
        for line, row in enumerate(reader, start=2):
            frame = _number(row.get("frame"), path, line, "frame")
            if not (math.isfinite(frame) and frame == int(frame) and 0 <= frame < n_frames):
                raise DataError(f"{path}:{line}: frame {row.get('frame')!r} is not one of the "
                                f"sequence's frames 0..{n_frames - 1}")
            k = int(frame)
            if k in seen:
                raise DataError(f"{path}:{line}: frame {k} appears twice")
            seen.add(k)
            for col in cols:
                if col in fields:
                    cols[col][k] = _number(row.get(col), path, line, col)
    if len(seen) != n_frames:
        absent = sorted(set(range(n_frames)) - seen)
        raise DataError(f"{path}: ground truth lacks {len(absent)} of {n_frames} frames "
                        f"(first missing: {absent[0]})")
    return GroundTruth(ttc_frames=cols["ttc_frames"], collision_frame=cols["collision_frame"],
                       distance_m=cols["distance_m"], size_px=cols["size_px"])


def _fmt(x: float) -> str:
    return "" if not math.isfinite(x) else repr(float(x))


def write_ground_truth(path: Path, gt: GroundTruth, files: list[str]) -> None:
    """Write ``gt`` with a ``file`` column, lossless (floats in repr form)."""
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["frame", "file", "ttc_frames", *_OPTIONAL])
        for k in range(len(gt)):
            w.writerow([k, files[k], _fmt(gt.ttc_frames[k]), _fmt(gt.collision_frame[k]),
                        _fmt(gt.distance_m[k]), _fmt(gt.size_px[k])])
