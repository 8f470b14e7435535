"""``ttcbench report DIR``: a run's tables and plots rebuilt from its predictions.

The leaderboard, per-sequence table and plots are derived from the per-frame cells alone, so
they can be rebuilt from ``predictions.csv`` (plus ``timings.csv`` for costs and ``run.json``
for the metric options and the order of segmenters and models).
"""

from __future__ import annotations

from pathlib import Path

from ttcbench._finished.load import load_run, missing_predictions_hint, recorded_policies
from ttcbench._report.html import write_report_html
from ttcbench._report.writing import write_results
from ttcbench._run.outdir import OutputFolder
from ttcbench._score.board import Board
from ttcbench.errors import DataError

__all__ = ["rebuild"]


def rebuild(out_dir: Path, *, plots: str | None = None) -> Board:
    """Rebuild the tables and plots of ``out_dir`` from its predictions.

    ``plots`` is ``all``, ``summary`` or ``none``; by default the run's own setting.
    """
    preds = out_dir / "predictions.csv"
    if not preds.is_file():
        raise DataError(f"no predictions.csv in '{out_dir}'{missing_predictions_hint(out_dir)}")
    with OutputFolder(out_dir):
        return _rebuild(out_dir, preds, plots)


def _rebuild(out_dir: Path, preds: Path, plots: str | None) -> Board:
    loaded = load_run(out_dir)
    board = write_results(out_dir, loaded.cells, loaded.options, loaded.segmenters,
                          loaded.models, plots=plots or loaded.record.plots(), timings=False,
                          failed=loaded.record.failures(),
                          policies=recorded_policies(loaded.record))
    write_report_html(out_dir, loaded.record)
    return board
