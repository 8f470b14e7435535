"""Kalman-filter size models for ttcbench: ``scalar-kalman`` (the paper's filter)."""

from __future__ import annotations

from .scalar import ScalarKalman

__all__ = ["ScalarKalman"]
