"""The cell: one sequence x segmenter x model, its per-frame columns, and ``predictions.csv``.

This module is the one place that names a per-frame quantity. Each :class:`Column` says what it
holds, its unit and where its value comes from (``origin``): the segmenter's
:class:`~ttcbench.Detection`, the model's :class:`~ttcbench.Estimate` (a field, or a key of
``Estimate.extra``), the ground truth, or the runner itself. The pipeline fills columns by
origin, the stores and ``predictions.csv`` write them in the order of :data:`COLUMNS`, and the
metrics read them by constant, so a new per-frame output is one :class:`Column` here plus the
plugin that produces it.

A cell's metadata (:class:`CellMeta`: fps, scenario, seed) travels beside its columns;
``predictions.csv`` repeats ``fps`` and ``time_s`` on every row only so that the file stands on
its own.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal, NamedTuple

import numpy as np
from numpy.typing import NDArray

from ttcbench._files import atomic_write_text, csv_field, lossless_column, write_csv
from ttcbench.errors import DataError

__all__ = [
    "BBOX_H",
    "BBOX_W",
    "BBOX_X",
    "BBOX_Y",
    "COLLISION_FRAME_HI",
    "COLLISION_FRAME_LO",
    "COLLISION_FRAME_PRED",
    "COLLISION_FRAME_TRUE",
    "COLUMNS",
    "DETECTED",
    "DISTANCE_TRUE",
    "FRAME",
    "INTERVAL_LEVEL",
    "REGIME",
    "REGIME_P",
    "SIZE",
    "SIZE_ACCEL",
    "SIZE_MEAS",
    "SIZE_RATE",
    "SIZE_TRUE",
    "TIMING_COLUMNS",
    "TOUCHES_BORDER",
    "TTC_HI",
    "TTC_LO",
    "TTC_PRED",
    "TTC_TRUE",
    "Cell",
    "CellKey",
    "CellMeta",
    "Cells",
    "Column",
    "Costs",
    "columns_of",
    "prediction_header",
    "read_predictions",
    "read_timings",
    "write_predictions",
    "write_timings",
]

Origin = Literal["frame", "detection", "estimate", "truth", "runner"]
FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class Column:
    """One per-frame column of a cell.

    Parameters
    ----------
    name : str
        Column name in ``predictions.csv``.
    unit : str
        Unit of the values (``px``, ``frames``, ``px/frame``, ``m``, ``flag``).
    description : str
        What the column holds.
    origin : str
        Who produces it: ``detection`` (a segmenter), ``estimate`` (a size model), ``truth``
        (the source's ground truth), ``frame`` or ``runner`` (the runner itself).
    get : callable, optional
        For ``detection``, ``estimate`` and ``truth`` columns, the value of one frame from the
        plugin's output object. By default the attribute ``name`` (estimates: a field, else a
        key of ``Estimate.extra``; nan when absent).
    integer : bool
        Written as an integer (flags and indices).
    """

    name: str
    unit: str
    description: str
    origin: Origin
    get: Callable[[Any], Any] | None = None
    integer: bool = False

    def value(self, obj: Any) -> float:
        """The value of one frame from its plugin output ``obj`` (nan when absent)."""
        if self.get is not None:
            return float(self.get(obj))
        value = getattr(obj, self.name, None)
        if value is None:
            extra = getattr(obj, "extra", None)
            value = extra.get(self.name) if extra else None
        return math.nan if value is None else float(value)

    def series(self, obj: Any) -> FloatArray:
        """The values of a whole sequence, from an object holding arrays (ground truth)."""
        return np.asarray(self.get(obj) if self.get is not None else getattr(obj, self.name),
                          float)


def _bbox(i: int) -> Callable[[Any], float]:
    return lambda det: det.bbox[i]


def _end(i: int) -> Callable[[Any], float]:
    return lambda est: est.ttc_interval[i] if est.ttc_interval is not None else math.nan


def _level(est: Any) -> float:
    some = est.ttc_interval is not None or est.contact_interval is not None
    return float(est.level) if some else math.nan


FRAME = Column("frame", "frame", "0-based frame index", "frame", integer=True)
DETECTED = Column("detected", "flag", "1 when the segmenter found the obstacle", "runner",
                  integer=True)
TOUCHES_BORDER = Column("touches_border", "flag", "the region touches the image border",
                        "detection", integer=True)
SIZE_MEAS = Column("size_meas", "px", "measured apparent size S'", "detection",
                   get=lambda det: det.size)
SIZE = Column("size", "px", "filtered apparent size", "estimate")
SIZE_RATE = Column("size_rate", "px/frame", "rate of the filtered size", "estimate")
TTC_PRED = Column("ttc_frames_pred", "frames", "predicted time to contact (inf = none)",
                  "estimate", get=lambda est: est.ttc_frames)
SIZE_ACCEL = Column("size_accel", "px/frame^2",
                    "acceleration of the filtered size (models with acceleration)", "estimate")
COLLISION_FRAME_PRED = Column(
    "collision_frame_pred", "frame",
    "forecast absolute contact frame (blank: none within the horizon)", "runner")
TTC_LO = Column("ttc_lo", "frames", "lower end of the TTC's predictive interval", "estimate",
                get=_end(0))
TTC_HI = Column("ttc_hi", "frames", "upper end of the TTC's predictive interval (inf: 'not "
                "approaching' is within it)", "estimate", get=_end(1))
COLLISION_FRAME_LO = Column("collision_frame_lo", "frame",
                            "earliest contact frame of the contact's predictive interval",
                            "runner")
COLLISION_FRAME_HI = Column("collision_frame_hi", "frame", "latest contact frame of the "
                            "interval (inf: no contact is within it)", "runner")
INTERVAL_LEVEL = Column("interval_level", "ratio", "nominal coverage of the intervals",
                        "estimate", get=_level)
TTC_TRUE = Column("ttc_frames_true", "frames", "true time to contact", "truth",
                  get=lambda gt: gt.ttc_frames)
COLLISION_FRAME_TRUE = Column("collision_frame_true", "frame", "true absolute contact frame",
                              "truth", get=lambda gt: gt.collision_frame)
DISTANCE_TRUE = Column("distance_m_true", "m", "true distance to the nearest surface", "truth",
                       get=lambda gt: gt.distance_m)
SIZE_TRUE = Column("size_px_true", "px", "true apparent size", "truth",
                   get=lambda gt: gt.size_px)
def _true_box(i: int) -> Callable[[Any], FloatArray]:
    return lambda gt: np.asarray(gt.box, float)[:, i]


BOX_X_TRUE = Column("box_x_true", "px", "true box, left edge", "truth", get=_true_box(0))
BOX_Y_TRUE = Column("box_y_true", "px", "true box, top edge", "truth", get=_true_box(1))
BOX_W_TRUE = Column("box_w_true", "px", "true box width", "truth", get=_true_box(2))
BOX_H_TRUE = Column("box_h_true", "px", "true box height", "truth", get=_true_box(3))
BBOX_X = Column("bbox_x", "px", "detected box, left edge", "detection", get=_bbox(0))
BBOX_Y = Column("bbox_y", "px", "detected box, top edge", "detection", get=_bbox(1))
BBOX_W = Column("bbox_w", "px", "detected box width", "detection", get=_bbox(2))
BBOX_H = Column("bbox_h", "px", "detected box height", "detection", get=_bbox(3))
REGIME = Column("regime", "index", "most probable regime of a multiple-model estimator",
                "estimate")
REGIME_P = Column("regime_p", "ratio", "that regime's probability", "estimate")

#: every per-frame column, in the order of ``predictions.csv``
COLUMNS: tuple[Column, ...] = (
    FRAME, DETECTED, TOUCHES_BORDER, SIZE_MEAS, SIZE, SIZE_RATE, TTC_PRED,
    COLLISION_FRAME_PRED, TTC_TRUE, COLLISION_FRAME_TRUE, DISTANCE_TRUE, SIZE_TRUE,
    BBOX_X, BBOX_Y, BBOX_W, BBOX_H, REGIME, REGIME_P, SIZE_ACCEL, TTC_LO, TTC_HI,
    COLLISION_FRAME_LO, COLLISION_FRAME_HI, INTERVAL_LEVEL,
    BOX_X_TRUE, BOX_Y_TRUE, BOX_W_TRUE, BOX_H_TRUE,
)
#: the columns a ``predictions.csv`` must have (later ones are blank when absent)
_REQUIRED = COLUMNS[:12]
_KEY_COLUMNS = ("sequence", "segmenter", "model")
#: written after ``frame`` from the metadata, so that the file stands on its own
_META_COLUMNS = ("time_s", "fps")


def columns_of(origin: Origin) -> tuple[Column, ...]:
    """The columns a given producer fills, in file order."""
    return tuple(c for c in COLUMNS if c.origin == origin)


def prediction_header() -> tuple[str, ...]:
    """The header of ``predictions.csv``."""
    return (*_KEY_COLUMNS, FRAME.name, *_META_COLUMNS, *(c.name for c in COLUMNS[1:]))


class CellKey(NamedTuple):
    """Where a cell sits in the grid."""

    sequence: str
    segmenter: str
    model: str


@dataclass(frozen=True)
class CellMeta:
    """What is constant over a cell's frames.

    Parameters
    ----------
    fps : float
        Frames per second: seconds = frames / fps.
    scenario : str
        The configured sequence the cell belongs to; seeds of one scenario share it.
    seed : int or None
        The seed of a seeded sequence.
    split : {"dev", "test"}
        The data split the sequence belongs to: ``dev`` sequences are what estimators may be
        tuned on, ``test`` sequences what the board ranks by.
    """

    fps: float
    scenario: str
    seed: int | None = None
    split: str = "test"


@dataclass(frozen=True)
class Costs:
    """Mean cost of a cell, microseconds per frame, and how many frames were timed."""

    seg_frames: int
    seg_us_mean: float
    model_frames: int
    model_us_mean: float

    @classmethod
    def of(cls, seg_us: FloatArray, model_us: FloatArray) -> Costs:
        """Summarise per-frame costs (nan = not timed)."""
        s, m = seg_us[np.isfinite(seg_us)], model_us[np.isfinite(model_us)]
        return cls(int(s.size), float(s.mean()) if s.size else math.nan,
                   int(m.size), float(m.mean()) if m.size else math.nan)

    def as_array(self) -> FloatArray:
        """The four numbers as an array (for the cell store)."""
        return np.array([self.seg_frames, self.seg_us_mean, self.model_frames,
                         self.model_us_mean], float)

    @classmethod
    def from_array(cls, a: FloatArray) -> Costs:
        """Inverse of :meth:`as_array`."""
        return cls(int(a[0]), float(a[1]), int(a[2]), float(a[3]))


@dataclass
class Cell:
    """One sequence x segmenter x model: per-frame columns, metadata and costs.

    ``cell[SIZE]`` is the column's array (float, nan = no value); every column of
    :data:`COLUMNS` is present and has the same length.
    """

    key: CellKey
    meta: CellMeta
    data: dict[str, FloatArray]
    costs: Costs | None = None
    _len: int = field(init=False, repr=False)

    def __post_init__(self) -> None:
        missing = [c.name for c in COLUMNS if c.name not in self.data]
        if missing:
            raise ValueError(f"cell {'/'.join(self.key)} lacks columns {missing}")
        self._len = len(self.data[FRAME.name])

    def __getitem__(self, column: Column) -> FloatArray:
        return self.data[column.name]

    def __len__(self) -> int:
        return self._len

    def seconds(self, frames: FloatArray) -> FloatArray:
        """Frames converted to seconds at the cell's fps."""
        return np.asarray(frames / self.meta.fps, float)


