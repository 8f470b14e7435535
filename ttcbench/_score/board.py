"""The board: typed rows, written to and read from ``metrics.json`` by one class.

A :class:`BoardRow` is one segmenter x model: its place (rank, rank range, status), its
metric values and bootstrap intervals, the dev score and generalization gap when the run has
a dev split, and where the row comes from on a merged board. The CSV, Markdown, terminal,
``report.html``, ``recommend`` and ``compare`` are views of one :class:`Board`;
:func:`read_board` reads a finished run's board back from ``metrics.json`` (never from the
CSV, whose cells are text).

``metrics.json`` (format 2): ``ranked_by``, ``split``, ``has_dev``, ``notes``, each metric's
unit, direction and meaning, and the rows, numbers as numbers, ``null`` where a metric does
not apply, ``"inf"``/``"-inf"`` where it is infinite. Format 1 (no split fields) still reads.
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Any, overload

from ttcbench._files import atomic_write_text
from ttcbench._score.metrics import METRICS, metric_names
from ttcbench.errors import DataError

__all__ = ["FORMAT", "GAP_KEYS", "PROVENANCE_COLUMNS", "Board", "BoardRow", "find_metric",
           "read_board", "write_board"]

#: the version of metrics.json's layout
FORMAT = 2
#: where a row of a merged board comes from (``ttcbench leaderboard``)
PROVENANCE_COLUMNS = ("run", "created", "segmenter_distribution", "model_distribution")
#: the generalization gap's fields (test minus dev of the ranking metric, its interval, flag)
GAP_KEYS = ("gap", "gap_ci_lo", "gap_ci_hi", "gap_flag")
_PLACE = ("rank", "rank_range", "segmenter", "model", "sequences", "status",
          "p_worse_than_best")


def find_metric(name: str) -> str:
    """``name`` if it is a metric, else a :class:`~ttcbench.errors.DataError` with the nearest."""
    import difflib

    names = metric_names()
    if name in names:
        return name
    near = difflib.get_close_matches(name, names, n=3)
    hint = f"; did you mean {', '.join(near)}?" if near else ""
    raise DataError(f"no metric '{name}'{hint}")


@dataclass(frozen=True)
class BoardRow(Mapping[str, Any]):
    """One segmenter x model of a board.

    Read as a mapping, a row has the columns of ``leaderboard.csv``: the place fields, every
    metric, ``<metric>_ci_lo``/``_ci_hi`` for each interval, ``dev_<metric>`` and the gap
    fields, the provenance columns.
    """

    segmenter: str
    model: str
    status: str = "ok"
    rank: int = 0
    rank_range: str = ""
    sequences: int = 0
    #: every metric's value (nan: no such frames)
    metrics: Mapping[str, float] = field(default_factory=dict)
    #: the bootstrap interval (lo, hi) of the ranking metric and the metrics shown with one
    intervals: Mapping[str, tuple[float, float]] = field(default_factory=dict)
    p_worse_than_best: float = math.nan
    #: the dev split's value of the ranking metric and the gap fields (empty: no dev split)
    dev: Mapping[str, float] = field(default_factory=dict)
    provenance: Mapping[str, str] = field(default_factory=dict)

    @classmethod
    def from_columns(cls, row: Mapping[str, Any]) -> BoardRow:
        """A row from its columns (a scored row, as :func:`build_leaderboard` makes it)."""
        names = metric_names()
        return cls(
            segmenter=str(row["segmenter"]), model=str(row["model"]),
            status=str(row.get("status", "ok")), rank=int(row.get("rank") or 0),
            rank_range=str(row.get("rank_range") or int(row.get("rank") or 0) or ""),
            sequences=int(row.get("sequences", 0)),
            metrics={n: _float(row.get(n)) for n in names},
            intervals={n: (_float(row[f"{n}_ci_lo"]), _float(row[f"{n}_ci_hi"]))
                       for n in names if f"{n}_ci_lo" in row},
            p_worse_than_best=_float(row.get("p_worse_than_best")),
            dev={k: _float(v) for k, v in row.items()
                 if k.startswith("dev_") or k in GAP_KEYS},
            provenance={k: str(row[k]) for k in PROVENANCE_COLUMNS if k in row})

    def value(self, name: str) -> float:
        """Metric ``name``'s value (nan: no such frames); an unknown name is an error."""
        return self.metrics.get(find_metric(name), math.nan)

    def interval(self, name: str) -> tuple[float, float] | None:
        """The bootstrap interval of metric ``name``, if the row has a finite one."""
        iv = self.intervals.get(find_metric(name))
        return iv if iv is not None and all(math.isfinite(v) for v in iv) else None

    @cached_property
    def _columns(self) -> dict[str, Any]:
        # rank 0: an unranked board's row (nothing was scored), written as no rank
        cols: dict[str, Any] = {"rank": self.rank or "", "rank_range": self.rank_range,
                                "segmenter": self.segmenter, "model": self.model,
                                "sequences": self.sequences, "status": self.status}
        if not math.isnan(self.p_worse_than_best):
            cols["p_worse_than_best"] = self.p_worse_than_best
        cols.update(self.provenance)
        cols.update(self.metrics)
        for n, (lo, hi) in self.intervals.items():
            cols[f"{n}_ci_lo"], cols[f"{n}_ci_hi"] = lo, hi
        cols.update(self.dev)
        return cols

    def __getitem__(self, key: str) -> Any:
        return self._columns[key]

    def __iter__(self) -> Iterator[str]:
        return iter(self._columns)

    def __len__(self) -> int:
        return len(self._columns)

    def document(self) -> dict[str, Any]:
        """The row as ``metrics.json`` holds it."""
        place = {k: _json(self._columns[k]) for k in _PLACE if k in self._columns}
        return {**place, **{k: v for k, v in self.provenance.items()},
                "metrics": {n: _json(v) for n, v in self.metrics.items()},
                "intervals": {n: [_json(lo), _json(hi)] for n, (lo, hi) in
                              self.intervals.items()},
                "dev": {k: _json(v) for k, v in self.dev.items()}}

    @classmethod
    def from_document(cls, doc: Mapping[str, Any]) -> BoardRow:
        """A row of ``metrics.json`` back (see :meth:`document`)."""
        return cls(segmenter=str(doc["segmenter"]), model=str(doc["model"]),
                   status=str(doc.get("status", "ok")), rank=int(doc.get("rank") or 0),
                   rank_range=str(doc.get("rank_range") or doc.get("rank") or ""),
                   sequences=int(doc.get("sequences", 0)),
                   metrics={n: _float(v) for n, v in doc.get("metrics", {}).items()},
                   intervals={n: (_float(lo), _float(hi))
                              for n, (lo, hi) in doc.get("intervals", {}).items()},
                   p_worse_than_best=_float(doc.get("p_worse_than_best")),
                   dev={k: _float(v) for k, v in doc.get("dev", {}).items()},
                   provenance={k: str(doc[k]) for k in PROVENANCE_COLUMNS if k in doc})


