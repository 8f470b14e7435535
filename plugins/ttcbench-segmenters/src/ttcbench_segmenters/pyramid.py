"""Gaussian image pyramids with their gradients, for the direct alignment."""

from __future__ import annotations

import cv2
import numpy as np
from numpy.typing import NDArray

__all__ = ["Pyramid", "levels_for"]


class Pyramid:
    """A grey image's Gaussian pyramid (float32) and, on demand, its gradients per level."""

    def __init__(self, image: NDArray[np.uint8], levels: int) -> None:
        self.levels: list[NDArray[np.float32]] = [np.asarray(image, np.float32)]
        for _ in range(levels - 1):
            self.levels.append(np.asarray(cv2.pyrDown(self.levels[-1]), np.float32))
        self._stacks: dict[int, tuple[tuple[int, int, int, int], NDArray[np.float32]]] = {}

    def stack(self, level: int, region: tuple[int, int, int, int] | None = None
              ) -> tuple[NDArray[np.float32], int, int]:
        """``level`` with its gradients as one (h, w, 3) image: intensity, d/dx, d/dy.

        The gradients are Sobel / 8 (grey levels per pixel); one array, so that a warp
        samples all three in one ``cv2.remap``. Only ``region`` (x0, y0, x1, y1, clipped to
        the level) is computed, grown by half its size so that the next iterations' requests
        fall inside it; returned with its origin (x0, y0). The values are those of the whole
        image's gradients: the crop is taken with a pixel around it, so that the Sobel border
        rule applies only at the image's own borders.
        """
        img = self.levels[level]
        h, w = img.shape
        x0, y0, x1, y1 = (0, 0, w, h) if region is None else region
        held = self._stacks.get(level)
        if held is not None:
            (hx0, hy0, hx1, hy1), arr = held
            if hx0 <= max(x0, 0) and hy0 <= max(y0, 0) and hx1 >= min(x1, w) \
                    and hy1 >= min(y1, h):
                return arr, hx0, hy0
            x0, y0, x1, y1 = min(x0, hx0), min(y0, hy0), max(x1, hx1), max(y1, hy1)
        gw, gh = (x1 - x0) // 2, (y1 - y0) // 2
        x0, y0 = max(x0 - gw, 0), max(y0 - gh, 0)
        x1, y1 = min(x1 + gw, w), min(y1 + gh, h)
        px0, py0 = max(x0 - 1, 0), max(y0 - 1, 0)
        patch = img[py0:min(y1 + 1, h), px0:min(x1 + 1, w)]
        gx = cv2.Sobel(patch, cv2.CV_32F, 1, 0, ksize=3, scale=0.125)
        gy = cv2.Sobel(patch, cv2.CV_32F, 0, 1, ksize=3, scale=0.125)
        inner = (slice(y0 - py0, y0 - py0 + y1 - y0), slice(x0 - px0, x0 - px0 + x1 - x0))
        arr = np.asarray(cv2.merge([patch[inner], gx[inner], gy[inner]]), np.float32)
        self._stacks[level] = ((x0, y0, x1, y1), arr)
        return arr, x0, y0


def levels_for(short_side: float, min_level_px: float, most: int = 5) -> int:
    """Pyramid levels such that the coarsest keeps ``short_side`` >= ``min_level_px``."""
    n = 1
    while n < most and short_side / 2 ** n >= min_level_px:
        n += 1
    return n
