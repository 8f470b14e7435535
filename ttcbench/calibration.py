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

**By forecast time** (Mondrian conformal prediction, Vovk et al. 2005, ch. 4.5). One factor
for all frames gives the share L over all frames, not near contact: a model is more often
wrong in the last seconds, where the size grows fastest and a lag costs most, and right
beyond L far away. So the frames are split into bins by the model's own forecast, the
point TTC in seconds (:data:`FORECAST_BINS_S`: [0, 1), [1, 3), [3, 6) s and beyond 6 s or no
contact, the board's bins of the true TTC), known when the interval is given, and each bin
gets the conformal factor of its own scores: :math:`\hat r \pm z_L c_b \sigma_r` covers at
least L of the frames exchangeable with the calibration frames *of that bin*, and so at least
L overall. A bin with fewer scores than the quantile needs (:func:`min_bin_scores`) is
merged with its neighbour (towards the far bins) before the quantile is taken. The model
parameter ``interval_scale_by_ttc`` carries :math:`c_b / c` (the factors relative to the
pooled one), so ``interval_scale`` alone stays the pooled calibration;
:class:`IntervalScales` applies the product.
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ttcbench._api.interfaces import ByTtc, ScaleFactor
from ttcbench._api.values import Estimate
from ttcbench.intervals import rate_belief, rate_belief_arrays, rate_interval, z_score

__all__ = ["FORECAST_BINS_S", "N_BINS", "ByTtc", "IntervalScales", "ScaleFactor", "binned_scores",
           "conformal_scale", "forecast_bins", "min_bin_scores", "mondrian_of", "mondrian_scales",
           "nonconformity", "scaled", "scored_frames"]

#: upper edges (s) of the forecast-TTC bins of the calibration: [0, 1), [1, 3), [3, 6), the
#: rest (beyond 6 s, no contact forecast, no forecast)
FORECAST_BINS_S: tuple[float, ...] = (1.0, 3.0, 6.0)
N_BINS = len(FORECAST_BINS_S) + 1


@dataclass(frozen=True)
class IntervalScales:
    """A model's interval calibration: the pooled factor and its factors by forecast time.

    ``by_ttc[b]`` multiplies ``scale`` for a frame whose point TTC falls in bin ``b`` of
    :data:`FORECAST_BINS_S` (seconds: TTC frames / ``fps``).
    """

    scale: float = 1.0
    by_ttc: tuple[float, ...] = (1.0,) * N_BINS
    fps: float = 1.0

    @classmethod
    def of_params(cls, params: Mapping[str, Any], fps: float = 1.0) -> IntervalScales:
        """The calibration of a model's parameters (factors 1 where it lacks the options)."""
        by_ttc = params.get("interval_scale_by_ttc")
        return cls(float(params.get("interval_scale", 1.0)),
                   tuple(float(v) for v in by_ttc) if isinstance(by_ttc, (list, tuple))
                   else (1.0,) * N_BINS, float(fps))

    def at(self, ttc_frames: float) -> float:
        """The factor for a frame whose point forecast is ``ttc_frames`` (frames)."""
        t = ttc_frames / self.fps
        b = bisect.bisect_right(FORECAST_BINS_S, t) if math.isfinite(t) and t > 0 else N_BINS - 1
        return self.scale * self.by_ttc[b]


def forecast_bins(ttc_frames: NDArray[np.float64], fps: float) -> NDArray[np.intp]:
    """The bin of each frame's point forecast (nan, inf, <= 0: the last bin)."""
    t = np.asarray(ttc_frames, float) / fps
    t = np.where(np.isfinite(t) & (t > 0), t, np.inf)
    return np.searchsorted(np.asarray(FORECAST_BINS_S), t, side="right").astype(np.intp)


def binned_scores(ttc_true: NDArray[np.float64], ttc: NDArray[np.float64],
                  lo: NDArray[np.float64], hi: NDArray[np.float64], level: NDArray[np.float64],
                  fps: float, ran: IntervalScales | None = None
                  ) -> tuple[NDArray[np.float64], NDArray[np.intp]]:
    """The scores of one sequence's frames and the forecast bin of each.

    ``ran``: the calibration the intervals were given with; the scores are then stated in
    units of the model's own (unscaled) spread, so that a factor found from them replaces it.
    """
    ok = scored_frames(ttc_true, ttc, lo, hi, level)
    scores = nonconformity(ttc_true, ttc, lo, hi, level)
    bins = forecast_bins(ttc[ok], fps)
    if ran is not None:
        scores = scores * ran.scale * np.asarray(ran.by_ttc)[bins]
    return scores, bins


def mondrian_of(parts: Iterable[tuple[NDArray[np.float64], NDArray[np.intp]]], level: float
                ) -> tuple[float, tuple[float, ...]]:
    """:func:`mondrian_scales` over the (scores, bins) of several sequences."""
    found = list(parts)
    if not found:
        return math.nan, (1.0,) * N_BINS
    return mondrian_scales(np.concatenate([s for s, _ in found]),
                           np.concatenate([b for _, b in found]), level)


def min_bin_scores(level: float) -> int:
    """Scores a bin needs for its own factor: as many as the quantile needs (9 at 0.9).

    The conformal rank ceil((n + 1) L) is at most n from n >= L / (1 - L) on; the guarantee
    holds for any such n, the coverage a bin reaches scattering more the fewer it has.
    """
    return math.ceil(level / (1.0 - level) - 1e-9)


def mondrian_scales(scores: NDArray[np.float64], bins: NDArray[np.intp], level: float,
                    cap: float = 1000.0) -> tuple[float, tuple[float, ...]]:
    """The pooled factor and the bins' factors relative to it (see the module).

    Bins with fewer than :func:`min_bin_scores` scores are merged with the next bin (the last
    with the one before) until each group has enough; a bin without a factor (nan pooled
    factor, too few scores overall) gets 1.
    """
    pooled = conformal_scale(scores, level, cap)
    if not math.isfinite(pooled):
        return pooled, (1.0,) * N_BINS
    counts = np.bincount(bins, minlength=N_BINS)
    groups: list[list[int]] = []
    run: list[int] = []
    need = min_bin_scores(level)
    for b in range(N_BINS):
        run.append(b)
        if int(counts[run].sum()) >= need:
            groups.append(run)
            run = []
    if run:  # the far bins left without enough: with the group before (or alone, if none)
        if groups:
            groups[-1] += run
        else:
            groups.append(run)
    rel = [1.0] * N_BINS
    for g in groups:
        c = conformal_scale(scores[np.isin(bins, g)], level, cap)
        for b in g:
            rel[b] = c / pooled if math.isfinite(c) else 1.0
    return pooled, tuple(rel)


def scored_frames(ttc_true: NDArray[np.float64], ttc: NDArray[np.float64],
                  lo: NDArray[np.float64], hi: NDArray[np.float64],
                  level: NDArray[np.float64]) -> NDArray[np.bool_]:
    """The frames :func:`nonconformity` scores: approaching, with a belief on the rate."""
    rate, std = rate_belief_arrays(ttc, lo, hi, level)
    return np.asarray(np.isfinite(ttc_true) & (ttc_true > 0) & ~np.isnan(rate)
                      & ~np.isnan(std), bool)


def nonconformity(ttc_true: NDArray[np.float64], ttc: NDArray[np.float64],
                  lo: NDArray[np.float64], hi: NDArray[np.float64],
                  level: NDArray[np.float64]) -> NDArray[np.float64]:
    r"""The scores :math:`|1/\tau_{true} - \hat r| / \sigma_r` of the usable frames.

    The frames are those of :func:`scored_frames`, in order.
    """
    rate, std = rate_belief_arrays(ttc, lo, hi, level)
    ok = scored_frames(ttc_true, ttc, lo, hi, level)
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
