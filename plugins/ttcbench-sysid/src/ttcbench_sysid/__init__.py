"""System-identification size model for ttcbench (``sysid``)."""

from __future__ import annotations

from .model import SysIdModel

__all__ = ["SysIdModel"]
