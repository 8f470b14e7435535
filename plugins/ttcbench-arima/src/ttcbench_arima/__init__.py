"""ARIMA size model for ttcbench (``arima``)."""

from __future__ import annotations

from .model import ArimaModel

__all__ = ["ArimaModel"]
