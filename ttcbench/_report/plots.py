"""Plots of a run (matplotlib, Agg backend), written under ``DIR/plots/``.

- ``<sequence>__<segmenter>.png``: per model, the measured and filtered size over frames with
  an inset of the first frames (as in the paper's Figs. 8-9), and the predicted vs true TTC;
- ``rte_vs_lead.png``: median RTE against the true time to contact, every model on one chart;
- ``leaderboard.png``: the ranking metric of every segmenter x model as bars;
- ``<sequence>__<segmenter>__boxes.jpg``: the first, middle and last frames with the box the
  segmenter measured and its size, so that one sees at once what was measured (with
  ``plots: all``, by ``run``: ``report`` has no frames and keeps the ones drawn).
"""

from __future__ import annotations

import hashlib
import itertools
import math
import re
from collections.abc import Callable, Mapping, Sequence
from functools import partial
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from ttcbench._cell import (
    FRAME,
    SIZE,
    SIZE_MEAS,
    SIZE_TRUE,
    TTC_PRED,
    TTC_TRUE,
    Cell,
    Cells,
)
from ttcbench._files import atomic_write
from ttcbench._report.thumbnails import boxes_figure
from ttcbench._score.frames import cell_frame_errors
from ttcbench._score.grid import select

if TYPE_CHECKING:  # the workers draw sequence figures without the scoring tables
    from ttcbench._score.board import Board

FloatArray = NDArray[np.float64]

__all__ = ["figure_stem", "filter_figure", "filter_stem", "plot_run", "sequence_plots",
           "summary_plots", "warm_up"]
_INSET_FRAMES = 30


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def warm_up() -> None:
    """Import matplotlib now (half a second), while the pool's workers still compute cells."""
    _pyplot()


def _safe(name: str) -> str:
    """A file-name-safe slug of at most 60 characters (long labels end in a short hash)."""
    slug = re.sub(r"[^\w.-]+", "_", name)
    if len(slug) <= 60:
        return slug
    return f"{slug[:51]}-{hashlib.sha256(name.encode()).hexdigest()[:8]}"


def figure_stem(sequence: str, segmenter: str) -> str:
    """The file-name stem of a sequence's figures for one segmenter."""
    return f"{_safe(sequence)}__{_safe(segmenter)}"


def filter_stem(sequence: str, segmenter: str, model: str) -> str:
    """The file-name stem of a model's four-panel filter figure."""
    return f"{figure_stem(sequence, segmenter)}__{_safe(model)}__filter"


#: raster figures at print resolution: lines and labels stay sharp when zoomed
DPI = 150
#: pairs drawn on the error-against-lead chart: the best of the board (more lines would
#: reuse colours and hide each other)
TOP_PAIRS = 8


def _save(fig: Any, path: Path) -> None:
    atomic_write(path, lambda fh: fig.savefig(fh, dpi=DPI, format="png"))


def _size_panel(ax: Any, mine: list[tuple[str, Cell]], title: str) -> None:
    """Measured S' (one series per segmenter), every model's filtered S', the truth."""
    first = mine[0][1]
    k = first[FRAME]
    ax.plot(k, first[SIZE_MEAS], ".", ms=2.5, color="0.55", label="measured")
    for i, (model, cell) in enumerate(mine):
        ax.plot(k, cell[SIZE], "-", lw=1.0, color=f"C{i % 10}", label=model)
    if np.isfinite(first[SIZE_TRUE]).any():
        ax.plot(k, first[SIZE_TRUE], "--", lw=0.8, color="k", label="true")
    ax.set_title(title, fontsize=8, loc="left")
    ax.set_ylabel("S' (px)", fontsize=8)
    ax.set_xlabel("frame", fontsize=8)
    ax.tick_params(labelsize=7)
    n = min(_INSET_FRAMES, len(k))
    if n > 3:  # the first frames: how fast each filter settles (the paper's Figs. 8d, 9d)
        inset = ax.inset_axes([0.06, 0.52, 0.3, 0.4])
        inset.plot(k[:n], first[SIZE_MEAS][:n], ".", ms=2.5, color="0.55")
        for i, (_, cell) in enumerate(mine):
            inset.plot(k[:n], cell[SIZE][:n], "-", lw=0.8, color=f"C{i % 10}")
        inset.locator_params(nbins=3)
        inset.tick_params(labelsize=6)


