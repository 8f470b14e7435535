"""The unit of parallel work: one sequence with every segmenter and model.

A :class:`SequenceJob` holds only picklable things (the source instance, plugin classes and
plain parameters), so executors can run it in another process or on a cluster.
"""

from __future__ import annotations

import time
import traceback
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from ttcbench._api.interfaces import Segmenter, SizeModel, Source
from ttcbench._api.values import Target
from ttcbench._cell import SIZE_MEAS, Cell, CellKey, CellMeta, Costs
from ttcbench._process.deadline import Budget, auto_cell_timeout
from ttcbench._run.pipeline import (
    MeasurementSeries,
    ModelSeries,
    SegmenterError,
    run_model,
    segment_sequence,
    truth_columns,
    truth_for,
)
from ttcbench._run.resolve import PluginSpec, RunConfig
from ttcbench._run.store import (
    cell_key,
    code_digest,
    load_cell,
    load_series,
    save_cell,
    save_series,
    segmentation_key,
)

__all__ = ["CellFailure", "JobResult", "SequenceJob", "all_stored", "draw_sequence", "jobs_of",
           "run_job"]


@dataclass(frozen=True)
class SequenceJob:
    """One sequence, the plugins to run on it, and where results are stored.

    ``cache_dir`` holds measurement series (segment once, reused by later runs);
    ``cells_dir`` receives every finished cell as it completes; with ``resume`` the cells
    already there are loaded instead of computed.
    """

    sequence: str
    meta: CellMeta
    source: Source
    target: Target
    segmenters: tuple[PluginSpec[Segmenter], ...]
    models: tuple[PluginSpec[SizeModel], ...]
    horizon: int
    cache_dir: Path | None = None
    cells_dir: Path | None = None
    resume: bool = False
    #: limit of one plugin's time on the sequence, s (None: none)
    cell_timeout_s: float | None = None
    #: the run's folder, when the job draws its sequence's figures there itself
    plots_dir: Path | None = None
    #: (segmenter, model) labels drawn as the paper draws its filter (four panels)
    filter_figures: tuple[tuple[str, str], ...] = ()
    #: a model's parameters for one segmenter (``ttcbench run --params``: tuned per pair)
    pair_models: Mapping[tuple[str, str], PluginSpec[SizeModel]] = field(default_factory=dict)

    def model_for(self, segmenter: str, model: PluginSpec[SizeModel]) -> PluginSpec[SizeModel]:
        """The spec of ``model`` on ``segmenter``'s series (its pair's own, where tuned)."""
        return self.pair_models.get((segmenter, model.label), model)


@dataclass(frozen=True)
class CellFailure:
    """A cell whose plugin raised: what failed and the traceback."""

    key: CellKey
    plugin: str
    message: str
    traceback: str


@dataclass
class JobResult:
    """The cells of one sequence, in config order, its failures and where the time went."""

    sequence: str
    cells: dict[CellKey, Cell] = field(default_factory=dict)
    failures: list[CellFailure] = field(default_factory=list)
    seconds: dict[str, float] = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)
    #: frames kept for the box thumbnails (frame -> (downscaled image, scale)), when segmented
    thumbnails: dict[int, tuple[NDArray[np.uint8], float]] = field(default_factory=dict)


def jobs_of(config: RunConfig, *, cache_dir: Path | None = None, cells_dir: Path | None = None,
            resume: bool = False, plots_dir: Path | None = None) -> list[SequenceJob]:
    """One job per sequence of ``config``, each with its cells' time limit.

    The limit is the config's (:attr:`RunConfig.cell_limit`: seconds, ``auto``, scaled with
    the frames, or ``none``). With ``plots_dir`` each job draws its sequence's figures there.
    """
    limit = config.cell_limit
    segs, models = tuple(config.segmenters), tuple(config.models)
    return [SequenceJob(seq.name, seq.meta, seq.source, seq.target, segs, models,
                        config.metrics.horizon_frames, cache_dir, cells_dir, resume,
                        _seconds(limit, len(seq.source)), plots_dir,
                        tuple((f.segmenter, f.model) for f in config.output.filter_figures),
                        dict(config.pair_models))
            for seq in config.sequences]


def _seconds(limit: float | str, frames: int) -> float | None:
    """A job's limit in seconds (None: no limit)."""
    if limit == "auto":
        return auto_cell_timeout(frames)
    return None if limit == "none" else float(limit)


def _cell(key: CellKey, meta: CellMeta, series: MeasurementSeries, res: ModelSeries,
          truth: dict[str, NDArray[np.float64]]) -> Cell:
    data = {**series.frame_columns(), **series.columns, **res.columns,
            **truth_for(truth, series.extent)}
    return Cell(key, meta, data, Costs.of(series.seg_us, res.model_us))


