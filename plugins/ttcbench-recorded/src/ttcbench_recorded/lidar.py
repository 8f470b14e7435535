"""The lead obstacle in a lidar scan: its nearest surface and its points, hence its image box.

Definitions (velodyne frame: x forward, y left, z up, metres; the rectified camera frame has z
forward):

- **lane band**: the points in the ego-lane box (``forward``, ``|y| <= lateral``, ``height``
  band above the road, below a car's roof). The obstacle's **distance** is the ``percentile``
  of their camera-frame depth: the nearest surface, robust to a few stray returns.
- **obstacle cluster**: the points above the road (``z >= height[0]``, up to ``top``) within
  ``depth_m`` (1 m) behind that surface and ``search_lateral`` of the lane's centre: the
  obstacle's surface that faces the camera, the part whose growth gives the TTC of the
  nearest surface (a car's roof and sides, metres further back, grow more slowly: on the
  shared KITTI drive the box height of the whole car grew 1.53x, of its rear metre 1.58x,
  while the distance shrank 1.89x; the width, 1.76x, is the same for both). The points
  are grouped into
  connected components whose points lie within ``link_m`` of one another (single linkage, a
  k-d tree); the obstacle is the component holding most of the lane-band points at the
  nearest surface. A truck next to the lane or a car further ahead is another component as
  long as a gap of ``link_m`` separates it.
- **true box**: the bounding box of the cluster's points projected into the image, clipped
  to it. The lidar sees the obstacle from ``height[0]`` above the road up, so the box's
  bottom is there, not at the tyres' contact: its width is the cleaner extent.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

__all__ = ["ClusterOptions", "LeadObstacle", "image_box", "lead_obstacle"]

Array = NDArray[np.float64]
Transform = Callable[[Array], Array]


@dataclass(frozen=True)
class ClusterOptions:
    """The lane band and the clustering, in the velodyne frame (m)."""

    forward: tuple[float, float]
    lateral: float
    height: tuple[float, float]
    percentile: float
    min_points: int
    top: float = 2.0
    search_lateral: float = 4.0
    depth_m: float = 1.0
    link_m: float = 0.35


@dataclass(frozen=True)
class LeadObstacle:
    """One scan's lead obstacle: distance (m) and its points in the camera frame."""

    distance_m: float
    points: Array


def _components(points: Array, link_m: float) -> NDArray[np.int64]:
    """Label of each point's connected component (points closer than ``link_m`` linked)."""
    # imported here: SciPy's sparse and spatial modules take a third of a second to import,
    # and every ttcbench process loads this plugin, most never to read a scan
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components
    from scipy.spatial import cKDTree

    pairs = cKDTree(points).query_pairs(link_m, output_type="ndarray")
    n = len(points)
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    return np.asarray(connected_components(graph, directed=False)[1], np.int64)


def lead_obstacle(scan: NDArray[np.float32], to_camera: Transform,
                  opt: ClusterOptions) -> LeadObstacle | None:
    """The lead obstacle of one scan, or None when the lane band has too few points.

    ``to_camera`` maps velodyne points (n, 3) to the rectified camera frame (n, 3).
    """
    xyz = scan[:, :3].astype(float)
    x, y, z = xyz[:, 0], xyz[:, 1], xyz[:, 2]
    in_front = (x >= opt.forward[0]) & (x <= opt.forward[1])
    band = in_front & (np.abs(y) <= opt.lateral) & (z >= opt.height[0]) & (z <= opt.height[1])
    if int(band.sum()) < opt.min_points:
        return None
    cam = to_camera(xyz)
    depth = cam[:, 2]
    distance = float(np.percentile(depth[band], opt.percentile))
    near = (in_front & (np.abs(y) <= opt.search_lateral) & (z >= opt.height[0])
            & (z <= opt.top) & (depth >= distance - opt.link_m)
            & (depth <= distance + opt.depth_m))
    idx = np.flatnonzero(near)
    if idx.size == 0:  # options that leave no point above the road (top below the band)
        return LeadObstacle(distance, np.empty((0, 3)))
    labels = _components(xyz[idx], opt.link_m)
    surface = band[idx] & (depth[idx] <= distance + opt.link_m)
    if not surface.any():
        return LeadObstacle(distance, np.empty((0, 3)))
    votes = np.bincount(labels[surface], minlength=int(labels.max()) + 1)
    mine = idx[labels == int(np.argmax(votes))]
    return LeadObstacle(distance, cam[mine])


def image_box(points: Array, project: Transform, width: int, height: int
              ) -> tuple[float, float, float, float] | None:
    """The (x, y, w, h) box of camera-frame points in the image (clipped), None if empty."""
    ahead = points[points[:, 2] > 0.1]
    if len(ahead) == 0:
        return None
    uv = project(ahead)
    x0, y0 = np.clip(uv.min(axis=0), 0, [width, height])
    x1, y1 = np.clip(uv.max(axis=0), 0, [width, height])
    if x1 - x0 < 1 or y1 - y0 < 1:
        return None
    return float(x0), float(y0), float(x1 - x0), float(y1 - y0)
