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

The Jacobian is the *current* image's gradient where the samples land (forward additive
Lucas-Kanade). The inverse compositional form, whose Jacobian is the key frame's and could be
computed once per key, was tried and rejected: on a sharp-edged obstacle with no texture
(a plain cylinder, whose only signal is its outline) the residual sits where the current
edge is and the key's gradient is zero there, so a 4 % jump of scale between two frames was
never recovered. The cost is kept down instead by computing the gradients only on the part
of the image the samples fall on, by forming the normal equations from dot products, and by
stopping a level once a step moves the samples by less than a third of ``cv2.remap``'s
sub-pixel bin (1/32 px): finer steps no longer change the interpolated intensities.

The result's quality: the normalised correlation of the aligned intensities and the
standard error of :math:`s`, :math:`\hat\sigma_r \sqrt{(J^T W J)^{-1}_{ss}}`, the
residual scatter propagated through the Gauss-Newton normal matrix: a region with too little
texture to fix its scale has a large one and is refused by the caller.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import cv2
import numpy as np
from numpy.typing import NDArray

from .seeding import seed

__all__ = ["Alignment", "Pyramid", "align"]

Array = NDArray[np.float64]
Box4 = tuple[float, float, float, float]
_HUBER = 1.345
_MIN_POINTS = 64
_MAX_SHIFT = 1.0
_MAX_DSCALE = 0.02
_TOL_SCALE = 1e-4
_TOL_SHIFT = 0.01
# coarser levels stop at 3x the finest's tolerance: the finer level refines them anyway
_COARSE_TOL = 3.0
# damping raised at most this many times before a level ends: past the noise floor a step's
# cost only wobbles, and each try is a remap of every sample
_TRIES = 3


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


def grid_steps(w: int, h: int, max_pixels: int) -> tuple[int, int]:
    """Integer steps (x, y) of a regular grid over w x h pixels: at most ``max_pixels``.

    The steps grow alternately (1x1, 2x1, 2x2, 3x2, ...), so that the samples are between half
    of ``max_pixels`` and all of it, not a quarter of it after a step from 1 to 2.
    """
    sx = sy = 1
    while math.ceil(w / sx) * math.ceil(h / sy) > max_pixels:
        if sx <= sy:
            sx += 1
        else:
            sy += 1
    return sx, sy


@dataclass(frozen=True)
class _Samples:
    """A key region's regular subsample on one level, and the image it is compared with."""

    xs: NDArray[np.float32]
    ys: NDArray[np.float32]
    values: Array
    dx: Array  # x - centre, flattened
    dy: Array
    centre: Array
    cur: Pyramid
    level: int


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


def _fit(smp: _Samples, p: Array, huber_k: float | None = None,
         usable: NDArray[np.bool_] | None = None) -> _Fit | None:
    """Residuals at ``p``.

    The Huber scale comes from their MAD unless given (fixed per level, so that costs
    compare); ``usable`` restricts the samples the cost is taken over.
    """
    # x' = c + s (x - c) + t as one multiply-add in float32 (the maps remap takes)
    s = float(p[0])
    mx = smp.xs * np.float32(s) + np.float32(smp.centre[0] * (1 - s) + p[1])
    my = smp.ys * np.float32(s) + np.float32(smp.centre[1] * (1 - s) + p[2])
    h, w = smp.cur.levels[smp.level].shape
    valid = ((mx >= 0) & (my >= 0) & (mx <= w - 1) & (my <= h - 1)).ravel()
    if usable is not None:
        valid &= usable
    n = valid.size if usable is None else int(np.count_nonzero(usable))
    n_valid = int(np.count_nonzero(valid))
    if n_valid < _MIN_POINTS or not s > 0:
        return None
    # the gradients of the part of the image the samples fall on (and a pixel more for the
    # interpolation); an integer shift of the maps keeps remap's sub-pixel bins
    x0, x1 = math.floor(float(mx.min())), math.ceil(float(mx.max())) + 2
    y0, y1 = math.floor(float(my.min())), math.ceil(float(my.max())) + 2
    stack, ox, oy = smp.cur.stack(smp.level, (x0, y0, x1, y1))
    if ox or oy:
        mx, my = mx - np.float32(ox), my - np.float32(oy)
    channels = cv2.split(cv2.remap(stack, mx, my, cv2.INTER_LINEAR))
    if n_valid < valid.size:
        image, gx, gy = (np.asarray(c, np.float64).ravel()[valid] for c in channels)
        t = smp.values[valid]
    else:
        image, gx, gy = (np.asarray(c, np.float64).ravel() for c in channels)
        t = smp.values
    # gain and offset by least squares in closed form (the covariance over the variance)
    i_mean, t_mean = float(image.mean()), float(t.mean())
    di = image - i_mean
    var = float(di @ di)
    gain = float(di @ (t - t_mean)) / var if var > 0 else 0.0
    if not gain > 0:
        return None  # a contrast inversion is another texture, not this one
    r = t - (gain * image + (t_mean - gain * i_mean))
    ar = np.abs(r)
    k = huber_k if huber_k is not None else _HUBER * max(1.4826 * float(np.median(ar)), 1e-6)
    # Huber: 0.5 r^2 within k, k |r| - 0.5 k^2 beyond, i.e. m (|r| - 0.5 m), m = min(|r|, k);
    # a sample mapped out of the image costs as an outlier of 3 k: without it a step that
    # pushes the box out of view would lower the mean over the samples left
    m = np.minimum(ar, k)
    cost = float((float(m @ (ar - 0.5 * m)) + 2.5 * k * k * (n - n_valid)) / n)
    return _Fit(p, valid, t, image, gx, gy, gain, r, k, cost, usable)


