"""Recorded real-world sources for ttcbench: ``kitti`` (raw drives) and ``rosbag`` (ROS 1/2)."""

from __future__ import annotations

from .kitti import KittiSource
from .rosbag import RosbagSource

__all__ = ["KittiSource", "RosbagSource"]
