"""The ``contour`` segmenter: intensity threshold, contours, the tracked obstacle's region."""

from __future__ import annotations

import math
from typing import Literal

import cv2
import numpy as np
from numpy.typing import NDArray
from pydantic import Field

from ttcbench import tunable

from .regions import Dimension, clean_mask, robust_extent
from .tracker import Box, TrackingParams
from .windowed import Candidate, TrackedSegmenter, touches_image_border

__all__ = ["ContourParams", "ContourSegmenter"]


class ContourParams(TrackingParams):
    """Options of the ``contour`` segmenter."""

    threshold: Literal["both", "adaptive", "otsu", "surround"] = Field(
        "both", description="adaptive: grey below (dark) or above (light) the local mean; "
        "otsu: a global grey threshold; surround: colours unlike the search window's border "
        "ring; both: the candidates of adaptive and of surround, the tracker chooses")
    polarity: Literal["dark", "light"] = Field(
        "dark", description="the obstacle is darker (dark) or lighter than its surroundings")
    block_frac: float = Field(0.3, gt=0, le=1,
                              description="adaptive block size, fraction of the shorter side",
                              json_schema_extra=tunable(0.1, 0.6))
    offset: float = Field(25.0, ge=0, le=255,
                          description="adaptive: grey levels beyond the local mean",
                          json_schema_extra=tunable(5.0, 60.0))
    blur_px: int = Field(5, ge=0, le=31, description="Gaussian blur before thresholding, 0 = off")
    open_px: int = Field(5, ge=0, le=31, description="opening kernel (cuts thin links)")
    min_area_frac: float = Field(0.0005, ge=0, lt=1, description="smallest region, of the image")
    dimension: Dimension = Field("height", description="measured size: height, width, sqrt_area")
    ring_frac: float = Field(0.1, gt=0, lt=0.5, description="surround: width of the border "
                             "ring that samples the background, fraction of the window")
    min_contrast: float = Field(24.0, gt=0, description="surround: least CIELAB distance "
                                "(L1, 8-bit units) to every background colour")


def _odd(n: float) -> int:
    k = max(round(n), 3)
    return k if k % 2 else k + 1


