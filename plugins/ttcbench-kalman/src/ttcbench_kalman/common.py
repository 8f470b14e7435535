"""Pieces shared by the Kalman size models: rate estimation."""

from __future__ import annotations

import math
from collections import deque

import numpy as np

__all__ = ["SlopeWindow"]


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
