"""A sequence's job cut into its cells, and their results joined again.

A worker runs a whole sequence: every segmenter, then every model on each series. A plugin
that ends its worker's process (``os._exit``, a segfault, an out-of-memory kill) takes the
other plugins' cells of that sequence with it. When a job's worker has died twice the pool
runs the job again one cell to a job (:func:`cells_of`); the stored cells and the measurement
cache make the reruns cheap, only the cells whose plugin kills its process fail, and
:func:`joined` makes the one result of the sequence the runner expects.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace

from ttcbench._cell import CellKey
from ttcbench._run.jobs import JobResult, SequenceJob, draw_sequence

__all__ = ["Pieces", "cells_of", "joined"]


def cells_of(job: SequenceJob) -> list[SequenceJob]:
    """One job per (segmenter, model) cell of ``job``, in config order.

    None draws figures: a figure shows every cell of the sequence (:func:`joined` draws them).
    """
    resume = job.cells_dir is not None  # a cell finished by an earlier attempt is loaded
    return [replace(job, segmenters=(s,), models=(m,), resume=resume, plots_dir=None)
            for s in job.segmenters for m in job.models]


class Pieces:
    """The jobs an executor cut into cells, and their cells' results as they arrive."""

    def __init__(self, jobs: Sequence[SequenceJob]) -> None:
        self.jobs = jobs
        self._cells: dict[int, list[SequenceJob]] = {}
        self._results: dict[int, list[JobResult | None]] = {}

    def cut(self, i: int) -> list[SequenceJob] | None:
        """Job ``i`` as its cells' jobs (to run now); None when it is one cell already."""
        job = self.jobs[i]
        if len(job.segmenters) * len(job.models) == 1:
            return None
        self._cells[i] = cells_of(job)
        self._results[i] = [None] * len(self._cells[i])
        return self._cells[i]

    def cell(self, i: int, c: int) -> SequenceJob:
        """The ``c``-th cell's job of job ``i``."""
        return self._cells[i][c]

    def size(self, i: int) -> int:
        """How many cells job ``i`` was cut into."""
        return len(self._cells[i])

    def add(self, i: int, c: int, res: JobResult) -> JobResult | None:
        """Cell ``c`` of job ``i`` is done: job ``i``'s joined result once its last is in."""
        results = self._results[i]
        results[c] = res
        done = [r for r in results if r is not None]
        if len(done) < len(results):
            return None
        del self._results[i], self._cells[i]
        return joined(self.jobs[i], done)


def joined(job: SequenceJob, parts: list[JobResult]) -> JobResult:
    """The result of ``job`` from the results of its cells' jobs (:func:`cells_of`).

    Cells in config order, failures in the parts' order, the source's notes once, times
    summed; the sequence's figures drawn here when ``job`` was to draw them.
    """
    out = JobResult(job.sequence)
    for part in parts:
        out.cells.update(part.cells)
        out.failures += part.failures
        out.thumbnails.update(part.thumbnails)
        out.notes += [n for n in part.notes if n not in out.notes]
        for step, s in part.seconds.items():
            out.seconds[step] = out.seconds.get(step, 0.0) + s
    order = [CellKey(job.sequence, s.label, m.label) for s in job.segmenters for m in job.models]
    out.cells = {k: out.cells[k] for k in order if k in out.cells}
    if job.plots_dir is not None and out.cells:
        draw_sequence(job, out)
    return out
