"""The robot's motion toward the obstacle: piecewise-constant acceleration along the path.

Positions are in metres travelled along the optical axis from the start, times in seconds.
A braking phase stops the robot at speed 0 (brakes do not reverse it); a negative initial
speed means the obstacle recedes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

__all__ = ["Motion", "Phase", "ProfileMotion"]


@dataclass(frozen=True)
class Phase:
    """From ``start_s`` on, accelerate at ``accel_mps2`` (m/s^2)."""

    start_s: float
    accel_mps2: float


@dataclass(frozen=True)
class _Segment:
    t0: float
    t1: float  # may be inf
    p0: float
    v0: float
    a: float

    def at(self, t: float) -> tuple[float, float]:
        tau = t - self.t0
        return self.p0 + self.v0 * tau + 0.5 * self.a * tau * tau, self.v0 + self.a * tau

    def first_reach(self, d: float) -> float | None:
        """Earliest time in the segment at which position reaches ``d`` (moving forward)."""
        if self.p0 >= d:
            return self.t0
        a, b, c = 0.5 * self.a, self.v0, self.p0 - d
        roots: list[float]
        if abs(a) < 1e-15:
            roots = [-c / b] if b > 0 else []
        else:
            disc = b * b - 4 * a * c
            if disc < 0:
                return None
            sq = math.sqrt(disc)
            roots = sorted(r for r in ((-b - sq) / (2 * a), (-b + sq) / (2 * a)) if r >= 0)
        for tau in roots:
            if self.t0 + tau <= self.t1:
                return self.t0 + tau
        return None


class Motion:
    """Speed profile of the robot.

    Parameters
    ----------
    speed_mps : float
        Initial closing speed in m/s (negative: the obstacle recedes).
    phases : list of Phase
        Acceleration phases, sorted by start time; before the first, acceleration is 0.
    """

    def __init__(self, speed_mps: float, phases: list[Phase] | None = None) -> None:
        self.speed_mps = speed_mps
        self.phases = sorted(phases or [], key=lambda p: p.start_s)
        self._segments = self._build()

    def _build(self) -> list[_Segment]:
        starts = [(0.0, 0.0)] + [(max(p.start_s, 0.0), p.accel_mps2) for p in self.phases]
        segments: list[_Segment] = []
        p, v = 0.0, self.speed_mps
        for i, (t0, a) in enumerate(starts):
            t1 = starts[i + 1][0] if i + 1 < len(starts) else math.inf
            if t1 <= t0 and i + 1 < len(starts):
                continue
            if v > 0 and a < 0 and t0 - v / a < t1:  # braking to a standstill within the phase
                t_stop = t0 - v / a
                seg = _Segment(t0, t_stop, p, v, a)
                segments.append(seg)
                p, _ = seg.at(t_stop)
                v = 0.0
                segments.append(_Segment(t_stop, t1, p, 0.0, 0.0))
            else:
                seg = _Segment(t0, t1, p, v, a)
                segments.append(seg)
                if math.isfinite(t1):
                    p, v = seg.at(t1)
        return segments

    def _segment(self, t: float) -> _Segment:
        for seg in self._segments:
            if t < seg.t1:
                return seg
        return self._segments[-1]

    def position(self, t: NDArray[np.float64]) -> NDArray[np.float64]:
        """Distance travelled (m) at times ``t`` (s)."""
        return np.array([self._segment(float(x)).at(float(x))[0] for x in np.atleast_1d(t)])

    def speed(self, t: NDArray[np.float64]) -> NDArray[np.float64]:
        """Closing speed (m/s) at times ``t`` (s)."""
        return np.array([self._segment(float(x)).at(float(x))[1] for x in np.atleast_1d(t)])

    def time_to_travel(self, d: float) -> float:
        """First time (s) at which the robot has travelled ``d`` metres; inf if never."""
        for seg in self._segments:
            t = seg.first_reach(d)
            if t is not None:
                return t
        return math.inf


class ProfileMotion:
    """A speed profile given as samples ``(time_s, speed_mps)``, linear between them.

    Before the first sample the speed is the first sample's, after the last the last's. The
    position is the exact integral of the piecewise-linear speed (trapezoids); the speed may
    change sign (the robot backs off).
    """

    def __init__(self, times_s: NDArray[np.float64], speeds_mps: NDArray[np.float64]) -> None:
        order = np.argsort(times_s, kind="stable")
        t, v = np.asarray(times_s, float)[order], np.asarray(speeds_mps, float)[order]
        if t[0] > 0:
            t, v = np.concatenate([[0.0], t]), np.concatenate([[v[0]], v])
        self.t, self.v = t, v
        self.p = np.concatenate([[0.0], np.cumsum(np.diff(t) * (v[1:] + v[:-1]) / 2)])

    def speed(self, t: NDArray[np.float64]) -> NDArray[np.float64]:
        """Closing speed (m/s) at times ``t`` (s)."""
        return np.asarray(np.interp(np.atleast_1d(t), self.t, self.v), float)

    def position(self, t: NDArray[np.float64]) -> NDArray[np.float64]:
        """Distance travelled (m) at times ``t`` (s)."""
        tt = np.atleast_1d(np.asarray(t, float))
        i = np.clip(np.searchsorted(self.t, tt, side="right") - 1, 0, len(self.t) - 1)
        dt = tt - self.t[i]
        v0 = self.v[i]
        slope = np.zeros_like(dt)
        inner = i < len(self.t) - 1
        j = i[inner]
        slope[inner] = (self.v[j + 1] - v0[inner]) / (self.t[j + 1] - self.t[j])
        return np.asarray(self.p[i] + v0 * dt + 0.5 * slope * dt * dt, float)

    def time_to_travel(self, d: float) -> float:
        """First time (s) at which the robot has travelled ``d`` metres; inf if never."""
        if d <= 0:
            return 0.0
        hit = np.flatnonzero(self.p >= d)
        if hit.size == 0:
            v = self.v[-1]
            return float(self.t[-1] + (d - self.p[-1]) / v) if v > 0 else math.inf
        j = int(hit[0])
        lo, hi = self.t[j - 1], self.t[j]
        for _ in range(60):  # bisection in the segment, where position is monotone enough
            mid = (lo + hi) / 2
            if float(self.position(np.array([mid]))[0]) >= d:
                hi = mid
            else:
                lo = mid
        return float(hi)
