"""Entry point of the sources that ship with the core."""

from __future__ import annotations

from ttcbench._api.hookspecs import hookimpl
from ttcbench._api.interfaces import Source
from ttcbench._sources.folder import FolderSource
from ttcbench._sources.synthetic import SyntheticSource
from ttcbench._sources.video import VideoSource


@hookimpl
def ttcbench_sources() -> list[type[Source]]:
    """Register ``synthetic``, ``folder`` and ``video``."""
    return [SyntheticSource, FolderSource, VideoSource]
