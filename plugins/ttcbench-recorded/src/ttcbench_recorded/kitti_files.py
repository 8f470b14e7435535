"""Reading a KITTI raw drive as published: calibration, timestamps, velodyne scans.

Layout (``YYYY_MM_DD/YYYY_MM_DD_drive_NNNN_sync``)::

    YYYY_MM_DD/calib_cam_to_cam.txt      P_rect_0X (3x4), R_rect_00 (3x3), ...
    YYYY_MM_DD/calib_velo_to_cam.txt     R (3x3), T (3) : velodyne -> camera 0
    ..._sync/image_0X/data/NNNNNNNNNN.png, image_0X/timestamps.txt
    ..._sync/velodyne_points/data/NNNNNNNNNN.bin    float32 x, y, z, reflectance
    ..._sync/velodyne_points/timestamps.txt

The calibration files are looked up in the drive folder, then in its parent (the date folder).
"""

from __future__ import annotations

import datetime as _dt
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from ttcbench.errors import DataError

__all__ = ["Calibration", "read_calibration", "read_scan", "read_timestamps"]

Array = NDArray[np.float64]


def _read_keyed(path: Path) -> dict[str, Array]:
    """``key: n1 n2 ...`` lines; lines whose values are not numbers are skipped."""
    out: dict[str, Array] = {}
    try:
        text = path.read_text(errors="replace")
    except OSError as exc:
        raise DataError(f"kitti: cannot read '{path}': {exc.strerror or exc}") from None
    for line in text.splitlines():
        key, sep, rest = line.partition(":")
        if not sep:
            continue
        try:
            out[key.strip()] = np.array([float(v) for v in rest.split()], dtype=float)
        except ValueError:
            continue
    return out


def _find(drive: Path, name: str) -> Path:
    for folder in (drive, drive.parent):
        if (folder / name).is_file():
            return folder / name
    raise DataError(f"kitti: '{name}' not found in '{drive}' or its parent '{drive.parent}' "
                    "(the calibration zip of the drive's date unpacks there)")


def _need(values: dict[str, Array], key: str, size: int, path: Path) -> Array:
    v = values.get(key)
    if v is None or v.size != size:
        got = "absent" if v is None else f"{v.size} numbers"
        raise DataError(f"kitti: '{path}': '{key}' must have {size} numbers ({got})")
    return v


@dataclass(frozen=True)
class Calibration:
    """Camera X's projection and the velodyne-to-camera transform.

    ``P`` (3x4) is ``P_rect_0X``, ``R_rect`` (3x3) is ``R_rect_00``; ``R`` (3x3) and ``T`` (3,)
    map velodyne points into camera 0's (unrectified) frame: x_cam = R x_velo + T.
    """

    P: Array
    R_rect: Array
    R: Array
    T: Array

    @property
    def focal_px(self) -> float:
        """Focal length of the rectified camera, px."""
        return float(self.P[0, 0])

    def to_camera(self, xyz: Array) -> Array:
        """Velodyne points (n, 3) in the rectified camera frame (z forward), m."""
        return (xyz @ self.R.T + self.T) @ self.R_rect.T

    def project(self, cam: Array) -> Array:
        """Rectified-camera points (n, 3) to pixels (n, 2)."""
        h = cam @ self.P[:, :3].T + self.P[:, 3]
        return h[:, :2] / h[:, 2:3]


def read_calibration(drive: Path, camera: int) -> Calibration:
    """The calibration of camera ``camera`` (0-3) for the drive folder ``drive``."""
    c2c, v2c = _find(drive, "calib_cam_to_cam.txt"), _find(drive, "calib_velo_to_cam.txt")
    cam, velo = _read_keyed(c2c), _read_keyed(v2c)
    P = _need(cam, f"P_rect_0{camera}", 12, c2c).reshape(3, 4)
    R_rect = cam.get("R_rect_00", np.eye(3).ravel())
    if R_rect.size != 9:
        raise DataError(f"kitti: '{c2c}': 'R_rect_00' must have 9 numbers")
    R = _need(velo, "R", 9, v2c).reshape(3, 3)
    T = _need(velo, "T", 3, v2c)
    if not P[0, 0] > 0:
        raise DataError(f"kitti: '{c2c}': P_rect_0{camera} has no positive focal length")
    return Calibration(P=P, R_rect=R_rect.reshape(3, 3), R=R, T=T)


def _seconds(stamp: str) -> float:
    """``2011-09-26 13:02:25.964389445`` -> seconds (UTC), nanosecond fraction kept."""
    day, _, clock = stamp.strip().partition(" ")
    whole, _, frac = clock.partition(".")
    t = _dt.datetime.fromisoformat(f"{day}T{whole}").replace(tzinfo=_dt.timezone.utc)
    return t.timestamp() + (float(f"0.{frac}") if frac else 0.0)


def read_timestamps(path: Path) -> Array:
    """Seconds of every line of a KITTI ``timestamps.txt``."""
    try:
        lines = [ln for ln in path.read_text().splitlines() if ln.strip()]
    except OSError as exc:
        raise DataError(f"kitti: cannot read '{path}': {exc.strerror or exc}") from None
    out = np.empty(len(lines))
    for i, line in enumerate(lines):
        try:
            out[i] = _seconds(line)
        except ValueError:
            raise DataError(f"{path}:{i + 1}: not a timestamp 'YYYY-MM-DD HH:MM:SS.fff' "
                            f"(got {line.strip()!r})") from None
    return out


def read_scan(path: Path) -> NDArray[np.float32] | None:
    """A velodyne scan as (n, 4) float32 (x forward, y left, z up, reflectance), or None."""
    try:
        raw = np.fromfile(path, dtype=np.float32)
    except (OSError, ValueError):
        return None
    n = raw.size // 4
    return raw[: n * 4].reshape(n, 4)
