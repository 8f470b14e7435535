r"""Calibrated TTC intervals: split-conformal scaling of a model's belief on 1/TTC.

A model states its TTC interval at level L; read back as a Gaussian belief on the expansion
rate :math:`r = 1/\tau` (:func:`ttcbench.intervals.rate_belief`: exact for the built-in models,
whose intervals are symmetric in r), it is :math:`\hat r \pm z_L \sigma_r`. A model whose
noise settings do not match the footage is over- or under-confident: its intervals cover far
more or far less than L.

**Calibration** (split conformal, Vovk et al. 2005; Lei et al. 2018). On calibration frames
(the dev split: approaching frames with a true TTC and an interval) the nonconformity score
is :math:`s = |1/\tau_{true} - \hat r| / \sigma_r`. With n scores, the factor is

.. math:: c = s_{(\lceil (n + 1) L \rceil)} / z_L,

the conformal quantile over the normal one, so that :math:`\hat r \pm z_L c\,\sigma_r` covers
at least a share L of frames exchangeable with the calibration frames (frames of one sequence
are correlated: the guarantee holds for scenes like the dev scenes, which is why the test
split reports the coverage that was reached). ``interval_scale`` (a parameter of every size
model) carries c; the runner applies it to every frame's intervals (:func:`scaled`).
"""

from __future__ import annotations

import math
from collections.abc import Iterable

import numpy as np
from numpy.typing import NDArray

from ttcbench._api.values import Estimate
from ttcbench.intervals import rate_belief, rate_belief_arrays, rate_interval, z_score

__all__ = ["conformal_scale", "nonconformity", "scaled"]


def nonconformity(ttc_true: NDArray[np.float64], ttc: NDArray[np.float64],
                  lo: NDArray[np.float64], hi: NDArray[np.float64],
                  level: NDArray[np.float64]) -> NDArray[np.float64]:
    r"""The scores :math:`|1/\tau_{true} - \hat r| / \sigma_r` of the usable frames."""
    rate, std = rate_belief_arrays(ttc, lo, hi, level)
    ok = np.isfinite(ttc_true) & (ttc_true > 0) & ~np.isnan(rate) & ~np.isnan(std)
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.abs(1.0 / ttc_true[ok] - rate[ok]) / std[ok]
    # a frame no spread can cover (surely not approaching, contact now) scores inf
    return np.asarray(np.where(np.isnan(s), np.inf, s), float)


def conformal_scale(scores: Iterable[float], level: float, cap: float = 1000.0) -> float:
    """The factor c of the conformal quantile of ``scores`` at ``level`` (nan: too few).

    Fewer than ``1 / (1 - level)`` scores cannot give the quantile (it would be infinite).
    Where more than a share 1 - L of the frames no spread can cover (infinite scores), the
    factor covers every frame that can be covered (the largest finite score); it is at most
    ``cap`` (the bound of ``interval_scale``).
    """
    s = np.sort(np.asarray(list(scores), float))
    n = len(s)
    rank = math.ceil((n + 1) * level)
    if n == 0 or rank > n:
        return math.nan
    q = float(s[rank - 1])
    if math.isinf(q):
        finite = s[np.isfinite(s)]
        if not finite.size:
            return math.nan
        q = float(finite[-1])
    return min(q / z_score(level), cap)


def scaled(est: Estimate, scale: float) -> Estimate:
    """``est`` with its intervals' spread in 1/TTC multiplied by ``scale``.

    Each interval is read as a belief on the rate (:func:`~ttcbench.intervals.rate_belief`,
    the contact interval about the contact forecast) and stated again with ``scale`` times
    its spread; an interval that says "surely not approaching" stays as it is.
    """
    if scale == 1.0 or est.ttc_interval is None:
        return est
    ttc_iv = _widened(est.ttc_frames, est.ttc_interval, est.level, scale)
    contact_iv = est.contact_interval
    if contact_iv is not None:
        centre = est.contact_in if est.contact_in is not None else est.ttc_frames
        contact_iv = _widened(centre, contact_iv, est.level, scale)
    return Estimate(size=est.size, size_rate=est.size_rate, ttc_frames=est.ttc_frames,
                    contact_in=est.contact_in, ttc_interval=ttc_iv,
                    contact_interval=contact_iv, level=est.level, size_accel=est.size_accel,
                    extra=est.extra)


def _widened(point: float, iv: tuple[float, float], level: float,
             scale: float) -> tuple[float, float]:
    rate, std = rate_belief(point, iv, level)
    if not (math.isfinite(rate) and math.isfinite(std)):
        return iv
    out = rate_interval(rate, std * scale, level)
    if out is None:
        return iv
    lo, hi = out
    if math.isinf(iv[1]):  # "no contact" was within the interval: it stays within
        hi = math.inf
    # the point estimate stays inside its interval (a one-sided belief centred on it does)
    if math.isfinite(point):
        lo, hi = min(lo, point), max(hi, point)
    return lo, hi
