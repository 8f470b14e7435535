"""Entry point: registers ``arima`` (statsmodels is imported only when a model runs)."""

from __future__ import annotations

from ttcbench import SizeModel, hookimpl

from .model import ArimaModel


@hookimpl
def ttcbench_size_models() -> list[type[SizeModel]]:
    """Register ``arima``."""
    return [ArimaModel]


@hookimpl
def ttcbench_bench_items() -> list[object]:
    """``ttcbench bench``: incremental update vs refitting every frame."""
    from .bench import refit_vs_incremental

    return [refit_vs_incremental]
