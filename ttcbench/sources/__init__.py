"""Sequence sources that ship with the core: ``synthetic``, ``folder`` and ``video``."""

from __future__ import annotations

from .folder import FolderSource
from .synthetic import SyntheticSource
from .video import VideoSource

__all__ = ["FolderSource", "SyntheticSource", "VideoSource"]
