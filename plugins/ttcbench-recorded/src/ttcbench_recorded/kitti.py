"""The ``kitti`` source: a KITTI raw drive, its lead obstacle's ground truth from the lidar."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray
from pydantic import Field, model_validator

from ttcbench import Camera, GroundTruth, Source, Target
from ttcbench.errors import DataError
from ttcbench.timing import FrameGrid, frame_grid

from .images import read_image
from .kitti_files import read_calibration, read_scan, read_timestamps
from .lidar import ClusterOptions, image_box, lead_obstacle
from .truthparams import TruthParams, truth_of

__all__ = ["KittiParams", "KittiSource", "LeadDistance"]

Array = NDArray[np.float64]


class KittiParams(TruthParams):
    """Where the drive is, which camera, and the ego-lane box the lead obstacle is sought in."""

    drive: str = Field(description="the drive's ..._sync folder (calibration in it or its parent)")
    camera: int = Field(2, ge=0, le=3, description="camera: 0/1 grey, 2/3 colour (left/right)")
    fps: float | None = Field(None, gt=0, description="nominal rate; default: the timestamps' "
                              "median rate")
    forward_m: tuple[float, float] = Field((2.0, 20.0), description="lane box, velodyne x, m")
    lateral_m: float = Field(2.0, gt=0, description="lane box half-width, velodyne y, m")
    height_m: tuple[float, float] = Field((-1.5, -0.9), description="lane box, velodyne z, m "
                                          "(the sensor is 1.73 m above the road)")
    percentile: float = Field(5.0, ge=0, le=50, description="the nearest surface: this "
                              "percentile of the box points' forward distance")
    min_points: int = Field(20, ge=1, description="fewer points in the box: no ground truth")
    scan_fraction: float = Field(0.8, gt=0, le=1, description="a scan with fewer points than "
                                 "this fraction of its neighbours' median is bad")
    top_m: float = Field(2.0, description="the obstacle's points up to this height, velodyne z, "
                         "m (a truck's rear, not trees)")
    depth_m: float = Field(1.0, gt=0, description="the obstacle's points within this depth "
                           "behind its nearest surface, m: the surface facing the camera, whose "
                           "apparent size grows as its distance shrinks")
    link_m: float = Field(0.35, gt=0, description="points closer than this belong to one "
                          "obstacle, m (below the gap between two cars)")
    outlier_m: float = Field(1.0, gt=0, description="a distance this far plus 10 % off the "
                             "line through its neighbours' is a bad scan, m")

    @model_validator(mode="after")
    def _ordered(self) -> KittiParams:
        for key in ("forward_m", "height_m"):
            lo, hi = getattr(self, key)
            if not lo < hi:
                raise ValueError(f"'{key}' must be [low, high] with low < high (got {[lo, hi]})")
        if not self.top_m > self.height_m[0]:
            raise ValueError(f"'top_m' must be above height_m's low end (got {self.top_m})")
        return self

    def cluster(self) -> ClusterOptions:
        """The lane band and clustering options of :func:`lead_obstacle`."""
        return ClusterOptions(self.forward_m, self.lateral_m, self.height_m, self.percentile,
                              self.min_points, top=self.top_m, depth_m=self.depth_m,
                              link_m=self.link_m)


@dataclass
class LeadDistance:
    """Per recorded scan: the lead obstacle's distance and image box (nan: none), and why."""

    distance_m: Array
    box: Array
    bad_scans: list[int]
    sparse: list[int]
    missing: list[int]
    outliers: list[int] = field(default_factory=list)


def _bad_scans(counts: Array, fraction: float, half: int = 5) -> list[int]:
    """Scans with fewer points than ``fraction`` x the median of their neighbours."""
    bad = []
    for i, n in enumerate(counts):
        around = np.r_[counts[max(i - half, 0):i], counts[i + 1:i + 1 + half]]
        around = around[around > 0]
        if n == 0 or (around.size and n < fraction * np.median(around)):
            bad.append(i)
    return bad


def _outliers(d: Array, tolerance_m: float, half: int = 3) -> list[int]:
    """Distances far off the line through their neighbours' (``half`` on each side).

    A frame is an outlier where the neighbours agree with their own least-squares line (each
    within a quarter of the tolerance) and the frame is off it by more than ``tolerance_m``
    plus 10 % of the distance: a corrupt scan, not a new obstacle cutting in (that changes
    the neighbours too).
    """
    out = []
    k = np.arange(d.size)
    for i in np.flatnonzero(np.isfinite(d)):
        near = k[max(i - half, 0): i + half + 1]
        near = near[(near != i) & np.isfinite(d[near])]
        if near.size < 4:
            continue
        coef = np.polyfit(near - i, d[near], 1)
        spread = np.abs(np.polyval(coef, near - i) - d[near]).max()
        tol = tolerance_m + 0.1 * abs(coef[1])
        if spread <= tol / 4 and abs(d[i] - coef[1]) > tol:
            out.append(int(i))
    return out


