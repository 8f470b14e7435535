"""Entry point: registers this distribution's segmenters with ttcbench."""

from __future__ import annotations

from ttcbench import Segmenter, hookimpl

from .boxes import BoxesSegmenter
from .color import ColorSegmenter
from .contour import ContourSegmenter
from .direct import DirectSegmenter
from .expansion import ExpansionSegmenter
from .keypoints import KeypointsSegmenter


@hookimpl
def ttcbench_segmenters() -> list[type[Segmenter]]:
    """Register ``color``, ``contour``, ``keypoints``, ``expansion``, ``direct``, ``boxes``."""
    return [ColorSegmenter, ContourSegmenter, KeypointsSegmenter, ExpansionSegmenter,
            DirectSegmenter, BoxesSegmenter]


@hookimpl
def ttcbench_bench_items() -> list[object]:
    """``ttcbench bench``: tracking against full-frame search; relative segmenters' fps."""
    from .bench import segmenter_rates, tracking_speedup

    return [tracking_speedup, segmenter_rates]