class ContourSegmenter(TrackedSegmenter):
    """Grey-level threshold, external contours, the tracked obstacle's contour.

    For obstacles that colour cannot separate. Inside the tracker's search window (see
    :mod:`ttcbench_segmenters.tracker`; with half a threshold block of context around it), the
    frame is converted to grey, blurred and thresholded (adaptive local mean by default, which
    tolerates uneven lighting, or Otsu); the mask is opened to cut thin links, and each
    external contour is filled. The tracker picks the contour that continues the track (at
    acquisition: the largest, weighted toward the centre of ``target.roi`` or the image). Its
    size is the mean of the per-row (``width``) or per-column (``height``) extents within
    1.5 px of their median (sub-pixel, robust to supports, shadows and floor texture merged at
    its sides), or ``sqrt_area``.
    """

    name = "contour"
    Params = ContourParams
    params: ContourParams

    def _mask(self, grey: NDArray[np.uint8], block: int) -> NDArray[np.uint8]:
        p = self.params
        if p.blur_px > 1:
            grey = np.asarray(cv2.GaussianBlur(grey, (_odd(p.blur_px), _odd(p.blur_px)), 0),
                              np.uint8)
        inv = cv2.THRESH_BINARY_INV if p.polarity == "dark" else cv2.THRESH_BINARY
        if p.threshold == "otsu":
            _, mask = cv2.threshold(grey, 0, 255, inv + cv2.THRESH_OTSU)
        else:
            # OpenCV compares with (local mean - C): C > 0 finds dark, C < 0 light regions
            c = p.offset if p.polarity == "dark" else -p.offset
            mask = cv2.adaptiveThreshold(grey, 255, cv2.ADAPTIVE_THRESH_MEAN_C, inv, block, c)
        return clean_mask(np.asarray(mask, np.uint8), p.open_px, 0)

    def candidates(self, frame: NDArray[np.uint8],
                   window: tuple[int, int, int, int]) -> list[Candidate]:
        """Every large enough external contour inside the window."""
        mode = self.params.threshold
        out = [] if mode == "surround" else self._grey_candidates(frame, window)
        if mode in ("surround", "both"):
            x0, y0, x1, y1 = window
            mask = surround_mask(frame[y0:y1, x0:x1], self.params)
            out += self._contours(clean_mask(mask, self.params.open_px, 0), window, frame.shape)
        return out

    def _grey_candidates(self, frame: NDArray[np.uint8],
                         window: tuple[int, int, int, int]) -> list[Candidate]:
        ih, iw = frame.shape[:2]
        block = _odd(self.params.block_frac * min(ih, iw))
        x0, y0, x1, y1 = window
        pad = block // 2 if self.params.threshold == "adaptive" else 0
        cx0, cy0 = max(x0 - pad, 0), max(y0 - pad, 0)
        cx1, cy1 = min(x1 + pad, iw), min(y1 + pad, ih)
        grey = np.asarray(cv2.cvtColor(frame[cy0:cy1, cx0:cx1], cv2.COLOR_BGR2GRAY), np.uint8)
        if min(grey.shape) < 3:
            return []
        full = self._mask(grey, min(block, _odd(min(grey.shape)) - 2) if block > 3 else 3)
        return self._contours(np.ascontiguousarray(full[y0 - cy0:y1 - cy0, x0 - cx0:x1 - cx0]),
                              window, frame.shape)

    def _contours(self, mask: NDArray[np.uint8], window: tuple[int, int, int, int],
                  shape: tuple[int, ...]) -> list[Candidate]:
        x0, y0 = window[0], window[1]
        found, _ = cv2.findContours(mask, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
        min_area = max(self.params.min_area_frac * shape[0] * shape[1], 4.0)
        out = []
        for c in found:
            if cv2.contourArea(c) < min_area:
                continue
            x, y, w, h = cv2.boundingRect(c)
            region = np.zeros((h, w), np.uint8)
            cv2.drawContours(region, [c], 0, 255, thickness=-1, offset=(-x, -y))
            filled = region > 0
            area = float(np.count_nonzero(filled))
            dim = self.params.dimension
            size = (math.sqrt(area) if dim == "sqrt_area"
                    else robust_extent(filled, axis=1 if dim == "width" else 0))
            gx, gy = x + x0, y + y0
            out.append(Candidate(Box(float(gx), float(gy), float(w), float(h)), area, size,
                                 touches_image_border(gx, gy, w, h, shape)))
        return out


#: the background model is fitted on the window shrunk to at most this many pixels a side
_SURROUND_PX = 160


def surround_mask(crop: NDArray[np.uint8], p: ContourParams) -> NDArray[np.uint8]:
    """Pixels whose colour is unlike every colour of the crop's border ring (255), else 0.

    The ring (``ring_frac`` of the crop's shorter side) samples the background around the
    obstacle; its colours are clustered (k-means, k = 4, 8-bit CIELAB) and a pixel is
    foreground when its L1 distance to the nearest cluster exceeds both Otsu's threshold
    of the distance map and ``min_contrast``. The distance map of a large window is computed
    at a lower scale and interpolated back, so the threshold still falls between pixels.
    """
    h, w = crop.shape[:2]
    r = max(2, round(p.ring_frac * min(h, w)))
    if h <= 2 * r or w <= 2 * r:
        return np.zeros((h, w), np.uint8)
    f = max(1, math.ceil(max(h, w) / _SURROUND_PX))
    small = crop if f == 1 else cv2.resize(crop, (max(w // f, 3), max(h // f, 3)),
                                           interpolation=cv2.INTER_AREA)
    blur = _odd(p.blur_px / f) if p.blur_px > 1 else 0
    img = cv2.GaussianBlur(small, (blur, blur), 0) if blur > 1 else small
    lab = cv2.cvtColor(img, cv2.COLOR_BGR2LAB)
    sh, sw = lab.shape[:2]
    rs = max(1, round(r / f))
    ring = np.ones((sh, sw), bool)
    ring[rs:sh - rs, rs:sw - rs] = False
    pts = lab[ring].astype(np.float32)
    pts = pts[np.linspace(0, len(pts) - 1, min(len(pts), 2000)).astype(int)]
    crit = (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 10, 1.0)
    cv2.setRNGSeed(0)  # k-means++ seeding: deterministic masks
    _, _, centres = cv2.kmeans(np.ascontiguousarray(pts), min(4, len(pts)), None, crit, 1,
                               cv2.KMEANS_PP_CENTERS)
    # L1 distance in CIELAB (8-bit, saturating at 255), in C: a per-channel lookup table of
    # |v - c| for each centre, summed over the channels, the least over the centres
    ones = np.ones((1, 3), np.float32)
    levels = np.arange(256, dtype=np.int16)[:, None]
    dist = np.full((sh, sw), 255, np.uint8)
    for c in np.clip(np.rint(centres), 0, 255).astype(np.int16):
        lut = np.minimum(np.abs(levels - c[None, :]), 255).astype(np.uint8).reshape(1, 256, 3)
        summed = cv2.transform(cv2.LUT(lab, lut), ones).reshape(sh, sw)
        dist = np.asarray(cv2.min(dist, summed), np.uint8)
    otsu, _ = cv2.threshold(dist, 0, 255, cv2.THRESH_BINARY + cv2.THRESH_OTSU)
    if f > 1:
        dist = np.asarray(cv2.resize(dist, (w, h), interpolation=cv2.INTER_LINEAR), np.uint8)
    mask: NDArray[np.uint8] = ((dist > max(otsu, p.min_contrast)) * 255).astype(np.uint8)
    return mask