def _failure(key: CellKey, plugin: str, exc: BaseException) -> CellFailure:
    return CellFailure(key, plugin, f"{type(exc).__name__}: {exc}",
                       "".join(traceback.format_exception(exc)))


def _measure(job: SequenceJob, wanted: list[PluginSpec[Segmenter]], keys: dict[str, str],
             out: JobResult, source_budget: Budget,
             on_frame: Callable[[int], None] | None = None) -> dict[str, MeasurementSeries]:
    """Measurement series of the ``wanted`` segmenters.

    From the cache where present, else by segmenting the sequence once with all the missing
    ones; a segmenter that raises (or exceeds its time limit) fails its cells.
    """
    series: dict[str, MeasurementSeries] = {}
    if job.cache_dir is not None:
        for seg in wanted:
            cached = load_series(job.cache_dir, keys[seg.label])
            if cached is not None:
                series[seg.label] = cached
    built: list[tuple[PluginSpec[Segmenter], Segmenter]] = []
    for seg in (s for s in wanted if s.label not in series):
        try:
            built.append((seg, seg.build(target=job.target)))
        except BaseException as exc:  # a third-party plugin may raise anything
            if isinstance(exc, KeyboardInterrupt):  # the user's, not the plugin's
                raise
            _fail_segmenter(job, seg.label, exc, out)
    while built:
        try:
            out.thumbnails.clear()
            budgets = [Budget(job.cell_timeout_s, f"segmenter '{seg.label}'")
                       for seg, _ in built]
            measured = segment_sequence(job.source, [s for _, s in built], out.thumbnails,
                                        budgets, on_frame, source_budget)
        except SegmenterError as exc:
            _fail_segmenter(job, built.pop(exc.index)[0].label, exc.cause, out)
            continue  # measure again with the segmenters that still work
        for (seg, _), ser in zip(built, measured, strict=True):
            series[seg.label] = ser
            if job.cache_dir is not None:
                save_series(job.cache_dir, keys[seg.label], ser)
        break
    return series


def _fail_segmenter(job: SequenceJob, label: str, exc: BaseException, out: JobResult) -> None:
    out.failures += [_failure(CellKey(job.sequence, label, m.label), f"segmenter '{label}'", exc)
                     for m in job.models]


def _keys(job: SequenceJob) -> tuple[dict[str, str], dict[tuple[str, str], str]]:
    """Content keys of the job's measurement series and of its cells."""
    seg_keys = {s.label: segmentation_key(job.source, job.target, s.cls.name, s.params,
                                          f"{s.version}+{code_digest(s.cls.__module__)}")
                for s in job.segmenters}
    store_keys = {(s.label, m.label): cell_key(seg_keys[s.label], m.cls.name,
                                              job.model_for(s.label, m).params,
                                              f"{m.version}+{code_digest(m.cls.__module__)}",
                                              job.horizon)
                  for s in job.segmenters for m in job.models}
    return seg_keys, store_keys


def all_stored(job: SequenceJob) -> bool:
    """Whether ``--resume`` finds every cell of ``job`` finished (nothing to compute)."""
    if not job.resume or job.cells_dir is None:
        return False
    try:  # the source's fingerprint is its code: a fault fails its cells in the job, not here
        _, store_keys = _keys(job)
    except Exception:
        return False
    return all((job.cells_dir / f"cell-{k}.npz").is_file() for k in store_keys.values())


def run_job(job: SequenceJob, on_frame: Callable[[int], None] | None = None) -> JobResult:
    """:func:`_run_job`, with a fault of the sequence's source failing only that sequence.

    A source that raises while its frames, ground truth, notes or camera are read (a bug, or
    bad input found only now: a short or negative ground truth) fails every cell of the
    sequence with one line naming the source, the same with every executor; the other
    sequences run.
    """
    try:
        return _run_job(job, on_frame)
    except BaseException as exc:  # a third-party source may raise anything
        if isinstance(exc, KeyboardInterrupt):  # the user's, not the source's
            raise
        return _source_failed(job, exc)


def _source_failed(job: SequenceJob, exc: BaseException) -> JobResult:
    from ttcbench.errors import TTCBenchError

    out = JobResult(job.sequence)
    # a source that failed while the run was set up stands in as a BrokenSource
    who = f"source '{getattr(job.source, 'source_name', job.source.name)}'"
    text = str(exc) if isinstance(exc, TTCBenchError) else f"{type(exc).__name__}: {exc}"
    tb = getattr(exc, "original", None) or "".join(traceback.format_exception(exc))
    out.failures = [CellFailure(CellKey(job.sequence, s.label, m.label), who,
                                " ".join(text.split())[:300], tb)
                    for s in job.segmenters for m in job.models]
    return out


