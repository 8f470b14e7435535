"""``ttcbench report DIR``: a run's tables and plots rebuilt from its predictions.

The leaderboard, per-sequence table and plots are derived from the per-frame cells alone, so
they can be rebuilt from ``predictions.parquet`` (or ``predictions.csv`` with ``timings.csv``
for costs) and ``run.json`` (the metric options and the order of segmenters and models).
``run.json`` is written again with the new board's ranking metric and notes.
"""

from __future__ import annotations

from pathlib import Path

from ttcbench._finished.load import load_run, predictions_file, recorded_policies
from ttcbench._record import RunRecord
from ttcbench._report.publish import Publication, publish
from ttcbench._run.outdir import OutputFolder
from ttcbench._score.board import Board, read_board
from ttcbench.errors import DataError

__all__ = ["rebuild"]


def rebuild(out_dir: Path, *, plots: str | None = None) -> Board:
    """Rebuild the tables and plots of ``out_dir`` from its predictions.

    ``plots`` is ``all``, ``summary`` or ``none``; by default the run's own setting.
    """
    preds = predictions_file(out_dir)
    with OutputFolder(out_dir):
        return _rebuild(out_dir, preds, plots)


def _rebuild(out_dir: Path, preds: Path, plots: str | None) -> Board:
    loaded = load_run(out_dir)
    try:
        before = read_board(out_dir).notes
    except DataError:
        before = ()  # no board yet (a run that failed at its end): no notes of it to replace
    jobs_notes = [n for n in loaded.record.notes if n not in before]

    def record(board: Board) -> RunRecord:
        # the record is rewritten too: its ranking metric and the board's notes are the new
        # board's (a run.json kept as it was would describe the board before the rebuild)
        return loaded.record.model_copy(update={
            "ranked_by": board.ranked_by, "notes": jobs_notes + list(board.notes)})

    return publish(out_dir, Publication(
        cells=loaded.cells, options=loaded.options, segmenters=loaded.segmenters,
        models=loaded.models, record=record, plots=plots or loaded.record.plots(),
        failed=loaded.record.failures(), policies=recorded_policies(loaded.record),
        write_cells=False, recover=f"'{preds}' is as it was: 'ttcbench report {out_dir}' "
                                   "rebuilds the rest once fixed"))
