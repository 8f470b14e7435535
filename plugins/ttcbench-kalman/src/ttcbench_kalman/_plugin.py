"""Entry point: registers this distribution's size models with ttcbench."""

from __future__ import annotations

from ttcbench import SizeModel, hookimpl

from .cv import CVKalman
from .imm import ImmKalman
from .inverse import InverseKalman
from .scalar import ScalarKalman


@hookimpl
def ttcbench_size_models() -> list[type[SizeModel]]:
    """Register ``scalar-kalman``, ``cv-kalman``, ``inverse-kalman`` and ``imm``."""
    return [ScalarKalman, CVKalman, InverseKalman, ImmKalman]


@hookimpl
def ttcbench_bench_items() -> list[object]:
    """``ttcbench bench``: the cost of one frame of every model (imm: <= 200 us)."""
    from .bench import model_costs

    return [model_costs]
