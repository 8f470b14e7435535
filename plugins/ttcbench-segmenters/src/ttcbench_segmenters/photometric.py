r"""Direct (photometric) alignment of an image region by a similarity (scale, roll, shift).

Lucas-Kanade on the intensities, not on features, so that it works where there are no
corners: a painted wall's faint mottle, a door's panel, a car's rear under blur and JPEG.

Model: a point :math:`x` of the key frame's region maps to
:math:`x' = c + \begin{pmatrix} \alpha & -\beta \\ \beta & \alpha \end{pmatrix} (x - c) + t`
in the current frame (:math:`c` the region's centre, :math:`t` the translation, the scale
change :math:`s = \sqrt{\alpha^2 + \beta^2}` and the roll :math:`\operatorname{atan2}(\beta,
\alpha)` about the optical axis: a hand-held or flying camera rolls by degrees between two
frames, and a roll of 2 degrees moves the corners of a 400 px region by 7 px, past the basin
of a scale-and-shift fit; with ``rotation`` off, :math:`\beta = 0`). The key intensities
are matched as :math:`T(x) \approx g\,I(x') + o`, the gain :math:`g > 0` and offset
:math:`o` solved in closed form at every step (auto-exposure steps, flicker). The parameters
:math:`p = (\alpha, \beta, t_x, t_y)` (linear in the warp) minimise the Huber loss of the
residuals (scale 1.345 x the residuals' MAD: pixels of another motion, a passing car,
specular glints, count less) by Levenberg-Marquardt Gauss-Newton steps with the Jacobian
:math:`g\,\nabla I(x') \cdot [x - c,\ R_{90}(x - c),\ e_x,\ e_y]`, coarse to fine over an
image pyramid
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
standard error of :math:`s`, :math:`\hat\sigma_r \sqrt{u^T (J^T J)^{-1} u}` with
:math:`u = (\alpha, \beta, 0, 0) / s`, the residual scatter propagated through the
Gauss-Newton normal matrix: a region with too little texture to fix its scale has a large one
and is refused by the caller.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import cv2
import numpy as np
from numpy.typing import NDArray

from .pyramid import Pyramid, levels_for
from .seeding import seed

__all__ = ["Alignment", "Pyramid", "align", "levels_for"]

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
    """A region's motion: x' = centre + scale R(roll) (x - centre) + (tx, ty), its quality."""

    scale: float
    tx: float
    ty: float
    ncc: float
    scale_std: float
    roll: float = 0.0  # radians, positive: the content turns clockwise in the image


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
    # x' = c + A (x - c) + t, A = [[a, -b], [b, a]], in float32 (the maps remap takes)
    a, b = float(p[0]), float(p[1])
    cx, cy = float(smp.centre[0]), float(smp.centre[1])
    mx = smp.xs * np.float32(a) + np.float32(cx * (1 - a) + b * cy + p[2])
    my = smp.ys * np.float32(a) + np.float32(cy * (1 - a) - b * cx + p[3])
    if b != 0.0:
        mx -= smp.ys * np.float32(b)
        my += smp.xs * np.float32(b)
    h, w = smp.cur.levels[smp.level].shape
    valid = ((mx >= 0) & (my >= 0) & (mx <= w - 1) & (my <= h - 1)).ravel()
    if usable is not None:
        valid &= usable
    n = valid.size if usable is None else int(np.count_nonzero(usable))
    n_valid = int(np.count_nonzero(valid))
    if n_valid < _MIN_POINTS or not a > 0:  # a > 0: scale positive, roll within 90 degrees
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
           iterations: int, rotation: bool) -> tuple[_Fit, Array] | None:
    """Gauss-Newton/LM on one level; ``p`` with the translation in this level's pixels."""
    smp = _samples(key, cur, level, box, max_pixels)
    if smp is None:
        return None
    h, w = cur.levels[level].shape
    # the samples in view at the start: the cost is compared over them (a box larger than
    # the image would otherwise be pulled to a smaller scale, where more samples stay in)
    mx = smp.centre[0] + p[0] * smp.dx - p[1] * smp.dy + p[2]
    my = smp.centre[1] + p[1] * smp.dx + p[0] * smp.dy + p[3]
    usable = (mx >= 1) & (my >= 1) & (mx <= w - 2) & (my <= h - 2)
    fit = _fit(smp, p, usable=usable)
    if fit is None:
        return None
    lam = 1e-3
    tol = 1.0 if level == 0 else _COARSE_TOL
    for _ in range(iterations):
        normal, grad = _normal_equations(fit, smp.dx, smp.dy, rotation)
        step_p, better = _damped_step(smp, fit, normal, grad, lam, tol, rotation)
        if better is None:
            break
        fit, lam = better, max(lam / 10, 1e-6)
        if _converged(step_p, tol):
            break
    return fit, _normal(fit, smp.dx, smp.dy, rotation)


