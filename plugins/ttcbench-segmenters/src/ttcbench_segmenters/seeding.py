"""The coarse search that starts a direct alignment: where the key's box is in the current image.

Gauss-Newton (:mod:`ttcbench_segmenters.photometric`) only converges within about a quarter of
the texture's period of the truth, in shift and in scale. Two things move the image farther
between the frames it compares: shake (1 degree of yaw is 9 px at f = 537 px) and, after
frames that could not be measured (blur, a passing occluder, dropped frames of a 5 fps
camera), the growth of the obstacle since the key frame, which the guess does not know. This
module finds a start within that basin by normalised correlation (``cv2.matchTemplate``,
exposure-proof) on the coarsest level: over shifts within ``search`` of the image width, and,
when the caller says the guess is stale, over a few scales too.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import cv2
import numpy as np
from numpy.typing import NDArray

__all__ = ["COAST_SCALES", "seed"]

Array = NDArray[np.float64]

#: scale factors tried around a stale guess: 0.9 to 1.35 in steps of 5 % (an approach at
#: 5 fps grows by 3-10 % a frame, so a few missed frames are 10-30 %; a 5 % step is within
#: the basin of the level's Gauss-Newton)
COAST_SCALES = tuple(float(math.exp(0.05 * k)) for k in range(-2, 7))


def seed(key: NDArray[np.float32], cur: NDArray[np.float32], box: tuple[float, float, float, float],
         p: Array, search: float, scales: Sequence[float] = (1.0,)) -> Array:
    """``p`` (scale, tx, ty on this level) moved to the best correlation of the key's box.

    ``key`` and ``cur`` are the same level of both pyramids, ``box`` (x, y, w, h) is in
    that level's pixels. The key's box, resized by ``p``'s scale times each of ``scales``, is
    correlated with the current image within ``search`` of the image width of the guess
    (the shake a camera has between two frames: 3 % is 2 degrees of a 77-degree lens), not
    farther: a periodic texture (tiles, bricks, a checker) has an alias one period away, and
    the box would slide along it. ``p`` is kept where no candidate is wholly in view (the
    key's box, or the resized box where it is expected).
    """
    best: tuple[float, Array] | None = None
    for factor in scales:
        found = _match(key, cur, box, np.array([p[0] * factor, p[1], p[2]]), search)
        if found is not None and (best is None or found[0] > best[0]):
            best = found
    return p if best is None else best[1]


def _match(k_img: NDArray[np.float32], c_img: NDArray[np.float32],
           box: tuple[float, float, float, float], p: Array,
           search: float) -> tuple[float, Array] | None:
    """The best correlation at ``p``'s scale and the shift that gives it, or None."""
    x0, y0, w, h = box
    bx0, by0, bx1, by1 = int(x0), int(y0), math.ceil(x0 + w), math.ceil(y0 + h)
    if bx0 < 0 or by0 < 0 or bx1 > k_img.shape[1] or by1 > k_img.shape[0]:
        return None
    tw, th = round((bx1 - bx0) * p[0]), round((by1 - by0) * p[0])
    if min(tw, th) < 8:
        return None
    template = cv2.resize(k_img[by0:by1, bx0:bx1], (tw, th), interpolation=cv2.INTER_LINEAR)
    # where the resized key box's top-left is expected in the current image
    cx, cy = x0 + w / 2, y0 + h / 2
    ex = cx + p[0] * (bx0 - cx) + p[1]
    ey = cy + p[0] * (by0 - cy) + p[2]
    r = max(2, round(search * k_img.shape[1]))
    # where the box is expected must be in view: a box running off the image has its true
    # place outside the window, and the best match inside it is a biased one
    ix, iy = round(ex), round(ey)
    if ix < 0 or iy < 0 or ix + tw > c_img.shape[1] or iy + th > c_img.shape[0]:
        return None
    # the search window, clipped to the image: a box near the bottom edge (a car ahead, a
    # wall's foot) is still searched over the shifts that keep it in view
    wx0, wy0 = max(ix - r, 0), max(iy - r, 0)
    wx1, wy1 = min(ix + tw + r, c_img.shape[1]), min(iy + th + r, c_img.shape[0])
    scores = cv2.matchTemplate(c_img[wy0:wy1, wx0:wx1], template, cv2.TM_CCOEFF_NORMED)
    _, score, _, (mx, my) = cv2.minMaxLoc(scores)
    if not score > 0:
        return None
    return float(score), np.array([p[0], p[1] + (wx0 + mx - ex), p[2] + (wy0 + my - ey)])
