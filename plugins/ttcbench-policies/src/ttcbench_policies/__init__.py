"""Collision-warning policies for ttcbench: threshold, hysteresis, probabilistic, stop-aware."""

from __future__ import annotations

from .rules import Hysteresis, Threshold
from .uncertain import Probabilistic, StopAware

__all__ = ["Hysteresis", "Probabilistic", "StopAware", "Threshold"]