def _damped_step(smp: _Samples, fit: _Fit, normal: Array, grad: Array, lam: float,
                 tol: float, rotation: bool) -> tuple[Array, _Fit | None]:
    """Raise the damping until a step lowers the cost (at most ``_TRIES`` tries)."""
    diag = np.diag(np.diag(normal) + 1e-9)
    step: Array = np.zeros(4)
    for _ in range(_TRIES):
        try:
            solved = np.asarray(np.linalg.solve(normal + lam * diag, grad), np.float64)
        except np.linalg.LinAlgError:
            return step, None
        step = solved if rotation else np.insert(solved, 1, 0.0)
        # a trust region: at most _MAX_SHIFT px (of this level) and _MAX_DSCALE a step (of
        # scale or roll: both move a point at the box's edge by as much), so that a periodic
        # texture (tiles, bricks) does not send the box a whole period away
        over = max(math.hypot(step[2], step[3]) / _MAX_SHIFT,
                   math.hypot(step[0], step[1]) / _MAX_DSCALE, 1.0)
        step = step / over
        if _converged(step, tol):
            return step, None  # the damped step is below the tolerance: nothing to gain
        trial = _fit(smp, fit.p + step, fit.huber_k, fit.usable)
        if trial is not None and trial.cost < fit.cost:
            return step, trial
        lam *= 10
    return step, None


def _columns(fit: _Fit, dx: Array, dy: Array, rotation: bool) -> tuple[Array, ...]:
    """The Jacobian's columns over the valid samples, without the gain (d/d(a, b, tx, ty)).

    The warp's derivatives are taken at the identity rotation (the Jacobian of x' in a and b
    is (x - c) and its quarter turn whatever a and b are: the warp is linear in them).
    """
    v = fit.valid
    if not v.all():
        dx, dy = dx[v], dy[v]
    scale = fit.gx * dx + fit.gy * dy
    if not rotation:
        return scale, fit.gx, fit.gy
    return scale, fit.gy * dx - fit.gx * dy, fit.gx, fit.gy


def _gram(left: Sequence[Array], right: Sequence[Array]) -> Array:
    """The symmetric matrix of dot products left[i] . right[j]."""
    n = len(left)
    out = np.empty((n, n))
    for i in range(n):
        for j in range(i, n):
            out[i, j] = out[j, i] = float(left[i] @ right[j])
    return out


def _normal_equations(fit: _Fit, dx: Array, dy: Array, rotation: bool
                      ) -> tuple[Array, Array]:
    """J^T W J and J^T W r with the Huber weights W, from dot products of the columns.

    The Jacobian is never formed as an (n, 4) array: its columns and the weights are enough,
    and the dot products are a fraction of the cost of the stacked products.
    """
    cols = _columns(fit, dx, dy, rotation)
    ar = np.abs(fit.residual)
    wgt = np.minimum(1.0, fit.huber_k / np.maximum(ar, 1e-12))
    weighted = [c * wgt for c in cols]
    grad = np.array([float(c @ fit.residual) for c in weighted])
    return _gram(weighted, cols) * fit.gain ** 2, grad * fit.gain