def _ttc_panel(ax: Any, mine: list[tuple[str, Cell]]) -> None:
    """The true TTC and every model's forecast, s."""
    first = mine[0][1]
    k = first[FRAME]
    ax.plot(k, first.seconds(first[TTC_TRUE]), "-", lw=1.4, color="k", label="true")
    for i, (_, cell) in enumerate(mine):
        pred = np.where(np.isfinite(cell[TTC_PRED]), cell[TTC_PRED], np.nan)
        ax.plot(k, cell.seconds(pred), "-", lw=0.9, color=f"C{i % 10}")
    true = first.seconds(first[TTC_TRUE][np.isfinite(first[TTC_TRUE])])
    top = 1.5 * float(true.max()) if true.size else 10.0
    ax.set_ylim(0, max(top, 1.0))
    ax.set_ylabel("TTC (s)", fontsize=8)
    ax.set_xlabel("frame", fontsize=8)
    ax.tick_params(labelsize=7)


def _sequence_figure(plt: Any, cells: Cells, seq: str, seg: str, out: Path) -> None:
    """One sequence and segmenter: sizes and TTC of every model, overlaid."""
    mine = [(k.model, c) for k, c in cells.items() if (k.sequence, k.segmenter) == (seq, seg)]
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 3.8))
    _size_panel(left, mine, f"{seq} / {seg}")
    _ttc_panel(right, mine)
    # a fixed layout: tight_layout would cost more than the drawing itself
    fig.subplots_adjust(left=0.06, right=0.8, bottom=0.13, top=0.92, wspace=0.18)
    handles, labels = left.get_legend_handles_labels()
    fig.legend(handles, labels, loc="center right", fontsize=7, frameon=False)
    _save(fig, out / f"{figure_stem(seq, seg)}.png")
    plt.close(fig)


def _rte_vs_lead(plt: Any, cells: Cells, pairs: Sequence[tuple[str, str]], out: Path) -> None:
    """Median RTE per half-second of true TTC, for ``pairs`` (the board's best first)."""
    edges = np.arange(0.0, 10.25, 0.5)
    fig, ax = plt.subplots(figsize=(9, 4.5))
    styles = itertools.cycle(("-", "--"))
    for i, (seg, model) in enumerate(pairs):
        mine = [c for k, c in cells.items() if (k.segmenter, k.model) == (seg, model)]
        if not mine:
            continue
        r = np.concatenate([cell_frame_errors(c) for c in mine])
        t = np.concatenate([c.seconds(c[TTC_TRUE]) for c in mine])
        centres, medians = [], []
        for lo, hi in itertools.pairwise(edges):
            sel = np.isfinite(r) & (t >= lo) & (t < hi)
            if sel.sum() >= 3:
                centres.append((lo + hi) / 2)
                medians.append(float(np.median(r[sel])))
        if centres:
            ax.plot(centres, np.clip(medians, 1e-3, 10.0), next(styles), marker="o", ms=3,
                    lw=1.4, color=f"C{i % 10}", label=f"{i + 1}. {seg} / {model}")
    ax.set_xlabel("true time to contact (s)")
    ax.set_ylabel("median relative TTC error")
    ax.set_yscale("log")
    ax.set_ylim(1e-3, 10.0)  # below 0.1 % is exact, above 10x is useless: the rest is noise
    ax.grid(alpha=0.3)
    if ax.get_legend_handles_labels()[0]:  # no line when no frame falls in a bin
        ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False,
                  title=f"best {len(pairs)} pairs", title_fontsize=8)
    # a fixed layout: tight_layout costs another draw; the legend sits right of the axes
    fig.subplots_adjust(left=0.08, right=0.66, bottom=0.12, top=0.97)
    _save(fig, out / "rte_vs_lead.png")
    plt.close(fig)


def _calibration(plt: Any, cells: Cells, out: Path) -> None:
    """Empirical against nominal coverage of each model's intervals, over all its cells."""
    from ttcbench._score.coverage import CALIBRATION_LEVELS, interval_scores

    fig, ax = plt.subplots(figsize=(5.5, 5))
    ax.plot([0.4, 1.0], [0.4, 1.0], color="0.6", lw=1, ls="--", label="calibrated")
    for model in dict.fromkeys(k.model for k in cells):
        hits = [interval_scores(c).calibration for c in select(cells, model=model)]
        stacked = np.concatenate(hits) if hits else np.empty((0, len(CALIBRATION_LEVELS)))
        if len(stacked):
            ax.plot(CALIBRATION_LEVELS, stacked.mean(axis=0), "-o", ms=3, label=model)
    ax.set_xlabel("nominal coverage")
    ax.set_ylabel("share of approaching frames covered")
    ax.set_xlim(0.45, 1.0)
    ax.set_ylim(0.0, 1.02)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    fig.subplots_adjust(left=0.14, right=0.97, bottom=0.11, top=0.97)
    _save(fig, out / "calibration.png")
    plt.close(fig)


