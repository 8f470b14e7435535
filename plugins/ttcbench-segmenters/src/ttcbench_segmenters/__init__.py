"""Segmenters for ttcbench: ``color`` (HSV thresholds, the paper's Sec. 3.1) and ``contour``."""

from __future__ import annotations

from .color import ColorSegmenter
from .contour import ContourSegmenter

__all__ = ["ColorSegmenter", "ContourSegmenter"]
