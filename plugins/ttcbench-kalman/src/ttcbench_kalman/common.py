"""Pieces shared by the Kalman size models: measurement screening and rate estimation."""

from __future__ import annotations

import math
from collections import deque

import numpy as np

from ttcbench import Measurement

__all__ = ["MAX_SIZE_PX", "MIN_SIZE_PX", "SlopeWindow", "usable_size"]

#: sizes outside this range are not measurements of anything a camera sees (overflow guard)
MIN_SIZE_PX, MAX_SIZE_PX = 1e-3, 1e6


def usable_size(z: Measurement | None, skip_border: bool) -> float | None:
    """The measured size if it can be used: finite, > 0 and (optionally) not border-cut."""
    if z is None or not isinstance(z.size, (int, float)):
        return None
    size = float(z.size)
    if not (MIN_SIZE_PX <= size <= MAX_SIZE_PX) or (skip_border and z.touches_border):
        return None
    return size


class SlopeWindow:
    """Least-squares slope (per frame) of the last ``n`` values of a series."""

    def __init__(self, n: int) -> None:
        self.values: deque[float] = deque(maxlen=n)

    def push(self, value: float) -> None:
        """Append the newest value (one per frame)."""
        self.values.append(value)

    def fit(self) -> tuple[float, float, float]:
        """Least-squares line through the window: (value at its centre, slope, lag).

        The line estimates value and slope at the window's centre, ``lag = (m - 1) / 2``
        frames before the newest value; all nan with fewer than 2 values.
        """
        m = len(self.values)
        if m < 2:
            return math.nan, math.nan, math.nan
        t = np.arange(m) - (m - 1) / 2.0
        v = np.asarray(self.values)
        return float(v.mean()), float(t @ v / (t @ t)), (m - 1) / 2.0