def _leaderboard(plt: Any, board: Sequence[Mapping[str, Any]], metric: str, out: Path) -> None:
    rows = [r for r in board if isinstance(r.get(metric), float) and math.isfinite(r[metric])]
    height = 0.35 * max(len(rows), 1) + 1.2
    fig, ax = plt.subplots(figsize=(8, height))
    labels = [f"{r['segmenter']} / {r['model']}" for r in rows]
    # room for the longest label at 8 pt (about 0.075 in a character), not tight_layout's
    # extra draw
    left = min(0.1 + 0.075 * max(map(len, labels), default=0) / 8, 0.7)
    fig.subplots_adjust(left=left, right=0.97, bottom=0.7 / height, top=1 - 0.2 / height)
    ax.barh(range(len(rows)), [float(r[metric]) for r in rows], color="C0")
    ax.set_yticks(range(len(rows)), labels, fontsize=8)
    ax.invert_yaxis()
    ax.set_xlabel(metric)
    positive = [float(r[metric]) for r in rows if float(r[metric]) > 0]
    if positive and max(positive) > 100 * min(positive):  # one failure would flatten the rest
        ax.set_xscale("log")
    ax.grid(axis="x", alpha=0.3)
    _save(fig, out / "leaderboard.png")
    plt.close(fig)


#: bump when a figure's look changes, so that cached figures are redrawn
_STYLE = 3
_KEY_COLUMNS = (FRAME, SIZE_MEAS, SIZE, SIZE_TRUE, TTC_PRED, TTC_TRUE)


def _digest(*parts: Any) -> str:
    """Content key of arrays and plain values (nested in tuples and lists)."""
    h = hashlib.sha256(repr(_STYLE).encode())

    def add(part: Any) -> None:
        if isinstance(part, np.ndarray):  # all non-finite alike, as drawn (and as in the CSV)
            h.update(np.where(np.isfinite(part), np.asarray(part, np.float64), np.nan).tobytes())
        elif isinstance(part, (tuple, list)):
            for p in part:
                add(p)
        else:
            h.update(repr(part).encode())

    add(parts)
    return h.hexdigest()[:24]


def _cells_key(cells: Cells) -> str:
    return _digest([(k.sequence, k.segmenter, k.model, c.meta.fps,
                     [c[col] for col in _KEY_COLUMNS]) for k, c in cells.items()])


def _cached(path: Path, key: str, draw: Callable[[], None]) -> bool:
    """Draw ``path`` unless it exists with the same content key; True if it was drawn."""
    stamp = path.with_name(f".{path.name}.key")
    try:
        if path.is_file() and stamp.read_text() == key:
            return False
    except OSError:
        pass
    draw()
    atomic_write(stamp, lambda fh: fh.write(key.encode()))
    return True


def sequence_plots(out_dir: Path, cells: Cells,
                   thumbnails: Mapping[int, tuple[Any, float]] | None = None, *,
                   filters: Sequence[tuple[str, str]] = (), focal_px: float | None = None,
                   ) -> list[Path]:
    """The figures of one sequence's cells.

    Each segmenter's sizes and TTCs, its boxes, and the paper's four filter panels of the
    ``filters`` (segmenter, model) pairs. Drawn by the job that computed the cells (in
    parallel with other sequences) and skipped when a figure of the same content is already
    there (``--resume``, ``report``).
    """
    out = out_dir / "plots"
    out.mkdir(parents=True, exist_ok=True)
    written = []
    plt: Any = None
    for seq, seg in dict.fromkeys((k.sequence, k.segmenter) for k in cells):
        mine = {k: c for k, c in cells.items() if (k.sequence, k.segmenter) == (seq, seg)}
        path = out / f"{figure_stem(seq, seg)}.png"
        key = _cells_key(mine)

        def draw(seq: str = seq, seg: str = seg) -> None:
            nonlocal plt
            plt = plt or _pyplot()
            _sequence_figure(plt, cells, seq, seg, out)

        _cached(path, key, draw)
        written.append(path)
        if thumbnails:
            cell = next(iter(mine.values()))
            boxes = out / f"{figure_stem(seq, seg)}__boxes.jpg"
            boxes_figure(cell, thumbnails, boxes)
            written.append(boxes)
    for k, cell in cells.items():
        if (k.segmenter, k.model) in filters:
            path = out / f"{filter_stem(k.sequence, k.segmenter, k.model)}.png"
            _cached(path, _digest(_cells_key({k: cell}), focal_px),
                    partial(filter_figure, cell, path, focal_px))
            written.append(path)
    return written


