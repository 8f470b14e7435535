r"""Direct (photometric) alignment of an image region by a scaled translation.

Lucas-Kanade on the intensities, not on features, so that it works where there are no
corners: a painted wall's faint mottle, a door's panel, a car's rear under blur and JPEG.

Model: a point :math:`x` of the key frame's region maps to :math:`x' = c + s (x - c) + t`
in the current frame (:math:`c` the region's centre, :math:`s` the scale change, :math:`t`
the translation; rotation is left out: a robot's camera rolls little and a roll does not
change the apparent size). The key intensities are matched as
:math:`T(x) \approx a\,I(x') + b`, the gain :math:`a > 0` and offset :math:`b` solved in
closed form at every step (auto-exposure steps, flicker). The parameters
:math:`p = (s, t_x, t_y)` minimise the Huber loss of the residuals (scale 1.345 x the
residuals' MAD: pixels of another motion, a passing car, specular glints, count less) by
Levenberg-Marquardt Gauss-Newton steps with the Jacobian
:math:`a\,\nabla I(x') \cdot [x - c,\ e_x,\ e_y]`, coarse to fine over an image pyramid
whose coarsest level keeps the region at least ``min_level_px`` on its short side. Each
level samples at most ``max_pixels`` points (a regular grid) so that the cost does not grow
with the region.

The result's quality: the normalised correlation of the aligned intensities and the
standard error of :math:`s`, :math:`\hat\sigma_r \sqrt{(J^T W J)^{-1}_{ss}}`, the
residual scatter propagated through the Gauss-Newton normal matrix: a region with too little
texture to fix its scale has a large one and is refused by the caller.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np
from numpy.typing import NDArray

__all__ = ["Alignment", "Pyramid", "align"]

Array = NDArray[np.float64]
_HUBER = 1.345
_MIN_POINTS = 64
_MAX_SHIFT = 1.0
_MAX_DSCALE = 0.02


@dataclass(frozen=True)
class Alignment:
    """A region's motion: x' = centre + scale (x - centre) + (tx, ty), with its quality."""

    scale: float
    tx: float
    ty: float
    ncc: float
    scale_std: float


class Pyramid:
    """A grey image's Gaussian pyramid (float32) and, on demand, its gradients per level."""

    def __init__(self, image: NDArray[np.uint8], levels: int) -> None:
        self.levels: list[NDArray[np.float32]] = [np.asarray(image, np.float32)]
        for _ in range(levels - 1):
            self.levels.append(np.asarray(cv2.pyrDown(self.levels[-1]), np.float32))
        self._stacks: dict[int, NDArray[np.float32]] = {}

    def stack(self, level: int) -> NDArray[np.float32]:
        """``level`` with its gradients as one (h, w, 3) image: intensity, d/dx, d/dy.

        The gradients are Sobel / 8 (grey levels per pixel); one array, so that a warp
        samples all three in one ``cv2.remap``.
        """
        if level not in self._stacks:
            img = self.levels[level]
            gx = cv2.Sobel(img, cv2.CV_32F, 1, 0, ksize=3, scale=0.125)
            gy = cv2.Sobel(img, cv2.CV_32F, 0, 1, ksize=3, scale=0.125)
            self._stacks[level] = np.ascontiguousarray(np.dstack([img, gx, gy]), np.float32)
        return self._stacks[level]


def levels_for(short_side: float, min_level_px: float, most: int = 5) -> int:
    """Pyramid levels such that the coarsest keeps ``short_side`` >= ``min_level_px``."""
    n = 1
    while n < most and short_side / 2 ** n >= min_level_px:
        n += 1
    return n


@dataclass
class _Fit:
    """Residuals of the key samples against the current image at parameters ``p``."""

    p: Array
    valid: NDArray[np.bool_]
    target: Array
    image: Array
    gx: Array
    gy: Array
    gain: float
    residual: Array
    huber_k: float
    cost: float
    usable: NDArray[np.bool_] | None