def _normal(fit: _Fit, dx: Array, dy: Array, rotation: bool) -> Array:
    """J^T J (unweighted), for the scale's standard error."""
    cols = _columns(fit, dx, dy, rotation)
    return _gram(cols, cols) * fit.gain ** 2


def _converged(step: Array, tol: float = 1.0) -> bool:
    """A step too small to matter: ``tol`` x (1e-4 of scale, 0.01 px of shift).

    0.01 px is a third of remap's sub-pixel bin (1/32 px); 1e-4 of scale moves the edge of a
    100 px box by 0.005 px and is at or above the scale's standard error measured on the KITTI
    drive's car and the rendered approaches (2e-5 to 1e-4).
    """
    return bool(abs(step[0]) < _TOL_SCALE * tol and abs(step[1]) < _TOL_SCALE * tol
                and abs(step[2]) < _TOL_SHIFT * tol and abs(step[3]) < _TOL_SHIFT * tol)


def _correlation(a: Array, b: Array) -> float:
    """Pearson's correlation of two samples (0 when either is constant)."""
    da, db = a - a.mean(), b - b.mean()
    norm = math.sqrt(float(da @ da) * float(db @ db))
    return float(da @ db) / norm if norm > 0 else 0.0


def align(key: Pyramid, cur: Pyramid, box: Box4, guess: tuple[float, float, float], *,
          min_level_px: float = 40.0, max_pixels: int = 20000, iterations: int = 20,
          search: float = 0.03, scales: Sequence[float] = (1.0,),
          rotation: bool = False) -> Alignment | None:
    """The similarity taking ``box`` (x, y, w, h) of ``key`` into ``cur``, or None.

    ``guess`` = (scale, tx, ty) in full-resolution pixels starts the coarsest level (no
    roll), after a correlation search (:func:`~ttcbench_segmenters.seeding.seed`) for the
    shift within ``search`` x the image width of it and, at each of ``scales`` x the guessed
    scale (more than one where the guess is stale: after frames that could not be measured);
    both pyramids need as many levels as :func:`levels_for` gives for the box's short side.
    ``rotation``: fit the roll too (else the warp is a scaled translation).
    """
    n = min(levels_for(min(box[2], box[3]), min_level_px), len(key.levels), len(cur.levels))
    f = 2.0 ** (n - 1)
    start = seed(key.levels[n - 1], cur.levels[n - 1], (box[0] / f, box[1] / f, box[2] / f,
                                                        box[3] / f),
                 np.array([guess[0], guess[1] / f, guess[2] / f]), search, scales)
    p = np.array([start[0], 0.0, start[1], start[2]])
    fit: _Fit | None = None
    normal = np.eye(4 if rotation else 3)
    for level in range(n - 1, -1, -1):
        found = _level(key, cur, level, box, p, max_pixels, iterations, rotation)
        if found is None:
            return None
        fit, normal = found
        p = fit.p * (1.0, 1.0, 2.0, 2.0) if level > 0 else fit.p
    assert fit is not None
    ncc = _correlation(fit.target, fit.image)
    sigma = 1.4826 * float(np.median(np.abs(fit.residual)))
    scale = math.hypot(float(p[0]), float(p[1]))
    # the scale's gradient in the parameters: (a, b) / s (only a without the roll)
    u = np.array([p[0], p[1], 0.0, 0.0]) / scale if rotation else np.array([1.0, 0.0, 0.0])
    try:
        scale_std = sigma * math.sqrt(max(float(u @ np.linalg.inv(normal) @ u), 0.0))
    except np.linalg.LinAlgError:
        scale_std = math.inf
    return Alignment(scale, float(p[2]), float(p[3]), ncc, scale_std,
                     math.atan2(float(p[1]), float(p[0])))
