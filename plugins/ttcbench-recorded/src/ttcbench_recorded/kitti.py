"""The ``kitti`` source: a KITTI raw drive, its lead obstacle's ground truth from the lidar."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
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
from .truthparams import TruthParams, resolve, truth_of

__all__ = ["KittiParams", "KittiSource", "LeadDistance"]

Array = NDArray[np.float64]
#: the ROI takes the lane points up to this height (velodyne z, m): a truck's rear, not trees
_ROI_TOP_M = 2.0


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

    @model_validator(mode="after")
    def _ordered(self) -> KittiParams:
        for key in ("forward_m", "height_m"):
            lo, hi = getattr(self, key)
            if not lo < hi:
                raise ValueError(f"'{key}' must be [low, high] with low < high (got {[lo, hi]})")
        return self


@dataclass
class LeadDistance:
    """Per recorded scan: the lead obstacle's distance (nan: none) and why some are missing."""

    distance_m: Array
    bad_scans: list[int]
    sparse: list[int]
    missing: list[int]


def _bad_scans(counts: Array, fraction: float, half: int = 5) -> list[int]:
    """Scans with fewer points than ``fraction`` x the median of their neighbours."""
    bad = []
    for i, n in enumerate(counts):
        around = np.r_[counts[max(i - half, 0):i], counts[i + 1:i + 1 + half]]
        around = around[around > 0]
        if n == 0 or (around.size and n < fraction * np.median(around)):
            bad.append(i)
    return bad


class KittiSource(Source):
    """A KITTI raw drive (``..._sync`` folder), ground truth of the lead obstacle from the lidar.

    Camera: focal length from ``P_rect_0X``, nominal rate from the image timestamps (gaps are
    missing frames, see :mod:`ttcbench.timing`). Ground truth: in every scan, the points inside
    the ego-lane box (velodyne coordinates) are moved into the rectified camera frame; the
    ``percentile`` of their forward coordinate is the distance from the camera to the lead
    obstacle's nearest surface. A scan with far fewer points than its neighbours (truncated)
    or with fewer than ``min_points`` in the box gives no distance (never a jump). Closing
    speed, TTC and contact follow :mod:`ttcbench.truth`. The target's ROI is the first
    measured obstacle's box: its lane points from the box's bottom up to 2 m above the sensor
    and within 1 m behind its nearest surface, projected into the image.
    """

    name = "kitti"
    Params = KittiParams
    params: KittiParams
    path_param = "drive"

    def __init__(self, base_dir: Any = ".", **params: Any) -> None:
        super().__init__(base_dir, **params)
        p = self.params
        self.drive = resolve(self.base_dir, p.drive)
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
        self.lead = self._lead_distance()
        self._target = Target(roi=self._first_box(w, h))

    def _box_points(self, scan: NDArray[np.float32], top_m: float | None = None) -> Array:
        """Lane-box points in the camera frame (up to ``top_m`` instead of the box's top)."""
        p = self.params
        x, y, z = scan[:, 0], scan[:, 1], scan[:, 2]
        top = p.height_m[1] if top_m is None else top_m
        inside = ((x >= p.forward_m[0]) & (x <= p.forward_m[1]) & (np.abs(y) <= p.lateral_m)
                  & (z >= p.height_m[0]) & (z <= top))
        return self.calib.to_camera(scan[inside, :3].astype(float))

    def _scan_path(self, image: Path) -> Path:
        return self.drive / "velodyne_points" / "data" / f"{image.stem}.bin"

    def _lead_distance(self) -> LeadDistance:
        n = len(self.images)
        scans = [read_scan(self._scan_path(f)) for f in self.images]
        counts = np.array([0 if s is None else len(s) for s in scans], float)
        missing = [i for i, s in enumerate(scans) if s is None]
        bad = [i for i in _bad_scans(counts, self.params.scan_fraction) if i not in missing]
        dist, sparse = np.full(n, np.nan), []
        for i, scan in enumerate(scans):
            if scan is None or i in bad:
                continue
            cam = self._box_points(scan)
            if len(cam) < self.params.min_points:
                sparse.append(i)
                continue
            dist[i] = float(np.percentile(cam[:, 2], self.params.percentile))
        return LeadDistance(dist, bad, sparse, missing)

    def _first_box(self, w: int, h: int) -> tuple[int, int, int, int] | None:
        ok = np.flatnonzero(np.isfinite(self.lead.distance_m))
        if ok.size == 0 or w == 0:
            return None
        i = int(ok[0])
        scan = read_scan(self._scan_path(self.images[i]))
        assert scan is not None
        cam = self._box_points(scan, top_m=_ROI_TOP_M)  # the whole obstacle, not the band
        cam = cam[(cam[:, 2] > 0.5) & (cam[:, 2] <= self.lead.distance_m[i] + 1.0)]
        uv = self.calib.project(cam)
        x0, y0 = np.clip(uv.min(axis=0), 0, [w - 1, h - 1])
        x1, y1 = np.clip(uv.max(axis=0), 0, [w - 1, h - 1])
        if x1 - x0 < 2 or y1 - y0 < 2:
            return None
        return int(x0), int(y0), int(x1 - x0) + 1, int(y1 - y0) + 1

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
        d = np.full(len(self.grid), np.nan)
        for k, slot in enumerate(self.grid.slots):
            if slot is not None:
                d[k] = self.lead.distance_m[slot]
        return truth_of(d, self.grid.fps, self.params)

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
        if lead.sparse:
            out.append(f"{len(lead.sparse)} of {n} scans with fewer than "
                       f"{self.params.min_points} points in the lane box: no ground truth")
        return out

    def fingerprint(self) -> dict[str, Any]:
        """Parameters plus the name, size and mtime of every image and scan."""
        files = [*self.images, *(self._scan_path(f) for f in self.images)]
        return {**super().fingerprint(), "files": self.file_facts(files)}
