"""Entry point: registers ``sysid`` (python-control is imported only when a model runs)."""

from __future__ import annotations

from ttcbench import SizeModel, hookimpl

from .model import SysIdModel


@hookimpl
def ttcbench_size_models() -> list[type[SizeModel]]:
    """Register ``sysid``."""
    return [SysIdModel]