def _samples(key: Pyramid, cur: Pyramid, level: int, box: Box4,
             max_pixels: int) -> _Samples | None:
    """The key's ``box`` (full-resolution pixels) sampled on ``level``."""
    f = 2.0 ** level
    k_img = key.levels[level]
    x0, y0, w, h = box
    bx0, by0 = max(int(x0 / f), 0), max(int(y0 / f), 0)
    bx1 = min(math.ceil((x0 + w) / f), k_img.shape[1])
    by1 = min(math.ceil((y0 + h) / f), k_img.shape[0])
    if bx1 - bx0 < 4 or by1 - by0 < 4:
        return None
    sx, sy = grid_steps(bx1 - bx0, by1 - by0, max_pixels)
    ys, xs = np.mgrid[by0:by1:sy, bx0:bx1:sx].astype(np.float32)
    values = k_img[by0:by1:sy, bx0:bx1:sx].astype(np.float64).ravel()
    centre = np.array([x0 + w / 2, y0 + h / 2]) / f
    return _Samples(xs, ys, values, xs.ravel() - centre[0], ys.ravel() - centre[1], centre,
                    cur, level)


def _level(key: Pyramid, cur: Pyramid, level: int, box: Box4, p: Array, max_pixels: int,
           iterations: int) -> tuple[_Fit, Array] | None:
    """Gauss-Newton/LM on one level; ``p`` with the translation in this level's pixels."""
    smp = _samples(key, cur, level, box, max_pixels)
    if smp is None:
        return None
    h, w = cur.levels[level].shape
    # the samples in view at the start: the cost is compared over them (a box larger than
    # the image would otherwise be pulled to a smaller scale, where more samples stay in)
    mx = smp.centre[0] + p[0] * smp.dx + p[1]
    my = smp.centre[1] + p[0] * smp.dy + p[2]
    usable = (mx >= 1) & (my >= 1) & (mx <= w - 2) & (my <= h - 2)
    fit = _fit(smp, p, usable=usable)
    if fit is None:
        return None
    lam = 1e-3
    tol = 1.0 if level == 0 else _COARSE_TOL
    for _ in range(iterations):
        normal, grad = _normal_equations(fit, smp.dx, smp.dy)
        step_p, better = _damped_step(smp, fit, normal, grad, lam, tol)
        if better is None:
            break
        fit, lam = better, max(lam / 10, 1e-6)
        if _converged(step_p, tol):
            break
    return fit, _normal(fit, smp.dx, smp.dy)


def _damped_step(smp: _Samples, fit: _Fit, normal: Array, grad: Array, lam: float,
                 tol: float) -> tuple[Array, _Fit | None]:
    """Raise the damping until a step lowers the cost (at most ``_TRIES`` tries)."""
    diag = np.diag(np.diag(normal) + 1e-9)
    step: Array = np.zeros(3)
    for _ in range(_TRIES):
        try:
            step = np.asarray(np.linalg.solve(normal + lam * diag, grad), np.float64)
        except np.linalg.LinAlgError:
            return step, None
        # a trust region: at most _MAX_SHIFT px (of this level) and _MAX_DSCALE a step, so that
        # a periodic texture (tiles, bricks) does not send the box a whole period away
        over = max(math.hypot(step[1], step[2]) / _MAX_SHIFT, abs(step[0]) / _MAX_DSCALE, 1.0)
        step = step / over
        if _converged(step, tol):
            return step, None  # the damped step is below the tolerance: nothing to gain
        trial = _fit(smp, fit.p + step, fit.huber_k, fit.usable)
        if trial is not None and trial.cost < fit.cost:
            return step, trial
        lam *= 10
    return step, None


