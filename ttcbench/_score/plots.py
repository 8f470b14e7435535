"""Plots of a run (matplotlib, Agg backend), written under ``DIR/plots/``.

- ``<sequence>__<segmenter>.png``: per model, the measured and filtered size over frames with
  an inset of the first frames (as in the paper's Figs. 8-9), and the predicted vs true TTC;
- ``rte_vs_lead.png``: median RTE against the true time to contact, every model on one chart;
- ``leaderboard.png``: the ranking metric of every segmenter x model as bars.
"""

from __future__ import annotations

import itertools
import math
import re
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ttcbench._files import atomic_write
from ttcbench._score.metrics import cell_frame_errors

__all__ = ["plot_run"]

Cells = Mapping[tuple[str, str, str], Mapping[str, NDArray[np.float64]]]
_INSET_FRAMES = 30


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _safe(name: str) -> str:
    return re.sub(r"[^\w.-]+", "_", name)


def _save(fig: Any, path: Path) -> None:
    atomic_write(path, lambda fh: fig.savefig(fh, dpi=90, format="png"))


def _size_panel(ax: Any, cols: Mapping[str, NDArray[np.float64]], title: str) -> None:
    k = cols["frame"]
    ax.plot(k, cols["size_meas"], ".", ms=2.5, color="0.55", label="measured")
    ax.plot(k, cols["size"], "-", lw=1.2, color="C0", label="filtered")
    if np.isfinite(cols["size_px_true"]).any():
        ax.plot(k, cols["size_px_true"], "--", lw=0.8, color="C2", label="true")
    ax.set_title(title, fontsize=8, loc="left")
    ax.set_ylabel("S' (px)", fontsize=8)
    ax.tick_params(labelsize=7)
    n = min(_INSET_FRAMES, len(k))
    if n > 3:
        inset = ax.inset_axes([0.06, 0.5, 0.32, 0.42])
        inset.plot(k[:n], cols["size_meas"][:n], ".", ms=2.5, color="0.55")
        inset.plot(k[:n], cols["size"][:n], "-", lw=1.0, color="C0")
        inset.tick_params(labelsize=6)
    ax.legend(fontsize=6, loc="lower right")


def _ttc_panel(ax: Any, cols: Mapping[str, NDArray[np.float64]]) -> None:
    k, fps = cols["frame"], float(cols["fps"][0])
    ax.plot(k, cols["ttc_frames_true"] / fps, "-", lw=1.0, color="k", label="true")
    pred = np.where(np.isfinite(cols["ttc_frames_pred"]), cols["ttc_frames_pred"], np.nan)
    ax.plot(k, pred / fps, "-", lw=1.0, color="C3", label="predicted")
    true = cols["ttc_frames_true"][np.isfinite(cols["ttc_frames_true"])] / fps
    top = 1.5 * float(true.max()) if true.size else 10.0
    ax.set_ylim(0, max(top, 1.0))
    ax.set_ylabel("TTC (s)", fontsize=8)
    ax.tick_params(labelsize=7)
    ax.legend(fontsize=6, loc="upper right")


def _sequence_figure(plt: Any, cells: Cells, seq: str, seg: str, out: Path) -> None:
    mine = [(m, c) for (s, g, m), c in cells.items() if s == seq and g == seg]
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
    pairs = sorted({(g, m) for _, g, m in cells}, key=lambda p: list(cells).index(
        next(k for k in cells if k[1:] == p)))
    edges = np.arange(0.0, 10.25, 0.5)
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for seg, model in pairs:
        rte, lead = [], []
        for (_, g, m), c in cells.items():
            if (g, m) == (seg, model):
                rte.append(cell_frame_errors(c))
                lead.append(c["ttc_frames_true"] / c["fps"])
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


def plot_run(out_dir: Path, cells: Cells, board: Sequence[Mapping[str, Any]], metric: str,
             *, per_sequence: bool = True) -> list[Path]:
    """Write the run's plots under ``out_dir/plots`` and return their paths."""
    plt = _pyplot()
    out = out_dir / "plots"
    out.mkdir(parents=True, exist_ok=True)
    if per_sequence:
        for seq, seg in dict.fromkeys((s, g) for s, g, _ in cells):
            _sequence_figure(plt, cells, seq, seg, out)
    if cells:
        _rte_vs_lead(plt, cells, out)
    _leaderboard(plt, board, metric, out)
    return sorted(out.glob("*.png"))
