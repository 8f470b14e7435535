"""Ground truth from a measured distance: closing speed, TTC and contact, the documented way.

Real recordings give the distance to the obstacle's nearest surface (a lidar percentile, a
range finder), not its TTC. :func:`truth_from_distance` turns a per-frame distance into
:class:`~ttcbench.GroundTruth`:

- **closing speed** v = -dd/dt (m/s) by a Savitzky-Golay derivative: a polynomial of degree
  ``order`` fitted by least squares to the distances within ``window_s`` around each frame,
  differentiated there. Missing distances (nan: a bad scan, no range reading) are left out of
  the fits rather than interpolated, so a gap never makes a jump; a frame needs at least
  ``order + 2`` distances in its window, else its speed is missing;
- **TTC** = d / (v / fps) frames where v exceeds ``min_speed_mps`` (approaching), blank
  (nan) otherwise: a standing or receding obstacle has no time to contact;
- **contact**: only where the distance itself reaches zero within the recording, at the
  frame where it crosses (linear interpolation); the frames before it carry that frame,
  the others none. A forecast of contact beyond the recording is never invented.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from ttcbench._api.values import GroundTruth

__all__ = ["savgol_derivative", "truth_from_distance"]

Array = NDArray[np.float64]


def savgol_derivative(values: Array, window: int, order: int) -> Array:
    """First derivative per sample of a uniformly sampled series with missing values (nan).

    At each sample the ``window`` samples centred on it (shifted inwards at the ends, as
    SciPy's ``savgol_filter`` with ``mode='interp'``) are fitted by a polynomial of degree
    ``order`` over their finite values; its slope at the sample is the derivative (units per
    sample). With no missing values this equals ``scipy.signal.savgol_filter(values, window,
    order, deriv=1)``.
    """
    y = np.asarray(values, dtype=float)
    n = y.size
    out = np.full(n, np.nan)
    if window % 2 == 0 or window <= order:
        raise ValueError(f"'window' must be odd and > order (got {window}, order {order})")
    half = window // 2
    for i in range(n):
        lo = min(max(i - half, 0), max(n - window, 0))
        idx = np.arange(lo, min(lo + window, n))
        ok = np.isfinite(y[idx])
        if ok.sum() < order + 2 or not np.isfinite(y[i]):
            continue
        t = (idx[ok] - i).astype(float)
        coef = np.polynomial.polynomial.polyfit(t, y[idx][ok], order)
        out[i] = coef[1]
    return out


def truth_from_distance(distance_m: Array, fps: float, *, window_s: float = 1.0,
                        order: int = 2, min_speed_mps: float = 0.1) -> GroundTruth:
    """Ground truth of a sequence from the distance to the obstacle in every frame.

    Parameters
    ----------
    distance_m : ndarray
        Distance to the nearest surface per nominal frame, m (nan: unknown).
    fps : float
        Nominal frames per second.
    window_s : float
        Savitzky-Golay window, s (rounded to an odd number of frames, at least order + 2).
    order : int
        Savitzky-Golay polynomial degree.
    min_speed_mps : float
        Least closing speed for a TTC, m/s.
    """
    d = np.asarray(distance_m, dtype=float)
    window = max(round(window_s * fps) | 1, (order + 2) | 1)
    window = min(window, d.size if d.size % 2 else d.size - 1)
    speed = np.full(d.size, np.nan)
    if window > order:
        speed = -savgol_derivative(d, window, order) * fps
    with np.errstate(invalid="ignore", divide="ignore"):
        ttc = np.where(speed > min_speed_mps, d / (speed / fps), np.nan)
    return GroundTruth(ttc_frames=ttc, collision_frame=_contact(d), distance_m=d)


def _contact(d: Array) -> Array:
    """The frame where the distance first reaches zero, for the frames before it."""
    out = np.full(d.size, np.nan)
    hit = np.flatnonzero(np.isfinite(d) & (d <= 0))
    if hit.size == 0:
        return out
    k = int(hit[0])
    prev = np.flatnonzero(np.isfinite(d[:k]))
    if prev.size == 0:
        frame = float(k)
    else:
        j = int(prev[-1])
        frame = j + (k - j) * d[j] / (d[j] - d[k]) if d[j] != d[k] else float(k)
    out[: k + 1] = frame if math.isfinite(frame) else float(k)
    return out