@dataclass(frozen=True)
class Board(Sequence[BoardRow]):
    """The leaderboard: its rows best first, the metric they are ranked by, the notes to report.

    Every output of a board (its tables, plots, ``report.html``, ``run.json``) takes the
    ranking from ``ranked_by``: the configured metric, or the fallback when that one says
    nothing (:func:`~ttcbench._score.leaderboard.ranking_metric`).
    """

    rows: tuple[BoardRow, ...]
    ranked_by: str
    notes: tuple[str, ...] = ()
    #: the split the rows' metrics are computed on (``test``, or ``dev`` when the run has no
    #: test sequences); ``has_dev``: the rows also carry the dev score and the gap
    split: str = "test"
    has_dev: bool = False
    #: label -> why, of each policy that failed (its rows of warnings.csv say so too)
    failed_policies: Mapping[str, str] = field(default_factory=dict)
    #: False when nothing was scored (no frame with a true TTC: footage without ground
    #: truth): the rows are in config order with no rank, and no output names a best pair
    ranked: bool = True

    @overload
    def __getitem__(self, i: int) -> BoardRow: ...

    @overload
    def __getitem__(self, i: slice) -> Sequence[BoardRow]: ...

    def __getitem__(self, i: int | slice) -> BoardRow | Sequence[BoardRow]:
        return self.rows[i]

    def __len__(self) -> int:
        return len(self.rows)

    def columns(self, intervals: Sequence[str] = ()) -> tuple[str, ...]:
        """The columns of ``leaderboard.csv``, in order.

        ``intervals``: the metrics whose interval columns follow (the ranking metric first).
        """
        provenance = tuple(c for c in PROVENANCE_COLUMNS if any(c in r.provenance
                                                                  for r in self.rows))
        names = dict.fromkeys((self.ranked_by, *intervals))
        cis = tuple(f"{n}_ci_{end}" for n in names for end in ("lo", "hi"))
        gap = (f"dev_{self.ranked_by}", *GAP_KEYS) if self.has_dev else ()
        return (*_PLACE, *provenance, *metric_names(), *cis, *gap)

    def document(self) -> dict[str, Any]:
        """The board as ``metrics.json`` holds it."""
        return {"format": FORMAT, "ranked_by": self.ranked_by, "split": self.split,
                "has_dev": self.has_dev, "ranked": self.ranked, "notes": list(self.notes),
                "metrics": {m.name: {"unit": m.unit, "higher_is_better": m.higher_is_better,
                                     "count": m.count, "description": m.description}
                            for m in METRICS},
                "rows": [r.document() for r in self.rows]}

    @classmethod
    def from_document(cls, doc: Mapping[str, Any]) -> Board:
        """A board from ``metrics.json`` (format 1 or 2)."""
        if doc.get("format") not in (1, FORMAT):
            raise DataError(f"metrics.json of format {doc.get('format')!r}: this version "
                            f"reads formats 1 and {FORMAT}")
        return cls(tuple(BoardRow.from_document(r) for r in doc["rows"]),
                   find_metric(str(doc["ranked_by"])), tuple(doc.get("notes", ())),
                   split=str(doc.get("split", "test")), has_dev=bool(doc.get("has_dev")),
                   ranked=bool(doc.get("ranked", True)))


