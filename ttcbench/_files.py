"""Writing result files atomically: text, CSV and JSON.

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

__all__ = ["TMP_SUFFIX", "atomic_write", "atomic_write_text", "csv_field", "fmt", "lossless_column",
           "read_number", "write_csv", "write_json"]

#: suffix of the temporary files that atomic writes rename into place
TMP_SUFFIX = ".partial"


def _umask() -> int:
    """The process's umask (read by setting it and restoring it at once)."""
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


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
            # mkstemp makes the file private (0600); results get the usual mode (umask)
            os.fchmod(fh.fileno(), 0o666 & ~_umask())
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
    """CSV cell text: blank for nan/None, ``inf`` for infinity, integers without a point.

    Floats keep ``digits`` significant digits; ``None`` gives the shortest text that reads
    back exactly. Infinities are ``inf`` / ``-inf``: a TTC of inf ("not approaching") or a
    convergence that never came is not a missing value, which is blank ("not applicable").
    """
    if value is None:
        return ""
    if isinstance(value, (bool, np.bool_)):
        return "1" if value else "0"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        v = float(value)
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        if not math.isfinite(v):
            return ""
        if v == int(v) and abs(v) < 1e15:
            return str(int(v))
        return repr(v) if digits is None else f"{v:.{digits}g}"
    return str(value)


def read_number(text: str | None) -> float:
    """A CSV cell as :func:`fmt` wrote it, back as a number: nan when blank or not a number."""
    try:
        return float(text) if text not in (None, "") else math.nan
    except ValueError:
        return math.nan


def lossless_column(values: np.ndarray[Any, Any], integer: bool = False) -> list[str]:
    """``fmt(v, None)`` of every value of a numeric column, computed column-wise.

    ``integer``: the column holds whole numbers (written as ``int(v)``, which truncates).
    """
    if integer:
        return [str(v) for v in np.asarray(values).astype(np.int64).tolist()]
    a = np.asarray(values, dtype=float)
    out = list(map(repr, a.tolist()))
    with np.errstate(invalid="ignore"):
        whole = np.isfinite(a) & (a == np.trunc(a)) & (np.abs(a) < 1e15)
    for i, v in zip(np.flatnonzero(whole).tolist(), a[whole].astype(np.int64).tolist(),
                    strict=True):
        out[i] = str(v)
    for i in np.flatnonzero(np.isnan(a)).tolist():
        out[i] = ""
    return out


def csv_field(text: str) -> str:
    """``text`` as one CSV field (quoted as the csv module quotes it)."""
    buf = io.StringIO()
    csv.writer(buf, lineterminator="").writerow([text])
    return buf.getvalue()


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
