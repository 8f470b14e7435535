"""Entry point: registers this distribution's segmenters with ttcbench."""

from __future__ import annotations

from ttcbench import Segmenter, hookimpl

from .boxes import BoxesSegmenter
from .color import ColorSegmenter
from .contour import ContourSegmenter


@hookimpl
def ttcbench_segmenters() -> list[type[Segmenter]]:
    """Register ``color``, ``contour`` and ``boxes``."""
    return [ColorSegmenter, ContourSegmenter, BoxesSegmenter]
