"""The measurement noise of a segmenter, learnt from the measurements' own scatter."""

from __future__ import annotations

import functools
import math
from collections import deque

import numpy as np
from numpy.typing import NDArray

__all__ = ["NoiseEstimate"]


class NoiseEstimate:
    r"""Running estimate of the std (px) of a segmenter's size errors.

    A size model assumes a measurement noise :math:`\sigma` of S'; the right value depends on
    the segmenter, the footage and the distance, and no default fits them all (the colour
    mask of the hard suite's rendered scenes scatters by 0.33-0.45 px; other segmenters and
    other footage scatter differently).
    This learns it from the data: over a sliding window of ``window`` consecutive frames the
    inverse size :math:`y = f/S'` is fitted by a quadratic in time (exact for a constant
    closing acceleration, so the motion does not leak into the residuals); the residuals,
    mapped back to pixels by :math:`dS' = S'^2 dy / f`, give one sample of the variance,
    :math:`s = \sum_i (S_i'^2 e_i / f)^2 / (m - 3)`. The samples are averaged with a
    forgetting time of ``memory`` frames, starting from the prior ``sigma0`` with the weight
    of ``prior_weight`` samples; a sample above 4x the current variance (a jump of the
    segmentation, not noise) counts as 4x, so one outlier moves the estimate by a bounded step.
    The estimate stays within [``least``, ``most``] px.

    Parameters
    ----------
    sigma0 : float
        Prior std, px.
    window : int
        Frames per fit (>= 5).
    memory, prior_weight : float
        Forgetting time and prior weight, in samples (frames).
    least, most : float
        Bounds of the std, px.
    """

    def __init__(self, sigma0: float, *, window: int, memory: float, prior_weight: float,
                 least: float = 0.1, most: float = 50.0) -> None:
        self._window = max(window, 5)
        self._sizes: deque[float] = deque(maxlen=self._window)
        self._var = sigma0 * sigma0
        self._weight = prior_weight
        self._forget = 1.0 - 1.0 / max(memory, 1.0)
        self._bounds = (least * least, most * most)

    @property
    def sigma(self) -> float:
        """The current std estimate, px."""
        lo, hi = self._bounds
        return math.sqrt(min(max(self._var, lo), hi))

    def push(self, size: float | None, focal_px: float) -> None:
        """Record one frame's usable size (None breaks the run of consecutive frames)."""
        if size is None:
            self._sizes.clear()
            return
        self._sizes.append(size)
        m = len(self._sizes)
        if m < self._window:
            return
        s = np.fromiter(self._sizes, float, m)
        resid = _residual_projector(m) @ (focal_px / s)
        sample = float(np.sum((resid * s * s / focal_px) ** 2)) / (m - 3)
        sample = min(sample, 4.0 * self._var)
        self._weight = self._forget * self._weight + 1.0
        self._var += (sample - self._var) / self._weight


@functools.lru_cache(maxsize=16)
def _residual_projector(m: int) -> NDArray[np.float64]:
    """I - H (H^T H)^-1 H^T for a quadratic in the frame index over m frames."""
    t = np.arange(m, dtype=float) - (m - 1) / 2.0
    H = np.stack([np.ones(m), t, t * t], axis=1)
    proj: NDArray[np.float64] = np.eye(m) - H @ np.linalg.pinv(H)
    return proj
