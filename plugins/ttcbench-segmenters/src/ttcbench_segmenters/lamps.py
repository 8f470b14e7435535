"""Pairs of like regions side by side: a car's tail lamps, the marks of a larger obstacle.

A rear lamp pair is the classic cue of a vehicle ahead: two regions of the same colour, of
similar area, at the same height, apart by more than their own size. Their **separation** (the
distance between the centroids) scales with 1/distance like any width, and is robust to what
a real camera does to a bright lamp: blooming and exposure change a lamp's extent on both
sides alike, not its centroid. The obstacle's box is kept in proportion to the pair: at the
start the ROI is expressed in units of the separation about the pair's midpoint
(:class:`PairGeometry`), and every later box is that shape at the pair's new place and size.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np
from numpy.typing import NDArray

from .tracker import Box

__all__ = ["LampPair", "PairGeometry", "lamp_pairs", "merge_fragments"]

#: the two lamps' areas differ by at most this factor (a lamp seen at an angle, a partial one)
_AREA_RATIO = 3.0
#: their centroids differ in height by at most this share of the taller lamp's height
_ROW_FRACTION = 0.6
#: and lie apart by at least this many times the wider lamp's width
_MIN_GAP = 2.0


@dataclass(frozen=True)
class LampPair:
    """Two regions side by side, image pixels: centroids, separation and outer bounds."""

    cx: float
    cy: float
    separation: float
    left: float
    right: float
    top: float
    bottom: float


@dataclass(frozen=True)
class PairGeometry:
    """The obstacle's box in units of the pair's separation about its midpoint."""

    dx: float
    dy: float
    w: float
    h: float

    @classmethod
    def of(cls, pair: LampPair, box: Box) -> PairGeometry:
        """The geometry that maps ``pair`` onto ``box``."""
        s = pair.separation
        return cls((box.x - pair.cx) / s, (box.y - pair.cy) / s, box.w / s, box.h / s)

    def box(self, pair: LampPair) -> Box:
        """The obstacle's box for ``pair``."""
        s = pair.separation
        return Box(pair.cx + self.dx * s, pair.cy + self.dy * s, self.w * s, self.h * s)


def merge_fragments(stats: NDArray[np.int32], cents: NDArray[np.float64]
                    ) -> tuple[NDArray[np.int32], NDArray[np.float64]]:
    """Regions that lie within half their size of each other as one (a lamp in pieces).

    A lit lamp's saturated core, a printed or dirty lens, a reflection split one lamp into
    fragments; a pair is two lamps apart by more than twice their width, so fragments this
    close are parts of one. The merged region's box is the union, its centroid the
    area-weighted mean.
    """
    n = len(stats)
    group = list(range(n))

    def root(i: int) -> int:
        while group[i] != i:
            group[i] = group[group[i]]
            i = group[i]
        return i

    x, y = stats[:, cv2.CC_STAT_LEFT], stats[:, cv2.CC_STAT_TOP]
    w, h = stats[:, cv2.CC_STAT_WIDTH], stats[:, cv2.CC_STAT_HEIGHT]
    for i in range(n):
        for j in range(i + 1, n):
            reach = max(w[i], h[i], w[j], h[j]) / 2
            if (x[j] <= x[i] + w[i] + reach and x[i] <= x[j] + w[j] + reach
                    and y[j] <= y[i] + h[i] + reach and y[i] <= y[j] + h[j] + reach):
                group[root(j)] = root(i)
    roots = sorted({root(i) for i in range(n)})
    out_s = np.zeros((len(roots), 5), np.int32)
    out_c = np.zeros((len(roots), 2), np.float64)
    for k, r in enumerate(roots):
        members = [i for i in range(n) if root(i) == r]
        x0, y0 = min(x[m] for m in members), min(y[m] for m in members)
        x1 = max(x[m] + w[m] for m in members)
        y1 = max(y[m] + h[m] for m in members)
        area = stats[members, cv2.CC_STAT_AREA].astype(float)
        out_s[k] = (x0, y0, x1 - x0, y1 - y0, int(area.sum()))
        out_c[k] = (area[:, None] * cents[members]).sum(axis=0) / area.sum()
    return out_s, out_c


def lamp_pairs(stats: NDArray[np.int32], cents: NDArray[np.float64],
               offset: tuple[int, int]) -> list[LampPair]:
    """Every pair of like regions side by side among ``cv2.connectedComponentsWithStats``'s.

    ``stats`` and ``cents`` are the rows of the kept regions (window coordinates, moved to the
    image by ``offset``); fragments are merged first (:func:`merge_fragments`).
    """
    if len(stats) > 1:
        stats, cents = merge_fragments(stats, cents)
    out = []
    ox, oy = offset
    for i in range(len(stats)):
        for j in range(i + 1, len(stats)):
            a, b = stats[i], stats[j]
            area_a, area_b = float(a[cv2.CC_STAT_AREA]), float(b[cv2.CC_STAT_AREA])
            if max(area_a, area_b) > _AREA_RATIO * min(area_a, area_b):
                continue
            (xa, ya), (xb, yb) = cents[i], cents[j]
            tall = float(max(a[cv2.CC_STAT_HEIGHT], b[cv2.CC_STAT_HEIGHT]))
            wide = float(max(a[cv2.CC_STAT_WIDTH], b[cv2.CC_STAT_WIDTH]))
            if abs(ya - yb) > _ROW_FRACTION * tall or abs(xa - xb) < _MIN_GAP * wide:
                continue
            lo = [min(a[k], b[k]) for k in (cv2.CC_STAT_LEFT, cv2.CC_STAT_TOP)]
            hi = [max(a[cv2.CC_STAT_LEFT] + a[cv2.CC_STAT_WIDTH],
                      b[cv2.CC_STAT_LEFT] + b[cv2.CC_STAT_WIDTH]),
                  max(a[cv2.CC_STAT_TOP] + a[cv2.CC_STAT_HEIGHT],
                      b[cv2.CC_STAT_TOP] + b[cv2.CC_STAT_HEIGHT])]
            out.append(LampPair((xa + xb) / 2 + ox, (ya + yb) / 2 + oy,
                                math.hypot(xa - xb, ya - yb), float(lo[0] + ox),
                                float(hi[0] + ox), float(lo[1] + oy), float(hi[1] + oy)))
    return out
