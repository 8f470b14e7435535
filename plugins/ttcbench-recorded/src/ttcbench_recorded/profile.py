"""A drive's closing-speed profile from its lidar, for a rendered replay of the same motion.

``python -m ttcbench_recorded.profile DRIVE OUT.csv`` writes ``time_s, speed_mps`` (the
``kitti`` source's ground-truth closing speed: the Savitzky-Golay derivative of the lidar
distance, see :mod:`ttcbench.truth`) and prints the first distance, the two things a
synthetic scene's ``motion: {profile: OUT.csv}`` and ``obstacle: {distance_m: ...}`` need to
replay the drive with exact ground truth. Frames without a speed (a bad scan) are left out:
the profile is linear between the others. The output is derived from the drive, so it is
written where the user says (the data cache), never into the repository.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from ttcbench.errors import DataError

from .kitti import KittiSource

__all__ = ["main", "speed_profile"]


def speed_profile(drive: Path) -> tuple[np.ndarray, np.ndarray, float]:
    """(time_s, speed_mps, first distance m) of a KITTI drive's lead obstacle."""
    source = KittiSource(drive=str(drive))
    gt = source.ground_truth()
    fps = source.camera.fps
    d = gt.distance_m
    speed = np.where(np.isfinite(gt.ttc_frames) & (gt.ttc_frames > 0),
                     d / (gt.ttc_frames / fps), np.nan)
    known = np.isfinite(d)
    # the stands and slow creeps have no TTC (below min_speed): their speed is ~0
    speed = np.where(known & ~np.isfinite(speed), 0.0, speed)
    k = np.flatnonzero(known)
    if k.size < 2:
        raise DataError(f"'{drive}': fewer than two frames with a lidar distance")
    return k / fps, speed[k], float(d[k[0]])


def main(argv: list[str] | None = None) -> int:
    """Command line: DRIVE OUT.csv."""
    parser = argparse.ArgumentParser(prog="python -m ttcbench_recorded.profile",
                                     description=__doc__.splitlines()[0])
    parser.add_argument("drive", type=Path, help="the drive's ..._sync folder")
    parser.add_argument("out", type=Path, help="the CSV to write (time_s, speed_mps)")
    args = parser.parse_args(argv)
    try:
        t, v, d0 = speed_profile(args.drive)
        args.out.parent.mkdir(parents=True, exist_ok=True)
        rows = "".join(f"{a:.4f},{b:.5f}\n" for a, b in zip(t, v, strict=True))
        args.out.write_text("time_s,speed_mps\n" + rows)
    except (DataError, OSError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    print(f"wrote {args.out}: {len(t)} speeds over {t[-1]:.1f} s; first distance {d0:.3f} m")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
