"""On-disk stores: the segment-once measurement cache and the finished-cell store.

Both are content-addressed. A measurement series is keyed by a hash of the source's
fingerprint (parameters plus file names, sizes and times), the target, the segmenter's name,
parameters and distribution version and the core's version, so a rerun with unchanged inputs
reads it instead of segmenting again. A finished cell is keyed by its measurement key plus the
model's name, parameters, version and the forecast horizon; ``--resume`` reuses it. Files are
written to a temporary name and renamed, so a killed run leaves each file absent or complete.
"""

from __future__ import annotations

import contextlib
import functools
import hashlib
import json
import sys
import zipfile
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ttcbench import __version__, _cell
from ttcbench._api.interfaces import Source
from ttcbench._api.values import Target
from ttcbench._cell import Cell, CellKey, CellMeta, Costs, columns_of
from ttcbench._files import TMP_SUFFIX, atomic_write
from ttcbench._run.pipeline import MeasurementSeries
from ttcbench._run.wrapper import innermost

__all__ = [
    "FORMAT",
    "cell_key",
    "clean_partial_files",
    "code_digest",
    "load_arrays",
    "load_cell",
    "load_series",
    "save_arrays",
    "save_cell",
    "save_series",
    "segmentation_key",
]

#: bump when the stored layout or the meaning of a measurement changes
FORMAT = 5


@functools.cache
def code_digest(module: str) -> str:
    """A digest of the source files of ``module``'s top-level package (names, sizes, times).

    Part of every cache key: an editable install keeps its version while its code changes,
    and a measurement or cell computed by other code must not be reused. Empty when the
    package has no files on disk.
    """
    top = module.split(".")[0]
    mod = sys.modules.get(top)
    path = getattr(mod, "__file__", None)
    if not path:
        return ""
    root = Path(path).parent
    facts = []
    for f in sorted(root.rglob("*.py")):
        with contextlib.suppress(OSError):
            st = f.stat()
            facts.append((str(f.relative_to(root)), st.st_size, st.st_mtime_ns))
    return hashlib.sha256(json.dumps(facts).encode()).hexdigest()[:16]


def _digest(payload: dict[str, Any]) -> str:
    text = json.dumps(payload, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:32]


def _file_facts(path: str | None) -> Any:
    """A file's name, size and modification time (None for no file): part of a cache key."""
    if path is None:
        return None
    try:
        st = Path(path).stat()
    except OSError:
        return {"path": path}
    return {"path": path, "size": st.st_size, "mtime_ns": st.st_mtime_ns}


def segmentation_key(source: Source, target: Target, segmenter: str, params: dict[str, Any],
                     version: str) -> str:
    """Content key of one segmenter's measurements of one sequence."""
    # a source that stands in for another (the tune's stored frames) is keyed by the code of
    # the source it holds: a change of that plugin's code must not reuse its measurements
    code_of = type(innermost(source)).__module__
    return _digest({"format": FORMAT, "ttcbench": __version__,
                    "code": [code_digest("ttcbench"), code_digest(code_of)],
                    "source": source.fingerprint(),
                    "target": {"color": target.color, "roi": target.roi,
                               "detections": _file_facts(target.detections)},
                    "segmenter": segmenter, "params": params, "version": version})


def cell_key(seg_key: str, model: str, params: dict[str, Any], version: str,
             horizon: int) -> str:
    """Content key of one finished cell."""
    return _digest({"measurements": seg_key, "model": model, "params": params,
                    "version": version, "horizon": horizon})


def save_arrays(path: Path, arrays: dict[str, NDArray[Any]]) -> None:
    """Write arrays as ``.npz`` atomically (temporary file, fsync, rename)."""
    atomic_write(path, lambda fh: np.savez(fh, **arrays))  # type: ignore[arg-type]


def load_arrays(path: Path) -> dict[str, NDArray[Any]] | None:
    """Read an ``.npz`` written by :func:`save_arrays`; None if absent or unreadable."""
    if not path.is_file():
        return None
    try:
        with np.load(path, allow_pickle=False) as data:
            return {k: data[k] for k in data.files}
    except (OSError, ValueError, zipfile.BadZipFile, EOFError):
        return None


def save_series(root: Path, key: str, series: MeasurementSeries) -> None:
    """Store a measurement series under ``root``."""
    save_arrays(root / f"seg-{key}.npz", {
        **series.columns, "_seg_us": series.seg_us,
        "_unreadable": np.array([series.unreadable]), "_extent": np.array([series.extent])})


def load_series(root: Path, key: str) -> MeasurementSeries | None:
    """A cached measurement series, or None (absent, unreadable or of another layout)."""
    data = load_arrays(root / f"seg-{key}.npz")
    names = [c.name for c in columns_of("detection")]
    if data is None or not all(n in data for n in (*names, "_seg_us", "_unreadable",
                                                    "_extent")):
        return None
    return MeasurementSeries({n: data[n] for n in names}, data["_seg_us"],
                             int(data["_unreadable"][0]), str(data["_extent"][0]))


def save_cell(root: Path, key: str, cell: Cell) -> None:
    """Store a finished cell's columns and costs under ``root``."""
    costs = cell.costs.as_array() if cell.costs is not None else np.full(4, np.nan)
    save_arrays(root / f"cell-{key}.npz", {**cell.data, "_costs": costs})


def load_cell(root: Path, key: str, cell: CellKey, meta: CellMeta) -> Cell | None:
    """A finished cell, or None (absent, unreadable or of another layout)."""
    data = load_arrays(root / f"cell-{key}.npz")
    if data is None or not all(c.name in data for c in _cell.COLUMNS) or "_costs" not in data:
        return None
    costs = data.pop("_costs")
    return Cell(cell, meta, {c.name: data[c.name] for c in _cell.COLUMNS},
                None if np.isnan(costs[0]) else Costs.from_array(costs))


def clean_partial_files(root: Path) -> int:
    """Remove temporary files a killed run left in ``root`` (recursively); return the count."""
    n = 0
    if root.is_dir():
        for path in root.rglob(f".*{TMP_SUFFIX}"):
            with contextlib.suppress(OSError):
                path.unlink()
                n += 1
    return n
