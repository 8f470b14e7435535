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
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ttcbench._cell import (
    BBOX_H,
    BBOX_W,
    BBOX_X,
    BBOX_Y,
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
from ttcbench._score.frames import cell_frame_errors

__all__ = ["plot_run"]
_INSET_FRAMES = 30


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _safe(name: str) -> str:
    """A file-name-safe slug of at most 60 characters (long labels end in a short hash)."""
    slug = re.sub(r"[^\w.-]+", "_", name)
    if len(slug) <= 60:
        return slug
    return f"{slug[:51]}-{hashlib.sha256(name.encode()).hexdigest()[:8]}"


def _save(fig: Any, path: Path) -> None:
    atomic_write(path, lambda fh: fig.savefig(fh, dpi=90, format="png"))


def _size_panel(ax: Any, cell: Cell, title: str) -> None:
    k = cell[FRAME]
    ax.plot(k, cell[SIZE_MEAS], ".", ms=2.5, color="0.55", label="measured")
    ax.plot(k, cell[SIZE], "-", lw=1.2, color="C0", label="filtered")
    if np.isfinite(cell[SIZE_TRUE]).any():
        ax.plot(k, cell[SIZE_TRUE], "--", lw=0.8, color="C2", label="true")
    ax.set_title(title, fontsize=8, loc="left")
    ax.set_ylabel("S' (px)", fontsize=8)
    ax.tick_params(labelsize=7)
    n = min(_INSET_FRAMES, len(k))
    if n > 3:
        inset = ax.inset_axes([0.06, 0.5, 0.32, 0.42])
        inset.plot(k[:n], cell[SIZE_MEAS][:n], ".", ms=2.5, color="0.55")
        inset.plot(k[:n], cell[SIZE][:n], "-", lw=1.0, color="C0")
        inset.tick_params(labelsize=6)
    ax.legend(fontsize=6, loc="lower right")


def _ttc_panel(ax: Any, cell: Cell) -> None:
    k = cell[FRAME]
    ax.plot(k, cell.seconds(cell[TTC_TRUE]), "-", lw=1.0, color="k", label="true")
    pred = np.where(np.isfinite(cell[TTC_PRED]), cell[TTC_PRED], np.nan)
    ax.plot(k, cell.seconds(pred), "-", lw=1.0, color="C3", label="predicted")
    true = cell.seconds(cell[TTC_TRUE][np.isfinite(cell[TTC_TRUE])])
    top = 1.5 * float(true.max()) if true.size else 10.0
    ax.set_ylim(0, max(top, 1.0))
    ax.set_ylabel("TTC (s)", fontsize=8)
    ax.tick_params(labelsize=7)
    ax.legend(fontsize=6, loc="upper right")


def _sequence_figure(plt: Any, cells: Cells, seq: str, seg: str, out: Path) -> None:
    mine = [(k.model, c) for k, c in cells.items() if (k.sequence, k.segmenter) == (seq, seg)]
    fig, axes = plt.subplots(len(mine), 2, figsize=(10, 2.1 * len(mine) + 0.4),
                             squeeze=False, sharex=True)
    for row, (model, cols) in enumerate(mine):
        _size_panel(axes[row][0], cols, f"{seq} / {seg} / {model}")
        _ttc_panel(axes[row][1], cols)
    axes[-1][0].set_xlabel("frame", fontsize=8)
    axes[-1][1].set_xlabel("frame", fontsize=8)
    fig.tight_layout()
    _save(fig, out / f"{_safe(seq)}__{_safe(seg)}.png")
    plt.close(fig)


def _rte_vs_lead(plt: Any, cells: Cells, out: Path) -> None:
    pairs = list(dict.fromkeys((k.segmenter, k.model) for k in cells))
    edges = np.arange(0.0, 10.25, 0.5)
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for seg, model in pairs:
        rte, lead = [], []
        for k, c in cells.items():
            if (k.segmenter, k.model) == (seg, model):
                rte.append(cell_frame_errors(c))
                lead.append(c.seconds(c[TTC_TRUE]))
        r, t = np.concatenate(rte), np.concatenate(lead)
        centres, medians = [], []
        for lo, hi in itertools.pairwise(edges):
            sel = np.isfinite(r) & (t >= lo) & (t < hi)
            if sel.sum() >= 3:
                centres.append((lo + hi) / 2)
                medians.append(float(np.median(r[sel])))
        if centres:
            ax.plot(centres, medians, "-o", ms=3, lw=1.2, label=f"{seg} / {model}")
    ax.set_xlabel("true time to contact (s)")
    ax.set_ylabel("median relative TTC error")
    ax.set_yscale("log")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    _save(fig, out / "rte_vs_lead.png")
    plt.close(fig)


def _leaderboard(plt: Any, board: Sequence[Mapping[str, Any]], metric: str, out: Path) -> None:
    rows = [r for r in board if isinstance(r.get(metric), float) and math.isfinite(r[metric])]
    fig, ax = plt.subplots(figsize=(8, 0.35 * max(len(rows), 1) + 1.2))
    labels = [f"{r['segmenter']} / {r['model']}" for r in rows]
    ax.barh(range(len(rows)), [float(r[metric]) for r in rows], color="C0")
    ax.set_yticks(range(len(rows)), labels, fontsize=8)
    ax.invert_yaxis()
    ax.set_xlabel(metric)
    ax.grid(axis="x", alpha=0.3)
    fig.tight_layout()
    _save(fig, out / "leaderboard.png")
    plt.close(fig)


def _boxes_figure(cell: Cell, frames: Mapping[int, tuple[Any, float]], path: Path) -> None:
    """The kept frames side by side, each with the measured box and size drawn on it."""
    import cv2

    tiles = []
    for k, (img, scale) in sorted(frames.items()):
        tile = np.ascontiguousarray(img.copy())
        x, y, w, h = (float(cell[c][k]) * scale for c in (BBOX_X, BBOX_Y, BBOX_W, BBOX_H))
        size = float(cell[SIZE_MEAS][k])
        if np.isfinite([x, y, w, h]).all():
            cv2.rectangle(tile, (round(x), round(y)), (round(x + w), round(y + h)),
                          (0, 255, 0), 2)
        label = f"frame {k}: " + (f"S' {size:.1f} px" if np.isfinite(size) else "not found")
        for colour, thick in (((0, 0, 0), 3), ((255, 255, 255), 1)):  # outlined: any background
            cv2.putText(tile, label, (4, 14), cv2.FONT_HERSHEY_SIMPLEX, 0.4, colour, thick,
                        cv2.LINE_AA)
        tiles.append(tile)
    height = max(t.shape[0] for t in tiles)
    tiles = [np.pad(t, ((0, height - t.shape[0]), (0, 2), (0, 0))) for t in tiles]
    ok, jpg = cv2.imencode(".jpg", np.hstack(tiles), [cv2.IMWRITE_JPEG_QUALITY, 85])
    if ok:
        atomic_write(path, lambda fh: fh.write(jpg.tobytes()))


def plot_run(out_dir: Path, cells: Cells, board: Sequence[Mapping[str, Any]], metric: str,
             *, per_sequence: bool = True,
             thumbnails: Mapping[str, Mapping[int, tuple[Any, float]]] | None = None,
             ) -> list[Path]:
    """Write the run's plots under ``out_dir/plots`` and return their paths."""
    plt = _pyplot()
    out = out_dir / "plots"
    out.mkdir(parents=True, exist_ok=True)
    thumbnails = thumbnails or {}
    for seq, seg in dict.fromkeys((k.sequence, k.segmenter) for k in cells):
        frames = thumbnails.get(seq) if per_sequence else None
        if frames:
            cell = next(c for k, c in cells.items() if (k.sequence, k.segmenter) == (seq, seg))
            _boxes_figure(cell, frames, out / f"{_safe(seq)}__{_safe(seg)}__boxes.jpg")
        if per_sequence:
            _sequence_figure(plt, cells, seq, seg, out)
    if cells:
        _rte_vs_lead(plt, cells, out)
    _leaderboard(plt, board, metric, out)
    return sorted([*out.glob("*.png"), *out.glob("*.jpg")])
