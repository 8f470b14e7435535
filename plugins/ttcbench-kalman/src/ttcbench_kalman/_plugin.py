"""Entry point: registers this distribution's size models with ttcbench."""

from __future__ import annotations

from ttcbench import SizeModel, hookimpl

from .scalar import ScalarKalman


@hookimpl
def ttcbench_size_models() -> list[type[SizeModel]]:
    """Register ``scalar-kalman``."""
    return [ScalarKalman]
