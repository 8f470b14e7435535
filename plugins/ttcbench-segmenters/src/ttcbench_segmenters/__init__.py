"""Segmenters for ttcbench: ``color`` (HSV thresholds, the paper's Sec. 3.1)."""

from __future__ import annotations

from .color import ColorSegmenter

__all__ = ["ColorSegmenter"]
