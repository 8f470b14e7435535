"""``ttcbench bench`` items of the segmenters: what tracking saves, and their frame rates."""

from __future__ import annotations

import time
from collections.abc import Callable
from functools import partial

from ttcbench import Target
from ttcbench.bench import BenchContext, BenchRow

from .color import ColorSegmenter
from .contour import ContourSegmenter
from .direct import DirectSegmenter
from .expansion import ExpansionSegmenter
from .keypoints import KeypointsSegmenter

__all__ = ["segmenter_rates", "tracking_speedup"]


def _seconds(make: Callable[[], object], ctx: BenchContext, repeat: int = 3) -> float:
    """Least wall time of ``repeat`` passes over the frames with a fresh segmenter each."""
    best = float("inf")
    for _ in range(repeat):
        seg = make()
        t0 = time.perf_counter()
        for frame in ctx.frames:
            seg.segment(frame)  # type: ignore[attr-defined]
        best = min(best, time.perf_counter() - t0)
    return best


def tracking_speedup(ctx: BenchContext) -> list[BenchRow]:
    """Full-frame search in every frame (``track: false``) against the tracked window."""
    rows = []
    whole = Target(color=ctx.target.color)  # no ROI: the whole image, as before tracking
    for cls in (ColorSegmenter, ContourSegmenter):
        full = _seconds(partial(cls, whole, track=False), ctx)
        tracked = _seconds(partial(cls, whole), ctx)
        rows.append(BenchRow("4 tracking speed-up", f"{cls.name}: full frame / tracked "
                             f"({full * 1e3 / len(ctx.frames):.2f} / "
                             f"{tracked * 1e3 / len(ctx.frames):.2f} ms)", full / tracked,
                             "x", ">= 1.5", full / tracked >= 1.5))
    return rows


def segmenter_rates(ctx: BenchContext) -> list[BenchRow]:
    """Frames per second of the relative-scale segmenters alone (no decode), one core."""
    rows = []
    for cls in (KeypointsSegmenter, ExpansionSegmenter, DirectSegmenter):
        goal = cls.bench_fps_target
        fps = len(ctx.frames) / _seconds(partial(cls, ctx.target), ctx)
        rows.append(BenchRow("4 segmenter fps", cls.name, fps, "fps", f">= {goal:g}",
                             fps >= goal))
    return rows
