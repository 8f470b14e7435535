"""Kalman-filter size models for ttcbench.

``scalar-kalman`` (the paper's filter), ``cv-kalman``, ``inverse-kalman`` and ``imm``.
"""

from __future__ import annotations

from .cv import CVKalman
from .imm import ImmKalman
from .inverse import InverseKalman
from .scalar import ScalarKalman

__all__ = ["CVKalman", "ImmKalman", "InverseKalman", "ScalarKalman"]
