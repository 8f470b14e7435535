"""Transforms of the apparent size in which a time-series model is fitted."""

from __future__ import annotations

from typing import Literal

import numpy as np
from numpy.typing import NDArray

__all__ = ["Transform", "from_size", "to_size"]

Transform = Literal["inverse", "size", "angle"]


def from_size(size: NDArray[np.float64], kind: Transform, f: float) -> NDArray[np.float64]:
    """Y from S' (px): inverse f/S' (= Z/H), size S', or angle 2 atan(S'/2f) (rad)."""
    if kind == "inverse":
        return f / size
    if kind == "angle":
        return 2.0 * np.arctan(size / (2.0 * f))
    return np.asarray(size, float)


def to_size(y: NDArray[np.float64], kind: Transform, f: float) -> NDArray[np.float64]:
    """S' (px) from y; negative or inf past contact (1/S' through zero)."""
    with np.errstate(divide="ignore"):
        if kind == "inverse":
            return np.where(y == 0, np.inf, f / y)
        if kind == "angle":
            return 2.0 * f * np.tan(y / 2.0)
    return np.asarray(y, float)