def _columns(fit: _Fit, dx: Array, dy: Array) -> tuple[Array, Array, Array]:
    """The Jacobian's columns over the valid samples, without the gain."""
    v = fit.valid
    if v.all():
        return fit.gx * dx + fit.gy * dy, fit.gx, fit.gy
    return fit.gx * dx[v] + fit.gy * dy[v], fit.gx, fit.gy


def _gram(left: list[Array] | tuple[Array, ...], right: tuple[Array, Array, Array]) -> Array:
    """The symmetric 3x3 matrix of dot products left[i] . right[j] (six of them)."""
    out = np.empty((3, 3))
    for i in range(3):
        for j in range(i, 3):
            out[i, j] = out[j, i] = float(left[i] @ right[j])
    return out


def _normal_equations(fit: _Fit, dx: Array, dy: Array) -> tuple[Array, Array]:
    """J^T W J and J^T W r with the Huber weights W, from six and three dot products.

    The Jacobian is never formed as an (n, 3) array: its columns and the weights are enough,
    and the dot products are a fraction of the cost of the stacked products.
    """
    cols = _columns(fit, dx, dy)
    ar = np.abs(fit.residual)
    wgt = np.minimum(1.0, fit.huber_k / np.maximum(ar, 1e-12))
    weighted = [c * wgt for c in cols]
    grad = np.array([float(c @ fit.residual) for c in weighted])
    return _gram(weighted, cols) * fit.gain ** 2, grad * fit.gain


def _normal(fit: _Fit, dx: Array, dy: Array) -> Array:
    """J^T J (unweighted), for the scale's standard error."""
    cols = _columns(fit, dx, dy)
    return _gram(cols, cols) * fit.gain ** 2


def _converged(step: Array, tol: float = 1.0) -> bool:
    """A step too small to matter: ``tol`` x (1e-4 of scale, 0.01 px of shift).

    0.01 px is a third of remap's sub-pixel bin (1/32 px); 1e-4 of scale moves the edge of a
    100 px box by 0.005 px and is at or above the scale's standard error measured on the KITTI
    drive's car and the rendered approaches (2e-5 to 1e-4).
    """
    return bool(abs(step[0]) < _TOL_SCALE * tol and abs(step[1]) < _TOL_SHIFT * tol
                and abs(step[2]) < _TOL_SHIFT * tol)


def _correlation(a: Array, b: Array) -> float:
    """Pearson's correlation of two samples (0 when either is constant)."""
    da, db = a - a.mean(), b - b.mean()
    norm = math.sqrt(float(da @ da) * float(db @ db))
    return float(da @ db) / norm if norm > 0 else 0.0


def align(key: Pyramid, cur: Pyramid, box: Box4, guess: tuple[float, float, float], *,
          min_level_px: float = 40.0, max_pixels: int = 20000, iterations: int = 20,
          search: float = 0.03, scales: Sequence[float] = (1.0,)) -> Alignment | None:
    """The scaled translation taking ``box`` (x, y, w, h) of ``key`` into ``cur``, or None.

    ``guess`` = (scale, tx, ty) in full-resolution pixels starts the coarsest level, after a
    correlation search (:func:`~ttcbench_segmenters.seeding.seed`) for the shift within
    ``search`` x the image width of it and, at each of ``scales`` x the guessed scale (more
    than one where the guess is stale: after frames that could not be measured); both
    pyramids need as many levels as :func:`levels_for` gives for the box's short side.
    """
    n = min(levels_for(min(box[2], box[3]), min_level_px), len(key.levels), len(cur.levels))
    f = 2.0 ** (n - 1)
    p = np.array([guess[0], guess[1] / f, guess[2] / f])
    p = seed(key.levels[n - 1], cur.levels[n - 1], (box[0] / f, box[1] / f, box[2] / f,
                                                    box[3] / f), p, search, scales)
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
