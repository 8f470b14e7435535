"""``predictions.parquet``: a run's per-frame predictions, typed and compressed.

The same rows as ``predictions.csv`` (:func:`~ttcbench._cell.prediction_header`: the cell's
key, ``frame``, ``time_s``, ``fps`` and every column of :data:`~ttcbench._cell.COLUMNS`), as
an Apache Parquet table: the keys dictionary-encoded strings, ``frame`` an int64, every
other column a float64 (nan: no value), so a value reads back bit for bit; zstd-compressed
(the hard suite's 96 MB of CSV is a few MB). The cells' costs (``timings.csv``) ride along
as four more float64 columns, repeated over a cell's rows, so a Parquet file alone rebuilds a
board. The file's metadata holds ``ttcbench.format`` (:data:`FORMAT`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np

from ttcbench import _cell
from ttcbench._cell import (
    _KEY_COLUMNS,
    FRAME,
    TIMING_COLUMNS,
    Cell,
    CellKey,
    CellMeta,
    Column,
    Costs,
)
from ttcbench._files import atomic_write
from ttcbench.errors import DataError

__all__ = ["FORMAT", "read_predictions_parquet", "write_predictions_parquet"]

#: the version of the file's layout (the ``ttcbench.format`` metadata key)
FORMAT = "1"
_COSTS = TIMING_COLUMNS[3:]


def write_predictions_parquet(path: Path, cells: Iterable[Cell]) -> None:
    """Write ``predictions.parquet`` (atomically: a reader sees the old file or the new)."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    cells = list(cells)
    n = [len(c) for c in cells]

    def keys(i: int) -> Any:
        values = [c.key[i] for c in cells]
        return pa.DictionaryArray.from_arrays(
            _numbers(pa, np.repeat(np.arange(len(values)), n), pa.int32()),
            _strings(pa, values))

    def floats(get: Callable[[Cell], Any]) -> Any:
        parts = [np.asarray(get(c), np.float64) for c in cells]
        return _numbers(pa, np.concatenate(parts) if parts else np.empty(0), pa.float64())

    arrays: dict[str, Any] = {k: keys(i) for i, k in enumerate(_KEY_COLUMNS)}
    arrays[FRAME.name] = _numbers(pa, np.concatenate([c[FRAME] for c in cells])
                                  if cells else np.empty(0), pa.int64())
    arrays["time_s"] = floats(lambda c: c[FRAME] / float(c.meta.fps))
    arrays["fps"] = floats(lambda c: np.full(len(c), float(c.meta.fps)))
    for col in _cell.COLUMNS[1:]:  # read when called: a column declared later is in
        arrays[col.name] = floats(partial(_column, col))
    for i, name in enumerate(_COSTS):
        arrays[name] = floats(partial(_costs, i))
    table = pa.table(arrays).replace_schema_metadata({"ttcbench.format": FORMAT})
    atomic_write(path, lambda fh: pq.write_table(table, fh, compression="zstd"))


# Arrays are built from their buffers: pyarrow.array() imports pandas to check whether its
# argument is a pandas object, half a second of every run's publication for nothing.
def _numbers(pa: Any, values: Any, kind: Any) -> Any:
    """A pyarrow array of ``kind`` (int32, int64 or float64) holding ``values``, no nulls."""
    data = np.ascontiguousarray(values, kind.to_pandas_dtype())
    return pa.Array.from_buffers(kind, len(data), [None, pa.py_buffer(data)])


def _strings(pa: Any, values: list[str]) -> Any:
    """A pyarrow string array of ``values`` (UTF-8, int32 offsets)."""
    encoded = [v.encode() for v in values]
    offsets = np.zeros(len(encoded) + 1, np.int32)
    np.cumsum([len(b) for b in encoded], out=offsets[1:])
    return pa.Array.from_buffers(pa.string(), len(encoded),
                                 [None, pa.py_buffer(offsets), pa.py_buffer(b"".join(encoded))])


def _column(col: Column, cell: Cell) -> Any:
    return cell[col]


def _costs(i: int, cell: Cell) -> Any:
    """The cell's ``i``-th cost number on every row (nan: not timed)."""
    value = math.nan if cell.costs is None else float(cell.costs.as_array()[i])
    return np.full(len(cell), value)


def read_predictions_parquet(path: Path, meta_of: Callable[[str, float], CellMeta] | None = None
                             ) -> tuple[dict[CellKey, Cell], dict[CellKey, Costs]]:
    """The cells of ``predictions.parquet`` and the costs of those that carry them.

    ``meta_of(sequence, fps)`` gives a sequence's metadata (from ``run.json``).
    """
    import pyarrow as pa
    import pyarrow.parquet as pq

    meta_of = meta_of or (lambda seq, fps: CellMeta(fps=fps, scenario=seq))
    try:
        table = pq.read_table(path)
    except (OSError, pa.ArrowException) as exc:
        raise DataError(f"{path}: not a readable Parquet file ({type(exc).__name__}: "
                        f"{str(exc)[:160]})") from None
    fmt = (table.schema.metadata or {}).get(b"ttcbench.format", b"").decode()
    missing = [c for c in (*_KEY_COLUMNS, "fps", *(c.name for c in _cell.COLUMNS))
               if c not in table.column_names]
    if fmt != FORMAT or missing:
        raise DataError(f"{path}: not the predictions of a ttcbench run (format {fmt or '?'}"
                        + (f", missing columns {', '.join(missing[:5])}" if missing else "")
                        + ")")
    data = {name: table.column(name).to_numpy() for name in table.column_names
            if name not in _KEY_COLUMNS}
    keys = [np.asarray(table.column(k).to_pylist(), object) for k in _KEY_COLUMNS]
    return _cells(keys, data, meta_of)


def _cells(keys: list[Any], data: dict[str, Any], meta_of: Callable[[str, float], CellMeta]
           ) -> tuple[dict[CellKey, Cell], dict[CellKey, Costs]]:
    cells: dict[CellKey, Cell] = {}
    costs: dict[CellKey, Costs] = {}
    rows = len(keys[0])
    start = 0
    while start < rows:  # a cell's rows are contiguous, in frame order
        key = CellKey(str(keys[0][start]), str(keys[1][start]), str(keys[2][start]))
        end = start + 1
        while end < rows and (keys[0][end], keys[1][end], keys[2][end]) == key:
            end += 1
        if key in cells:
            raise DataError(f"predictions: the rows of {'/'.join(key)} are not together")
        cols = {c.name: np.asarray(data[c.name][start:end], np.float64)
                for c in _cell.COLUMNS}
        cells[key] = Cell(key, meta_of(key.sequence, float(data["fps"][start])), cols)
        cost = np.array([data[name][start] if name in data else math.nan
                         for name in _COSTS], float)
        if not np.isnan(cost).all():
            costs[key] = Costs.from_array(cost)
        start = end
    return cells, costs