def _run_job(job: SequenceJob, on_frame: Callable[[int], None] | None = None) -> JobResult:
    """Segment the sequence once per segmenter, then run every model on each series.

    Finished cells are stored as they complete (``cells_dir``), and with ``resume`` loaded
    instead of computed; measurements come from the cache when they are there. A plugin that
    raises fails only its own cells: they are recorded in ``failures`` with the traceback.
    ``on_frame(k)`` hears of each frame read, for progress.
    """
    out = JobResult(job.sequence)
    seg_keys, store_keys = _keys(job)
    done: dict[tuple[str, str], Cell] = {}
    if job.resume and job.cells_dir is not None:
        for pair, skey in store_keys.items():
            cell = load_cell(job.cells_dir, skey,
                             CellKey(job.sequence, *pair), job.meta)
            if cell is not None:
                done[pair] = cell
    wanted = [s for s in job.segmenters
              if any((s.label, m.label) not in done for m in job.models)]
    t0 = time.perf_counter()
    # the source is a plugin too: its time on the sequence (frames, ground truth, notes) is
    # limited as a segmenter's is, in this process as in a pool's worker
    source = Budget(job.cell_timeout_s, f"source '{job.source.name}'")
    series = _measure(job, wanted, seg_keys, out, source, on_frame) if wanted else {}
    # the source's own gaps are in its notes
    with source.running():
        missing = job.source.missing_frames()
    lost = max((ser.unreadable for ser in series.values()), default=0) - missing
    if lost > 0:
        out.notes.append(f"sequence '{job.sequence}': {lost} of {len(job.source)} frames "
                         "unreadable or of another size (treated as missing measurements)")
    for label, ser in series.items():
        if len(ser) and not np.isfinite(ser.columns[SIZE_MEAS.name]).any():
            roi = f" (target.roi {list(job.target.roi)})" if job.target.roi else ""
            out.notes.append(f"sequence '{job.sequence}': segmenter '{label}' detected nothing "
                             f"in any frame{roi}")
    out.seconds["segmentation"] = time.perf_counter() - t0
    t1 = time.perf_counter()
    with source.running():
        camera = job.source.camera
        truth = truth_columns(job.source) if wanted else {}
        notes = job.source.notes() if wanted else []
    out.notes += [f"sequence '{job.sequence}': {note}" for note in notes]
    for seg in job.segmenters:
        for model in job.models:
            pair = (seg.label, model.label)
            key = CellKey(job.sequence, seg.label, model.label)
            if pair in done:
                out.cells[key] = done[pair]
                continue
            if seg.label not in series:
                continue  # its segmenter failed
            try:
                with Budget(job.cell_timeout_s, f"model '{model.label}'").running():
                    res = run_model(series[seg.label],
                                    job.model_for(seg.label, model).build(camera), job.horizon)
            except BaseException as exc:  # a third-party plugin may raise anything
                if isinstance(exc, KeyboardInterrupt):  # the user's, not the plugin's
                    raise
                out.failures.append(_failure(key, f"model '{model.label}'", exc))
                continue
            cell = _cell(key, job.meta, series[seg.label], res, truth)
            if job.cells_dir is not None:
                save_cell(job.cells_dir, store_keys[pair], cell)
            out.cells[key] = cell
    out.seconds["models"] = time.perf_counter() - t1
    if job.plots_dir is not None and out.cells:
        draw_sequence(job, out)
    return out


def draw_sequence(job: SequenceJob, out: JobResult) -> None:
    """The sequence's figures into ``job.plots_dir``, from ``out``'s cells and thumbnails.

    Drawn by the job itself, in parallel with the other sequences' jobs; a failure is a note.
    """
    from ttcbench._report.plots import sequence_plots

    assert job.plots_dir is not None
    t0 = time.perf_counter()
    try:
        sequence_plots(job.plots_dir, out.cells, out.thumbnails,
                       filters=job.filter_figures, focal_px=job.source.camera.focal_px)
    except Exception as exc:  # a figure is not worth a run: say so, keep the results
        out.notes.append(f"sequence '{job.sequence}': its plots failed: "
                         f"{type(exc).__name__}: {exc}")
    out.thumbnails.clear()  # drawn: no need to send the frames back
    out.seconds["plots"] = time.perf_counter() - t0
