"""Entry point: registers the four warning policies."""

from __future__ import annotations

from ttcbench import Policy, hookimpl

from .rules import Hysteresis, Threshold
from .uncertain import Probabilistic, StopAware


@hookimpl
def ttcbench_policies() -> list[type[Policy]]:
    """Register ``threshold``, ``hysteresis``, ``probabilistic`` and ``stop-aware``."""
    return [Threshold, Hysteresis, Probabilistic, StopAware]
