"""Sequence sources that ship with the core: ``synthetic``, ``folder`` and ``video``."""

from __future__ import annotations

from ttcbench._sources.folder import FolderSource
from ttcbench._sources.synthetic import SyntheticSource
from ttcbench._sources.video import VideoSource

__all__ = ["FolderSource", "SyntheticSource", "VideoSource"]
