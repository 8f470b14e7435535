"""Entry point of the sources that ship with the core."""

from __future__ import annotations

from ..hookspecs import hookimpl
from ..interfaces import Source
from .folder import FolderSource
from .synthetic import SyntheticSource
from .video import VideoSource


@hookimpl
def ttcbench_sources() -> list[type[Source]]:
    """Register ``synthetic``, ``folder`` and ``video``."""
    return [SyntheticSource, FolderSource, VideoSource]
