"""The ``keypoints`` segmenter: scale change from matched keypoints inside the followed box."""

from __future__ import annotations

import math
from typing import Any, Literal

import cv2
import numpy as np
from numpy.typing import NDArray
from pydantic import Field

from ttcbench import tunable

from .relative import RelativeParams, RelativeScaleSegmenter, Similarity
from .tracker import Box

__all__ = ["KeypointsParams", "KeypointsSegmenter"]


class KeypointsParams(RelativeParams):
    """Options of the ``keypoints`` segmenter."""

    detector: Literal["orb", "sift", "akaze"] = Field("orb", description="OpenCV detector")
    max_features: int = Field(500, ge=10, le=20000, description="keypoints per frame (orb, sift)")
    ratio: float = Field(0.75, gt=0, lt=1, description="Lowe's ratio test of the two best "
                         "matches", json_schema_extra=tunable(0.6, 0.9))
    min_matches: int = Field(8, ge=3, description="fewer matches: no measurement this frame")
    scale_method: Literal["ransac", "median_ratio"] = Field(
        "ransac", description="ransac: a RANSAC similarity (cv2.estimateAffinePartial2D); "
        "median_ratio: the median ratio of pairwise distances of the matches")
    reproj_px: float = Field(2.0, gt=0, description="RANSAC inlier distance, px")


#: context around the window kept for detection (see ``_features``)
_BORDER_PX = 64


def _detector(p: KeypointsParams) -> Any:
    if p.detector == "sift":
        return cv2.SIFT.create(nfeatures=p.max_features)
    if p.detector == "akaze":
        return cv2.AKAZE.create()  # type: ignore[attr-defined]  # missing from the stubs
    return cv2.ORB.create(nfeatures=p.max_features, edgeThreshold=15, patchSize=15,
                          fastThreshold=10)


def _median_ratio(a: NDArray[np.float32], b: NDArray[np.float32]) -> float:
    """Median of |b_i - b_j| / |a_i - a_j| over pairs whose distance in ``a`` is >= 5 px."""
    i, j = np.triu_indices(len(a), k=1)
    da = np.linalg.norm(a[i] - a[j], axis=1)
    db = np.linalg.norm(b[i] - b[j], axis=1)
    ok = da >= 5.0
    return float(np.median(db[ok] / da[ok])) if ok.sum() >= 3 else math.nan


class KeypointsSegmenter(RelativeScaleSegmenter):
    r"""Scale change of the followed box from keypoints matched between consecutive frames.

    Keypoints (ORB by default; SIFT, AKAZE as options) are detected in the box of the previous
    frame and in the box grown by ``margin`` in the current one, matched by descriptor with
    Lowe's ratio test, and the frame-to-frame similarity :math:`x' = s R x + t` is estimated
    with RANSAC (``cv2.estimateAffinePartial2D``; or, ``scale_method: median_ratio``, s is the
    median ratio of pairwise distances, as in the well-known camera TTC course method). The box
    moves by the similarity and the size is the initial box's times the accumulated s: a
    *relative* size (see :mod:`ttcbench_segmenters.relative`). For obstacles that are textured
    but not coloured: a car's rear, a printed box, a door.
    """

    name = "keypoints"
    Params = KeypointsParams
    params: KeypointsParams
    bench_fps_target = 100.0  # feature detection and matching in the box, on one core

    def reset(self) -> None:
        """Forget the previous frame and its keypoints."""
        super().reset()
        # (reference frame id and window, its features, the frame itself: kept alive so
        # that its id is not reused)
        self._key_cache: tuple[Any, tuple[NDArray[np.float32], Any], Any] | None = None
        self._detect = _detector(self.params)
        norm = cv2.NORM_HAMMING if self.params.detector in ("orb", "akaze") else cv2.NORM_L2
        self._matcher = cv2.BFMatcher(norm)

    def __getstate__(self) -> dict[str, Any]:
        state = self.__dict__.copy()  # OpenCV objects do not pickle: rebuilt on load
        state.pop("_detect", None)
        state.pop("_matcher", None)
        state["_key_cache"] = None
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__dict__.update(state)
        self._detect = _detector(self.params)
        norm = cv2.NORM_HAMMING if self.params.detector in ("orb", "akaze") else cv2.NORM_L2
        self._matcher = cv2.BFMatcher(norm)

    def _features(self, grey: NDArray[np.uint8], window: tuple[int, int, int, int]
                  ) -> tuple[NDArray[np.float32], Any]:
        """Keypoint positions (image pixels) and descriptors inside ``window``."""
        x0, y0, x1, y1 = window
        if x1 - x0 < 16 or y1 - y0 < 16:
            return np.empty((0, 2), np.float32), None
        # detected in the window's neighbourhood, not the whole frame (the pyramid of a
        # 1242x375 frame is most of the cost): with a border of ORB's edge threshold at its
        # coarsest level (15 px x 1.2^7 = 54 px) the window's features are those of the frame
        pad = _BORDER_PX
        cx0, cy0 = max(x0 - pad, 0), max(y0 - pad, 0)
        cx1, cy1 = min(x1 + pad, grey.shape[1]), min(y1 + pad, grey.shape[0])
        crop = np.ascontiguousarray(grey[cy0:cy1, cx0:cx1])
        mask = np.zeros(crop.shape, np.uint8)
        mask[y0 - cy0:y1 - cy0, x0 - cx0:x1 - cx0] = 255
        kps, des = self._detect.detectAndCompute(crop, mask)
        pts = np.array([k.pt for k in kps], np.float32).reshape(-1, 2)
        pts += np.array([cx0, cy0], np.float32)  # crop to image pixels
        return pts, des

    def _key_features(self, prev: NDArray[np.uint8], window: tuple[int, int, int, int]
                      ) -> tuple[NDArray[np.float32], Any]:
        """The reference frame's features, computed once per reference frame and window."""
        tag = (id(prev), window)
        if self._key_cache is None or self._key_cache[0] != tag:
            self._key_cache = (tag, self._features(prev, window), prev)
        return self._key_cache[1]

    def step(self, prev: NDArray[np.uint8], cur: NDArray[np.uint8], box: Box,
             search: Box) -> Similarity | None:
        """The similarity of the box between ``prev`` and ``cur`` from matched keypoints."""
        p = self.params
        ka, da = self._key_features(prev, self.inner(box).window(prev.shape))
        kb, db = self._features(cur, self.region(cur.shape, search))
        if da is None or db is None or len(ka) < p.min_matches or len(kb) < 2:
            return None
        pairs = self._matcher.knnMatch(da, db, k=2)
        good = [m[0] for m in pairs if len(m) == 2 and m[0].distance < p.ratio * m[1].distance]
        if len(good) < p.min_matches:
            return None
        a = ka[[m.queryIdx for m in good]]
        b = kb[[m.trainIdx for m in good]]
        if p.scale_method == "median_ratio":
            s = _median_ratio(a, b)
            if not math.isfinite(s) or s <= 0:
                return None
            t = np.median(b - s * a, axis=0)
            return Similarity(s, float(t[0]), float(t[1]), (0.0, 0.0))
        m, inliers = cv2.estimateAffinePartial2D(a, b, method=cv2.RANSAC,
                                                 ransacReprojThreshold=p.reproj_px)
        if m is None or inliers is None or int(inliers.sum()) < p.min_matches:
            return None
        s = math.hypot(float(m[0, 0]), float(m[1, 0]))
        return Similarity(s, float(m[0, 2]), float(m[1, 2]), (0.0, 0.0))
