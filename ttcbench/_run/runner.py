"""The benchmark runner: every sequence x segmenter x model, scored and written out.

Each sequence is one job: its frames are read once, every segmenter measures them, and each
measurement series is reused by every model. Jobs run in this process or in worker processes
(:mod:`ttcbench._run.executors`); the results are merged in config order, so every executor writes
the same predictions.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from ttcbench._cell import Cell, CellKey
from ttcbench._files import atomic_write_text
from ttcbench._record import ExecutorInfo, RunRecord
from ttcbench._report.plots import figure_stem, filter_stem
from ttcbench._report.publish import Publication, publish
from ttcbench._run.executors import execute
from ttcbench._run.jobs import CellFailure, JobResult, jobs_of
from ttcbench._run.options import ExecOptions, Execution
from ttcbench._run.outdir import OutputFolder
from ttcbench._run.provenance import provenance
from ttcbench._run.resolve import RunConfig
from ttcbench._run.store import clean_partial_files
from ttcbench._score.board import Board
from ttcbench.errors import ConfigError

__all__ = ["RunResult", "run"]


@dataclass
class RunResult:
    """What a run produced: per-cell columns, the ranked leaderboard, timings."""

    out_dir: Path
    cells: dict[CellKey, Cell]
    leaderboard: Board
    timings: dict[str, float] = field(default_factory=dict)
    failures: list[CellFailure] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)


def run(config: RunConfig, out_dir: Path, options: ExecOptions | None = None, *,
        versions: dict[str, str] | None = None,
        progress: Callable[[int, str], None] | None = None,
        on_frames: Callable[[str, int], None] | None = None,
        on_step: Callable[[str], None] | None = None) -> RunResult:
    """Run every cell of ``config`` and write the outputs into ``out_dir``.

    Parameters
    ----------
    config : RunConfig
        A validated configuration (see :func:`ttcbench._run.resolve.load_config`).
    out_dir : Path
        Output folder, created if needed.
    options : ExecOptions, optional
        How to execute (workers, executor, time limit, plots, resume, cache); default:
        :class:`~ttcbench._run.options.ExecOptions` ().
    versions : dict, optional
        Plugin distribution versions for the provenance record.
    progress : callable, optional
        Called as ``progress(cells_done, label)`` when a sequence finishes.
    on_frames : callable, optional
        Called as ``on_frames(sequence, k)`` as a sequence's frames are read (k so far).
    on_step : callable, optional
        Called with the name of each step after the cells (scoring, the report).
    """
    options = options or ExecOptions()
    t_start = time.perf_counter()
    per_seq = len(config.segmenters) * len(config.models)

    def done(res: JobResult) -> None:
        if progress is not None:
            progress(per_seq, res.sequence)

    cache_dir = options.cache_dir
    if cache_dir is not None and cache_dir.exists() and not cache_dir.is_dir():
        raise ConfigError(f"--cache-dir '{cache_dir}' exists and is not a directory")
    with OutputFolder(out_dir) as folder:
        folder.begin(config.raw, options.resume)
        clean_partial_files(out_dir)  # left by a run that was killed
        return _run_locked(config, folder, done, options, versions=versions, t_start=t_start,
                           on_frames=on_frames, on_step=on_step or (lambda _: None))


def _run_locked(config: RunConfig, folder: OutputFolder, done: Callable[[JobResult], None],
                options: ExecOptions, *, versions: dict[str, str] | None, t_start: float,
                on_frames: Callable[[str, int], None] | None,
                on_step: Callable[[str], None]) -> RunResult:
    out_dir = folder.path
    ex = Execution.of(options, config, out_dir)
    jobs = jobs_of(config, cache_dir=ex.cache_dir, cells_dir=ex.cells_dir, resume=ex.resume,
                   plots_dir=out_dir if ex.sequences_in_jobs else None)
    # matplotlib's import overlaps the pool's work (a rerun that only loads cells never
    # pools, and may draw nothing: figures are cached by content)
    results = execute(jobs, ex.workers, done, executor=ex.executor, address=ex.dask_address,
                      on_frames=on_frames, while_pooled=_warm_up if ex.plots != "none" else None)
    cells: dict[CellKey, Cell] = {}
    failures: list[CellFailure] = []
    notes: list[str] = []
    for res in results:
        cells.update(res.cells)
        failures += res.failures
        notes += res.notes
    t_cells = time.perf_counter()
    on_step("scoring" + (" and summary plots" if ex.plots != "none" else ""))
    failed = _failed_status(failures, len(config.sequences))
    folder.clear_stale(_figure_stems(config, cells) if ex.plots == "all" else None,
                       summary=ex.plots != "none")
    _write_errors(out_dir / "errors.log", failures)
    timings = {
        "segmentation": round(sum(r.seconds.get("segmentation", 0.0) for r in results), 3),
        "models": round(sum(r.seconds.get("models", 0.0) for r in results), 3),
        "cells_wall": round(t_cells - t_start, 3),
    }

    def record(board: Board) -> RunRecord:
        on_step("report.html")
        timings["total"] = round(time.perf_counter() - t_start, 3)
        return provenance(config, timings, versions or {}, ex.workers, ranked_by=board.ranked_by,
                          notes=notes + list(board.notes), failed=failed,
                          executor=ExecutorInfo(kind=ex.executor, workers=ex.workers,
                                                resume=ex.resume,
                                                cached_measurements=ex.use_cache))

    board = publish(out_dir, Publication(
        cells=cells, options=config.metrics, segmenters=[s.label for s in config.segmenters],
        models=[m.label for m in config.models], record=record, plots=ex.plots, failed=failed,
        policies=[(p.label, p.build) for p in config.policies],
        thumbnails={r.sequence: r.thumbnails for r in results if r.thumbnails},
        sequences_drawn=ex.sequences_in_jobs,
        recover=f"the {len(cells)} finished cell(s) are kept in {ex.cells_dir}: rerun with "
                "--resume: no cell runs again"))
    return RunResult(out_dir, cells, board, timings, failures, notes)


def _warm_up() -> None:
    from ttcbench._report.plots import warm_up

    warm_up()


def _figure_stems(config: RunConfig, cells: dict[CellKey, Cell]) -> set[str]:
    """File-name stems of the sequence figures this run's cells have."""
    stems = set()
    filters = {(f.segmenter, f.model) for f in config.output.filter_figures}
    for k in cells:
        stem = figure_stem(k.sequence, k.segmenter)
        stems |= {stem, f"{stem}__boxes"}
        if (k.segmenter, k.model) in filters:
            stems.add(filter_stem(k.sequence, k.segmenter, k.model))
    return stems


def _failed_status(failures: list[CellFailure], n_sequences: int) -> dict[tuple[str, str], str]:
    """Leaderboard status of each segmenter x model that had failed cells."""
    by_pair: dict[tuple[str, str], list[CellFailure]] = {}
    for f in failures:
        by_pair.setdefault(f.key[1:], []).append(f)
    return {pair: f"failed on {len(fs)} of {n_sequences} sequences ({fs[0].key[0]}: "
                  f"{fs[0].plugin}: {fs[0].message})"[:300]
            for pair, fs in by_pair.items()}


def _write_errors(path: Path, failures: list[CellFailure]) -> None:
    """errors.log: one block per failed cell with its traceback (removed when none failed)."""
    if not failures:
        path.unlink(missing_ok=True)
        return
    blocks = [f"== {'/'.join(f.key)}: {f.plugin}: {f.message}\n{f.traceback}" for f in failures]
    atomic_write_text(path, "\n".join(blocks))
