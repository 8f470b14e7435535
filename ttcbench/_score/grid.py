"""The cell grid (sequence x segmenter x model): its rows, columns and slices."""

from __future__ import annotations

from ttcbench._cell import Cell, Cells

__all__ = ["row", "select"]


def select(cells: Cells, *, sequence: str | None = None, segmenter: str | None = None,
           model: str | None = None) -> list[Cell]:
    """The cells of a grid row, column or slice, in run order (None: any)."""
    return [c for k, c in cells.items()
            if (sequence is None or k.sequence == sequence)
            and (segmenter is None or k.segmenter == segmenter)
            and (model is None or k.model == model)]


def row(cells: Cells, segmenter: str, model: str) -> list[Cell]:
    """The cells of one segmenter x model (a leaderboard row), one per sequence."""
    return select(cells, segmenter=segmenter, model=model)