Cells = Mapping[CellKey, Cell]



def prediction_lines(cell: Cell) -> str:
    """The rows of ``cell`` in ``predictions.csv``, each ending in a newline."""
    key = ",".join(csv_field(part) for part in cell.key)
    fps = float(cell.meta.fps)
    frames = cell[FRAME]
    columns = [lossless_column(frames, integer=True),
               lossless_column(frames / fps), lossless_column(np.full(len(cell), fps))]
    columns += [lossless_column(cell[c], integer=c.integer) for c in COLUMNS[1:]]
    return "".join(f"{key},{','.join(row)}\n" for row in zip(*columns, strict=True))


def write_predictions(path: Path, cells: Iterable[Cell]) -> None:
    """Write ``predictions.csv`` (lossless floats, one row per cell and frame)."""
    header = ",".join(csv_field(name) for name in prediction_header())
    atomic_write_text(path, header + "\n" + "".join(prediction_lines(c) for c in cells))


def _number(text: str | None, where: str) -> float:
    if text in ("", None):
        return math.nan
    try:
        return float(text)
    except ValueError:
        raise DataError(f"{where}: expected a number (got {text!r})") from None


def read_predictions(path: Path, meta_of: Callable[[str, float], CellMeta] | None = None,
                     ) -> dict[CellKey, Cell]:
    """Read ``predictions.csv`` back into cells.

    ``meta_of(sequence, fps)`` gives a sequence's metadata (from ``run.json``); by default the
    scenario is the sequence itself and there is no seed.
    """
    meta_of = meta_of or (lambda seq, fps: CellMeta(fps=fps, scenario=seq))
    try:
        raw, fps = _read_rows(path)
    except UnicodeDecodeError:
        raise DataError(f"{path}: not a text CSV (UTF-8): a damaged predictions file") from None
    except csv.Error as exc:
        raise DataError(f"{path}: not a readable CSV ({exc})") from None
    return {key: Cell(key, meta_of(key.sequence, fps[key]),
                      {c: np.asarray(v, float) for c, v in cols.items()})
            for key, cols in raw.items()}