def _fit(key: Array, cur: NDArray[np.float32],
         grid: tuple[NDArray[np.float32], NDArray[np.float32]], centre: Array,
         p: Array, huber_k: float | None = None,
         usable: NDArray[np.bool_] | None = None) -> _Fit | None:
    """Residuals at ``p``.

    The Huber scale comes from their MAD unless given (fixed per level, so that costs
    compare); ``usable`` restricts the samples the cost is taken over.
    """
    xs, ys = grid
    mx = (centre[0] + p[0] * (xs - centre[0]) + p[1]).astype(np.float32)
    my = (centre[1] + p[0] * (ys - centre[1]) + p[2]).astype(np.float32)
    h, w = cur.shape[:2]
    valid = ((mx >= 0) & (my >= 0) & (mx <= w - 1) & (my <= h - 1)).ravel()
    if usable is not None:
        valid &= usable
    n = valid.size if usable is None else int(usable.sum())
    if valid.sum() < _MIN_POINTS or not p[0] > 0:
        return None
    warped = np.asarray(cv2.remap(cur, mx, my, cv2.INTER_LINEAR), np.float64).reshape(-1, 3)
    if not valid.all():
        warped = warped[valid]
    image = warped[:, 0]
    t = key[valid]
    # gain and offset by least squares in closed form (the covariance over the variance)
    di = image - image.mean()
    var = float(di @ di)
    gain = float(di @ (t - t.mean())) / var if var > 0 else 0.0
    if not gain > 0:
        return None  # a contrast inversion is another texture, not this one
    offset = float(t.mean() - gain * image.mean())
    r = t - (gain * image + offset)
    k = huber_k if huber_k is not None else _HUBER * max(1.4826 * float(np.median(np.abs(r))),
                                                         1e-6)
    ar = np.abs(r)
    # a sample mapped out of the image costs as an outlier of 3 k: without it a step that
    # pushes the box out of view would lower the mean over the samples left
    loss = np.where(ar <= k, 0.5 * r * r, k * ar - 0.5 * k * k)
    cost = float((loss.sum() + 2.5 * k * k * (n - valid.sum())) / n)
    return _Fit(p, valid, t, image, warped[:, 1], warped[:, 2], gain, r, k, cost, usable)


def _level(key: Pyramid, cur: Pyramid, level: int, box: tuple[float, float, float, float],
           p: Array, max_pixels: int, iterations: int) -> tuple[_Fit, Array] | None:
    """Gauss-Newton/LM on one level; ``p`` with the translation in this level's pixels."""
    f = 2.0 ** level
    k_img, c_img = key.levels[level], cur.levels[level]
    x0, y0, w, h = box
    bx0, by0 = max(int(x0 / f), 0), max(int(y0 / f), 0)
    bx1 = min(math.ceil((x0 + w) / f), k_img.shape[1])
    by1 = min(math.ceil((y0 + h) / f), k_img.shape[0])
    if bx1 - bx0 < 4 or by1 - by0 < 4:
        return None
    step = max(1, int(math.sqrt((bx1 - bx0) * (by1 - by0) / max_pixels)))
    ys, xs = np.mgrid[by0:by1:step, bx0:bx1:step].astype(np.float32)
    template = k_img[by0:by1:step, bx0:bx1:step].astype(np.float64).ravel()
    centre = np.array([x0 + w / 2, y0 + h / 2]) / f
    stack = cur.stack(level)
    # the samples in view at the start: the cost is compared over them (a box larger than
    # the image would otherwise be pulled to a smaller scale, where more samples stay in)
    mx = centre[0] + p[0] * (xs - centre[0]) + p[1]
    my = centre[1] + p[0] * (ys - centre[1]) + p[2]
    usable = ((mx >= 1) & (my >= 1) & (mx <= c_img.shape[1] - 2)
              & (my <= c_img.shape[0] - 2)).ravel()
    fit = _fit(template, stack, (xs, ys), centre, p, usable=usable)
    if fit is None:
        return None
    lam = 1e-3
    dx, dy = (xs.ravel() - centre[0]), (ys.ravel() - centre[1])
    for _ in range(iterations):
        v = fit.valid
        jac = fit.gain * np.column_stack([fit.gx * dx[v] + fit.gy * dy[v], fit.gx, fit.gy])
        wgt = np.where(np.abs(fit.residual) <= fit.huber_k, 1.0,
                       fit.huber_k / np.maximum(np.abs(fit.residual), 1e-12))
        normal = (jac * wgt[:, None]).T @ jac
        grad = (jac * wgt[:, None]).T @ fit.residual
        step_p, better = _damped_step(template, stack, (xs, ys), centre, fit, normal,
                                      grad, lam)
        if better is None:
            break
        fit, lam = better, max(lam / 10, 1e-6)
        if abs(step_p[0]) < 1e-5 and abs(step_p[1]) < 1e-3 and abs(step_p[2]) < 1e-3:
            break
    return fit, _normal(fit, dx, dy)


def _damped_step(template: Array, cur: NDArray[np.float32],
                 grid: tuple[NDArray[np.float32], NDArray[np.float32]], centre: Array,
                 fit: _Fit, normal: Array, grad: Array, lam: float) -> tuple[Array, _Fit | None]:
    """Raise the damping until a step lowers the cost (at most six tries)."""
    diag = np.diag(np.diag(normal) + 1e-9)
    step: Array = np.zeros(3)
    for _ in range(6):
        try:
            step = np.asarray(np.linalg.solve(normal + lam * diag, grad), np.float64)
        except np.linalg.LinAlgError:
            return step, None
        # a trust region: at most _MAX_SHIFT px (of this level) and _MAX_DSCALE a step, so that
        # a periodic texture (tiles, bricks) does not send the box a whole period away
        over = max(math.hypot(step[1], step[2]) / _MAX_SHIFT, abs(step[0]) / _MAX_DSCALE, 1.0)
        step = step / over
        trial = _fit(template, cur, grid, centre, fit.p + step, fit.huber_k, fit.usable)
        if trial is not None and trial.cost < fit.cost:
            return step, trial
        lam *= 10
    return step, None


