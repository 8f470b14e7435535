"""Kalman-filter size models for ttcbench.

``scalar-kalman`` (the paper's filter), ``cv-kalman`` and ``inverse-kalman``.
"""

from __future__ import annotations

from .cv import CVKalman
from .inverse import InverseKalman
from .scalar import ScalarKalman

__all__ = ["CVKalman", "InverseKalman", "ScalarKalman"]
