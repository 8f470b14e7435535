"""``ttcbench bench`` items of the Kalman models: the cost of one frame."""

from __future__ import annotations

import time

import numpy as np

from ttcbench import Measurement, SizeModel
from ttcbench.bench import BenchContext, BenchRow

from .cv import CVKalman
from .imm import ImmKalman
from .inverse import InverseKalman
from .scalar import ScalarKalman

__all__ = ["model_costs"]

#: microseconds per frame each model promises (None: no promise)
_BUDGET_US: dict[type[SizeModel], float | None] = {
    ScalarKalman: None, CVKalman: None, InverseKalman: None, ImmKalman: 200.0}


def _cost_us(model: SizeModel, sizes: np.ndarray, repeat: int = 3) -> float:
    """Least mean time of ``update`` over ``repeat`` passes, each from a fresh state."""
    stream = [Measurement(size=float(s)) for s in sizes]
    best = float("inf")
    for _ in range(repeat):
        model.reset()
        t0 = time.perf_counter()
        for z in stream:
            model.update(z)
        best = min(best, (time.perf_counter() - t0) / len(stream))
    return best * 1e6


def model_costs(ctx: BenchContext) -> list[BenchRow]:
    """Per-frame cost of every Kalman model on the bench sequence's true sizes + 1 px noise."""
    rng = np.random.default_rng(0)
    sizes = np.maximum(ctx.truth.size_px + rng.normal(0, 1.0, len(ctx.truth)), 1.0)
    rows = []
    for cls, budget in _BUDGET_US.items():
        us = _cost_us(cls(ctx.camera), sizes)
        rows.append(BenchRow("4 model cost", cls.name, us, "us",
                             f"<= {budget:g}" if budget else "",
                             (us <= budget) if budget else None))
    return rows