def _read_rows(path: Path) -> tuple[dict[CellKey, dict[str, list[float]]],
                                    dict[CellKey, float]]:
    raw: dict[CellKey, dict[str, list[float]]] = {}
    fps: dict[CellKey, float] = {}
    with path.open(newline="", encoding="utf-8") as fh:
        reader = csv.DictReader(fh)
        missing = [c for c in (*_KEY_COLUMNS, "fps", *(c.name for c in _REQUIRED))
                   if c not in (reader.fieldnames or [])]
        if missing:
            raise DataError(f"{path}: missing columns {', '.join(missing)}")
        for line, row in enumerate(reader, start=2):
            if None in row.values() or None in row:
                given = sum(v is not None for k, v in row.items() if k is not None)
                raise DataError(f"{path}:{line}: the row has {given} values for "
                                f"{len(reader.fieldnames or [])} columns (a truncated or "
                                "damaged file?)")
            key = CellKey(row["sequence"], row["segmenter"], row["model"])
            cols = raw.setdefault(key, {c.name: [] for c in COLUMNS})
            fps.setdefault(key, _number(row["fps"], f"{path}:{line}: fps"))
            for name, values in cols.items():
                values.append(_number(row.get(name), f"{path}:{line}: {name}"))
    return raw, fps


#: columns of ``timings.csv``: a cell's key and its :class:`Costs`
TIMING_COLUMNS = (*_KEY_COLUMNS, "seg_frames", "seg_us_mean", "model_frames", "model_us_mean")


def write_timings(path: Path, cells: Iterable[Cell]) -> None:
    """Write ``timings.csv`` (lossless) for the cells that carry costs."""
    rows = ([*c.key, c.costs.seg_frames, c.costs.seg_us_mean, c.costs.model_frames,
             c.costs.model_us_mean] for c in cells if c.costs is not None)
    write_csv(path, TIMING_COLUMNS, rows, digits=None)


def read_timings(path: Path) -> dict[CellKey, Costs]:
    """Read ``timings.csv`` back exactly as written."""
    out: dict[CellKey, Costs] = {}
    with path.open(newline="") as fh:
        for line, row in enumerate(csv.DictReader(fh), start=2):
            where = f"{path}:{line}"
            out[CellKey(row["sequence"], row["segmenter"], row["model"])] = Costs(
                int(_number(row["seg_frames"] or "0", where)),
                _number(row["seg_us_mean"], where),
                int(_number(row["model_frames"] or "0", where)),
                _number(row["model_us_mean"], where))
    return out