def _normal(fit: _Fit, dx: Array, dy: Array) -> Array:
    v = fit.valid
    jac = fit.gain * np.column_stack([fit.gx * dx[v] + fit.gy * dy[v], fit.gx, fit.gy])
    return jac.T @ jac


def _seed_translation(key: Pyramid, cur: Pyramid, level: int,
                      box: tuple[float, float, float, float], p: Array,
                      search: float) -> Array:
    """``p`` with the translation from a correlation search on the coarsest level.

    Gauss-Newton only converges within about a quarter of the texture's period; a shaking
    camera moves the image by more than that between frames (1 degree of yaw is 9 px at
    f = 537 px). The key's box, resized by the guessed scale, is correlated
    (``cv2.matchTemplate``, normalised: exposure-proof) with the current image within
    ``search`` of the image width of the guess (the shake a camera has between two frames:
    3 % is 2 degrees of a 77-degree lens), not farther: a periodic texture (tiles, bricks, a
    checker) has an alias one period away, and the box would slide along it. Kept as it is
    when the box is not wholly in view on either image.
    """
    f = 2.0 ** level
    k_img, c_img = key.levels[level], cur.levels[level]
    x0, y0, w, h = (v / f for v in box)
    bx0, by0, bx1, by1 = int(x0), int(y0), math.ceil(x0 + w), math.ceil(y0 + h)
    if bx0 < 0 or by0 < 0 or bx1 > k_img.shape[1] or by1 > k_img.shape[0]:
        return p
    tw, th = round((bx1 - bx0) * p[0]), round((by1 - by0) * p[0])
    if min(tw, th) < 8:
        return p
    template = cv2.resize(k_img[by0:by1, bx0:bx1], (tw, th), interpolation=cv2.INTER_LINEAR)
    # where the resized key box's top-left is expected in the current image
    cx, cy = x0 + w / 2, y0 + h / 2
    ex = cx + p[0] * (bx0 - cx) + p[1]
    ey = cy + p[0] * (by0 - cy) + p[2]
    r = max(2, round(search * k_img.shape[1]))
    wx0, wy0 = round(ex) - r, round(ey) - r
    wx1, wy1 = wx0 + tw + 2 * r, wy0 + th + 2 * r
    if wx0 < 0 or wy0 < 0 or wx1 > c_img.shape[1] or wy1 > c_img.shape[0]:
        return p
    scores = cv2.matchTemplate(c_img[wy0:wy1, wx0:wx1], template, cv2.TM_CCOEFF_NORMED)
    _, best, _, (mx, my) = cv2.minMaxLoc(scores)
    if not best > 0:
        return p
    return np.array([p[0], p[1] + (wx0 + mx - ex), p[2] + (wy0 + my - ey)])


def _correlation(a: Array, b: Array) -> float:
    """Pearson's correlation of two samples (0 when either is constant)."""
    da, db = a - a.mean(), b - b.mean()
    norm = math.sqrt(float(da @ da) * float(db @ db))
    return float(da @ db) / norm if norm > 0 else 0.0


def align(key: Pyramid, cur: Pyramid, box: tuple[float, float, float, float],
          guess: tuple[float, float, float], *, min_level_px: float = 40.0,
          max_pixels: int = 20000, iterations: int = 20,
          search: float = 0.03) -> Alignment | None:
    """The scaled translation taking ``box`` (x, y, w, h) of ``key`` into ``cur``, or None.

    ``guess`` = (scale, tx, ty) in full-resolution pixels starts the coarsest level, after a
    correlation search for the shift within ``search`` x the image width of it; both
    pyramids need as many levels as :func:`levels_for` gives for the box's short side.
    """
    n = min(levels_for(min(box[2], box[3]), min_level_px), len(key.levels), len(cur.levels))
    p = np.array([guess[0], guess[1] / 2 ** (n - 1), guess[2] / 2 ** (n - 1)])
    p = _seed_translation(key, cur, n - 1, box, p, search)
    fit: _Fit | None = None
    normal = np.eye(3)
    for level in range(n - 1, -1, -1):
        found = _level(key, cur, level, box, p, max_pixels, iterations)
        if found is None:
            return None
        fit, normal = found
        p = fit.p * (1.0, 2.0, 2.0) if level > 0 else fit.p
    assert fit is not None
    ncc = _correlation(fit.target, fit.image)
    sigma = 1.4826 * float(np.median(np.abs(fit.residual)))
    try:
        scale_std = sigma * math.sqrt(max(float(np.linalg.inv(normal)[0, 0]), 0.0))
    except np.linalg.LinAlgError:
        scale_std = math.inf
    return Alignment(float(p[0]), float(p[1]), float(p[2]), ncc, scale_std)
