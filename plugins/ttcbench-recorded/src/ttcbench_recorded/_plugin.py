"""Entry point: registers ``kitti`` and ``rosbag`` (rosbags is imported only when a bag opens)."""

from __future__ import annotations

from ttcbench import Source, hookimpl

from .kitti import KittiSource
from .rosbag import RosbagSource


@hookimpl
def ttcbench_sources() -> list[type[Source]]:
    """Register ``kitti`` and ``rosbag``."""
    return [KittiSource, RosbagSource]