def write_board(out_dir: Path, board: Board) -> None:
    """Write ``out_dir/metrics.json``."""
    atomic_write_text(out_dir / "metrics.json",
                      json.dumps(board.document(), indent=1, allow_nan=False) + "\n")


def read_board(run_dir: Path) -> Board:
    """A finished run's board, from its ``metrics.json``; one line if it cannot be read."""
    path = run_dir / "metrics.json"
    try:
        return Board.from_document(json.loads(path.read_text(encoding="utf-8")))
    except FileNotFoundError:
        raise DataError(f"{run_dir}: not a finished run (no metrics.json)") from None
    except DataError as exc:
        raise DataError(f"{path}: {exc}") from None
    except (OSError, ValueError, KeyError, TypeError) as exc:
        raise DataError(f"{path}: not a board ttcbench wrote ({type(exc).__name__}: "
                        f"{exc})") from None


def _float(v: Any) -> float:
    if v is None or v == "":
        return math.nan
    try:
        return float(v)
    except (TypeError, ValueError):
        return math.nan


def _json(v: Any) -> Any:
    """A value as JSON holds it: null for nan, "inf"/"-inf", whole floats as ints."""
    if isinstance(v, bool) or v is None or isinstance(v, str):
        return v
    if isinstance(v, (int, float)):
        f = float(v)
        if math.isnan(f):
            return None
        if math.isinf(f):
            return "inf" if f > 0 else "-inf"
        return int(f) if f.is_integer() and abs(f) < 1e15 else f
    return str(v)