class KittiSource(Source):
    """A KITTI raw drive (``..._sync`` folder), ground truth of the lead obstacle from the lidar.

    Camera: focal length from ``P_rect_0X``, nominal rate from the image timestamps (gaps are
    missing frames, see :mod:`ttcbench.timing`). Ground truth (:mod:`ttcbench_recorded.lidar`):
    in every scan, the ``percentile`` of the ego-lane box points' depth in the rectified
    camera frame is the distance from the camera to the lead obstacle's nearest surface; the
    obstacle is the lidar cluster at that surface, and its projection is the true image box
    per frame (the runner scores each segmenter's size against the box's width or height and
    its box by IoU). A scan with far fewer points than its neighbours (truncated), with fewer
    than ``min_points`` in the box, or whose distance lies far off the line through its
    neighbours' (a corrupt scan) gives no truth (never a jump). Closing speed, TTC and
    contact follow :mod:`ttcbench.truth`. The target's ROI is the first true box.
    """

    name = "kitti"
    Params = KittiParams
    params: KittiParams
    path_param = "drive"

    def __init__(self, base_dir: Any = ".", **params: Any) -> None:
        super().__init__(base_dir, **params)
        p = self.params
        self.drive = self.resolve(p.drive)
        if not self.drive.is_dir():
            raise DataError(f"kitti source: '{self.drive}' is not a directory (a registered "
                            "drive? 'ttcbench data list', then 'ttcbench data fetch NAME')")
        image_dir = self.drive / f"image_0{p.camera}"
        self.images = sorted((image_dir / "data").glob("*.png"))
        if not self.images:
            raise DataError(f"kitti source: no images in '{image_dir / 'data'}'")
        self.calib = read_calibration(self.drive, p.camera)
        times = read_timestamps(image_dir / "timestamps.txt")
        if len(times) != len(self.images):
            raise DataError(f"kitti source: '{image_dir}' has {len(self.images)} images but "
                            f"{len(times)} timestamps")
        self.grid: FrameGrid = frame_grid(times, p.fps)
        first = read_image(self.images[0])
        h, w = first.shape[:2] if first is not None else (0, 0)
        self._camera = Camera(focal_px=self.calib.focal_px, fps=self.grid.fps, width=w,
                              height=h)
        self.lead = self._lead_distance(w, h)
        self._target = Target(roi=self._first_box())

    def _scan_path(self, image: Path) -> Path:
        return self.drive / "velodyne_points" / "data" / f"{image.stem}.bin"

    def _lead_distance(self, width: int, height: int) -> LeadDistance:
        n = len(self.images)
        scans = [read_scan(self._scan_path(f)) for f in self.images]
        counts = np.array([0 if s is None else len(s) for s in scans], float)
        missing = [i for i, s in enumerate(scans) if s is None]
        bad = [i for i in _bad_scans(counts, self.params.scan_fraction) if i not in missing]
        dist, box, sparse = np.full(n, np.nan), np.full((n, 4), np.nan), []
        options = self.params.cluster()
        for i, scan in enumerate(scans):
            if scan is None or i in bad:
                continue
            lead = lead_obstacle(scan, self.calib.to_camera, options)
            if lead is None:
                sparse.append(i)
                continue
            dist[i] = lead.distance_m
            found = image_box(lead.points, self.calib.project, width, height)
            if found is not None:
                box[i] = found
        outliers = _outliers(dist, self.params.outlier_m)
        dist[outliers] = np.nan
        box[outliers] = np.nan
        return LeadDistance(dist, box, bad, sparse, missing, outliers)

    def _first_box(self) -> tuple[int, int, int, int] | None:
        ok = np.flatnonzero(np.isfinite(self.lead.box[:, 0]))
        if ok.size == 0:
            return None
        x, y, w, h = self.lead.box[int(ok[0])]
        if w < 2 or h < 2:
            return None
        return int(x), int(y), round(w), round(h)

    @property
    def camera(self) -> Camera:
        """Focal length from ``P_rect_0X``, rate from the timestamps."""
        return self._camera

    @property
    def target(self) -> Target:
        """The lead obstacle's box in its first measured frame, as the ROI."""
        return self._target

    def __len__(self) -> int:
        return len(self.grid)

    def frames(self) -> Iterator[NDArray[np.uint8] | None]:
        """The images on the nominal grid; None in gaps and for unreadable files."""
        for slot in self.grid.slots:
            yield None if slot is None else read_image(self.images[slot])

    def ground_truth(self) -> GroundTruth:
        """Distance per frame from the lidar, speed and TTC derived (see the class doc)."""
        d, box = np.full(len(self.grid), np.nan), np.full((len(self.grid), 4), np.nan)
        for k, slot in enumerate(self.grid.slots):
            if slot is not None:
                d[k], box[k] = self.lead.distance_m[slot], self.lead.box[slot]
        gt = truth_of(d, self.grid.fps, self.params)
        return replace(gt, box=box)

    def missing_frames(self) -> int:
        """The gaps of the frame grid (see :meth:`notes`)."""
        return self.grid.gaps

    def notes(self) -> list[str]:
        """Gaps and dropped images, and the scans that gave no ground truth."""
        out = self.grid.notes()
        lead, n = self.lead, len(self.images)
        if lead.missing:
            out.append(f"{len(lead.missing)} of {n} velodyne scans missing: no ground truth "
                       f"there (first: {self.images[lead.missing[0]].stem})")
        if lead.bad_scans:
            out.append(f"{len(lead.bad_scans)} of {n} velodyne scans truncated (fewer than "
                       f"{self.params.scan_fraction:.0%} of their neighbours' points): no "
                       f"ground truth there (first: {self.images[lead.bad_scans[0]].stem})")
        if lead.outliers:
            out.append(f"{len(lead.outliers)} of {n} velodyne scans with a distance far off "
                       f"their neighbours' (corrupt): no ground truth there (first: "
                       f"{self.images[lead.outliers[0]].stem})")
        if lead.sparse:
            out.append(f"{len(lead.sparse)} of {n} scans with fewer than "
                       f"{self.params.min_points} points in the lane box: no ground truth")
        return out

    def fingerprint(self) -> dict[str, Any]:
        """Parameters plus the name, size and mtime of every image and scan."""
        files = [*self.images, *(self._scan_path(f) for f in self.images)]
        return {**super().fingerprint(), "files": self.file_facts(files)}
