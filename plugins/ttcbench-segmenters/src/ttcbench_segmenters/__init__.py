"""Segmenters for ttcbench: ``color`` (the paper's Sec. 3.1), ``contour``, ``boxes``, tracking.

Relative-scale segmenters: ``keypoints``, ``expansion``, ``direct``.
"""

from __future__ import annotations

from .boxes import BoxesSegmenter
from .color import ColorSegmenter
from .contour import ContourSegmenter
from .direct import DirectSegmenter
from .expansion import ExpansionSegmenter
from .keypoints import KeypointsSegmenter

__all__ = ["BoxesSegmenter", "ColorSegmenter", "ContourSegmenter", "DirectSegmenter",
           "ExpansionSegmenter",
           "KeypointsSegmenter"]