def summary_plots(out_dir: Path, cells: Cells, board: Board) -> list[Path]:
    """The run's summary charts: error against lead time, calibration, the leaderboard.

    The leaderboard chart shows the metric the board is ranked by (``board.ranked_by``).
    """
    metric = board.ranked_by
    out = out_dir / "plots"
    out.mkdir(parents=True, exist_ok=True)
    made = [out / "rte_vs_lead.png", out / "leaderboard.png"]
    if cells:
        key = _cells_key(cells)
        pairs = list(dict.fromkeys((str(r["segmenter"]), str(r["model"])) for r in board))
        pairs = pairs[:TOP_PAIRS]
        _cached(out / "rte_vs_lead.png", _digest(key, pairs),
                lambda: _rte_vs_lead(_pyplot(), cells, pairs, out))
        _cached(out / "calibration.png", key, lambda: _calibration(_pyplot(), cells, out))
        made.append(out / "calibration.png")
    shown = [(r["segmenter"], r["model"], r.get(metric)) for r in board]
    _cached(out / "leaderboard.png", _digest(metric, shown),
            lambda: _leaderboard(_pyplot(), board, metric, out))
    return made


def plot_run(out_dir: Path, cells: Cells, board: Board, *, per_sequence: bool = True,
             thumbnails: Mapping[str, Mapping[int, tuple[Any, float]]] | None = None,
             ) -> list[Path]:
    """Write the run's plots under ``out_dir/plots`` and return their paths."""
    thumbnails = thumbnails or {}
    if per_sequence:
        for seq in dict.fromkeys(k.sequence for k in cells):
            sequence_plots(out_dir, {k: c for k, c in cells.items() if k.sequence == seq},
                           thumbnails.get(seq))
    summary_plots(out_dir, cells, board)
    out = out_dir / "plots"
    return sorted([*out.glob("*.png"), *out.glob("*.jpg")])


def _noisiest_window(residual: FloatArray, width: int) -> int:
    """Start of the ``width`` frames where the measurements vary most about the filter."""
    r = np.where(np.isfinite(residual), residual, 0.0)
    if r.size <= width:
        return 0
    sq = np.convolve(r * r, np.ones(width), mode="valid")
    return int(np.argmax(sq))


def filter_figure(cell: Cell, path: Path, focal_px: float | None) -> None:
    """The paper's Figs. 8-9 for one cell: the apparent angle theta = 2 atan(S'/2f).

    (a) measured theta per frame; (b) the filtered theta over the measurements; (c) the
    30 frames where the measurements vary most about the filter, zoomed; (d) the first 30
    frames, the initial convergence. Without a focal length, S' in pixels instead.
    """
    plt = _pyplot()
    k = cell[FRAME]
    if focal_px:
        meas, filt = (2 * np.arctan(cell[c] / (2 * focal_px)) for c in (SIZE_MEAS, SIZE))
        unit = "theta (rad)"
    else:
        meas, filt, unit = cell[SIZE_MEAS], cell[SIZE], "S' (px)"
    fig, axes = plt.subplots(2, 2, figsize=(10, 6))
    (a, b), (c, d) = axes
    a.plot(k, meas, ".", ms=2.5, color="0.35")
    a.set_title("(a) measured", fontsize=9, loc="left")
    w = min(_INSET_FRAMES, len(k))
    start = _noisiest_window(meas - filt, w)
    for ax, sl, title in ((b, slice(None), "(b) filtered over measured"),
                          (c, slice(start, start + w), f"(c) noisiest {w} frames"),
                          (d, slice(0, w), f"(d) first {w} frames")):
        ax.plot(k[sl], meas[sl], ".", ms=3, color="0.55", label="measured")
        ax.plot(k[sl], filt[sl], "-", lw=1.2, color="C0", label="filtered")
        ax.set_title(title, fontsize=9, loc="left")
    b.legend(fontsize=7, loc="upper left")
    for ax in axes.ravel():
        ax.set_ylabel(unit, fontsize=8)
        ax.set_xlabel("frame", fontsize=8)
        ax.tick_params(labelsize=7)
    key = cell.key
    fig.suptitle(f"{key.sequence} / {key.segmenter} / {key.model}", fontsize=9)
    fig.subplots_adjust(left=0.08, right=0.98, bottom=0.09, top=0.9, hspace=0.45, wspace=0.25)
    _save(fig, path)
    plt.close(fig)
