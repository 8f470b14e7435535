"""``metrics.json`` and ``summary.txt``: the board for programs and for a quick look.

``metrics.json`` holds every row of the leaderboard with every metric, typed: numbers as
numbers, ``null`` where a metric does not apply (no such frames), the string ``"inf"`` where
it is infinite (a convergence that never came, a forecast of no contact), and each metric's
unit, direction and meaning, so a script needs no column-name conventions. ``summary.txt`` is
the table the terminal shows, every row.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from ttcbench._files import atomic_write_text
from ttcbench._score.metrics import METRICS
from ttcbench._score.terminal import summary_table

__all__ = ["FORMAT", "metrics_document", "write_typed"]

#: the version of metrics.json's layout
FORMAT = 1
_KEYS = ("rank", "rank_range", "segmenter", "model", "sequences", "status", "p_worse_than_best",
         "run", "created", "segmenter_distribution", "model_distribution")


def _value(v: Any) -> Any:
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


def metrics_document(board: Sequence[Mapping[str, Any]], ranked_by: str,
                     notes: Sequence[str] = ()) -> dict[str, Any]:
    """The board as ``metrics.json`` holds it."""
    names = [m.name for m in METRICS]
    rows = []
    for r in board:
        row = {k: _value(r[k]) for k in _KEYS if k in r}
        row["metrics"] = {n: _value(r.get(n)) for n in names}
        row["intervals"] = {n: [_value(r[f"{n}_ci_lo"]), _value(r[f"{n}_ci_hi"])]
                            for n in names if f"{n}_ci_lo" in r}
        rows.append(row)
    return {"format": FORMAT, "ranked_by": ranked_by, "notes": list(notes),
            "metrics": {m.name: {"unit": m.unit, "higher_is_better": m.higher_is_better,
                                 "count": m.count, "description": m.description}
                        for m in METRICS},
            "rows": rows}


def write_typed(out_dir: Path, board: Sequence[Mapping[str, Any]], ranked_by: str,
                notes: Sequence[str] = ()) -> None:
    """Write ``metrics.json`` and ``summary.txt`` into ``out_dir``."""
    doc = metrics_document(board, ranked_by, notes)
    atomic_write_text(out_dir / "metrics.json", json.dumps(doc, indent=1, allow_nan=False)
                      + "\n")
    atomic_write_text(out_dir / "summary.txt", summary_table(board, ranked_by))
