"""Publishing a run folder: the tables, plots, ``run.json`` and ``report.html``, in one order.

A run, ``ttcbench report`` (a rebuild) and ``ttcbench leaderboard`` (a merge) each describe
what they publish as a :class:`Publication`; :func:`publish` writes it. The order matters:
the board first (``run.json`` records its ranking metric and notes), then ``run.json``, then
``report.html``, which reads both. Whatever fails after the cells have run loses none of them:
the failing output is named in one line (:class:`~ttcbench.errors.OutputError`) with what
finishes the folder without running anything again.
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ttcbench._cell import Cells
from ttcbench._files import write_json
from ttcbench._record import RunRecord
from ttcbench._report.html import write_report_html
from ttcbench._report.writing import write_results
from ttcbench._score.board import Board
from ttcbench._score.metrics import MetricsOptions
from ttcbench._score.policies import PolicyMaker
from ttcbench._yaml import clip
from ttcbench.errors import OutputError, TTCBenchError

__all__ = ["Publication", "publish"]


@dataclass(frozen=True, kw_only=True)
class Publication:
    """What a run folder is published from.

    Attributes
    ----------
    cells : Cells
        Every scored cell.
    options : MetricsOptions
        The metrics' options (horizon, lead times, ranking metric).
    segmenters, models : sequence of str
        Labels, in the order the board lists them.
    record : callable
        The run's record given its board (the record holds the board's ranking metric and
        notes).
    plots : str
        ``all``, ``summary`` or ``none``.
    failed : mapping
        (segmenter, model) -> status of the pairs with failed cells.
    policies : sequence
        (label, maker) of the warning policies.
    provenance : mapping, optional
        Per-pair columns of a merged board (the run, its date, the distributions).
    write_cells : bool
        Write ``predictions.csv`` and ``timings.csv`` (False when they are what was read).
    thumbnails : mapping
        Frames of each sequence for the box figures.
    sequences_drawn : bool
        The jobs drew the sequence figures already.
    recover : str
        What finishes the folder if an output fails (said in the error).
    """

    cells: Cells
    options: MetricsOptions
    segmenters: Sequence[str]
    models: Sequence[str]
    record: Callable[[Board], RunRecord]
    plots: str = "all"
    failed: Mapping[tuple[str, str], str] = field(default_factory=dict)
    policies: Sequence[tuple[str, PolicyMaker]] = ()
    provenance: Mapping[tuple[str, str], Mapping[str, Any]] | None = None
    write_cells: bool = True
    thumbnails: Mapping[str, Mapping[int, tuple[Any, float]]] = field(default_factory=dict)
    sequences_drawn: bool = False
    recover: str = "run it again"


def publish(out_dir: Path, pub: Publication) -> Board:
    """Write the tables, plots, ``run.json`` and ``report.html`` of ``pub`` into ``out_dir``.

    Returns the board. Raises :class:`~ttcbench.errors.OutputError` naming the output that
    failed (everything written before it stays).
    """
    with _kept("the tables and plots", pub.recover):
        board = write_results(out_dir, pub.cells, pub.options, pub.segmenters, pub.models,
                              plots=pub.plots, failed=pub.failed, timings=pub.write_cells,
                              thumbnails=pub.thumbnails, sequences_drawn=pub.sequences_drawn,
                              policies=pub.policies, provenance=pub.provenance)
    with _kept("run.json", pub.recover):
        record = pub.record(board)
        write_json(out_dir / "run.json", record.to_json())
    with _kept("report.html", f"'ttcbench report {out_dir}' rebuilds it"):
        write_report_html(out_dir, record, board)
    return board


@contextlib.contextmanager
def _kept(what: str, recover: str) -> Iterator[None]:
    """An output that fails names itself and how to finish.

    Bad input, a full disk (the CLI's own line) and an interrupt pass as they are.
    """
    try:
        yield
    except (TTCBenchError, OSError, KeyboardInterrupt):
        raise
    except Exception as exc:
        raise OutputError(f"writing {what} failed ({type(exc).__name__}: {clip(str(exc), 160)}); "
                          f"{recover}") from exc
