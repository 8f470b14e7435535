"""Pinhole relations between apparent size, apparent angle and time to contact.

Units: S' in pixels, f in pixels, theta in radians, times in frames.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ttcbench._api.values import Estimate

__all__ = ["IntervalsOf", "angle_to_size", "contact_from_path", "inverse_size_estimate",
           "size_to_angle", "tau"]


def size_to_angle(size_px: ArrayLike, focal_px: float) -> NDArray[np.float64]:
    """Apparent angle theta = 2 atan(S' / 2f) (the paper's Eqs. 3-4), radians."""
    return 2.0 * np.arctan(np.asarray(size_px, float) / (2.0 * focal_px))


def angle_to_size(theta: ArrayLike, focal_px: float) -> NDArray[np.float64]:
    """Apparent size S' = 2f tan(theta / 2), pixels; negative past theta = pi (contact)."""
    return 2.0 * focal_px * np.tan(np.asarray(theta, float) / 2.0)


def tau(size: float, rate: float) -> float:
    """Tau margin (the paper's Eq. 2) S / (dS/dt) in frames, for an apparent size.

    The paper writes tau = -S/(dS/dt) for a closing distance; for an apparent size, which grows
    while approaching, the sign flips so that an approaching obstacle gives a positive TTC.
    Returns ``inf`` when not approaching (rate <= 0) and ``nan`` for undefined inputs.
    """
    if not (math.isfinite(size) and math.isfinite(rate)) or size <= 0:
        return math.nan
    if rate <= 0:
        return math.inf
    return size / rate


def contact_from_path(path: ArrayLike, horizon: int | None = None) -> float:
    """Frames ahead until contact along a forecast size path (step j = j + 1 frames ahead).

    Contact is where the inverse size y = 1/S' reaches 0: S' = inf gives y = 0 and a negative
    S' (a model whose 1/S' crossed zero) gives y < 0. The crossing is interpolated linearly in y
    between the last step before it and the first at or past it (step 0 = now, not included
    in ``path``, is taken from the first element's backward extrapolation only when the first
    element already crossed). Returns ``inf`` when no contact occurs within the path or within
    ``horizon`` frames; never negative or nan for a finite path.
    """
    s = np.asarray(path, float)
    if horizon is not None:
        s = s[:horizon]
    with np.errstate(divide="ignore"):
        y = np.where(np.isinf(s), 0.0, 1.0 / s)
    valid = np.isfinite(y)
    if not valid.any():
        return math.inf
    crossed = np.flatnonzero(valid & (y <= 0))
    if crossed.size == 0:
        return math.inf
    j = int(crossed[0])
    if j == 0 or not valid[j - 1]:
        return float(j + 1)
    y0, y1 = y[j - 1], y[j]
    return float(j + y0 / (y0 - y1))


#: the intervals of an estimate from its TTC and contact: (ttc_interval, contact_interval)
IntervalsOf = Callable[[float, float], tuple[tuple[float, float] | None,
                                             tuple[float, float] | None]]


def inverse_size_estimate(y: float, y_rate: float, focal_px: float,
                          contact_in: Callable[[], float] | None = None, *,
                          intervals: IntervalsOf | None = None, level: float = 0.9,
                          size_accel: float = math.nan,
                          extra: Mapping[str, float] | None = None) -> Estimate:
    r"""The estimate of a model whose state is the inverse size y = f/S' and its rate.

    y = f/S' = Z/H (distance in obstacle sizes) falls linearly to 0 at constant closing
    speed. Size :math:`S' = f/y` px, rate :math:`\dot S' = -f \dot y / y^2` px/frame, TTC
    :math:`\tau = -y/\dot y` frames (inf when :math:`\dot y \ge 0`). ``contact_in`` computes
    the frames until contact of the model's own motion (for instance the first root of a
    constant-acceleration path); it is called only for an approaching obstacle, and without
    it contact comes at tau (constant rate).

    At contact (:math:`y \le 0`: the model believes the obstacle is reached) every model gives
    size inf, rate inf, TTC 0 and contact 0; non-finite inputs give an all-nan estimate.
    ``intervals(ttc, contact)``, when given, returns the predictive intervals at ``level``
    (see :mod:`ttcbench.intervals`); ``size_accel`` and ``extra`` pass through. The estimate is
    built once: this is every frame's path.
    """
    if not (math.isfinite(y) and math.isfinite(y_rate)):
        return Estimate.unknown()
    if y <= 0:
        return Estimate(size=math.inf, size_rate=math.inf, ttc_frames=0.0, contact_in=0.0)
    ttc = -y / y_rate if y_rate < 0 else math.inf
    contact = math.inf
    if math.isfinite(ttc):
        contact = contact_in() if contact_in is not None else ttc
    ttc_iv, contact_iv = intervals(ttc, contact) if intervals is not None else (None, None)
    return Estimate(size=focal_px / y, size_rate=-focal_px * y_rate / (y * y), ttc_frames=ttc,
                    contact_in=contact, ttc_interval=ttc_iv, contact_interval=contact_iv,
                    level=level, size_accel=size_accel, extra=extra or {})
