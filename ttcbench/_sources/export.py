"""Writing any source in the folder format: ``frame_NNN.png``, ``gt.csv``, ``camera.yaml``.

A ``folder`` source with ``camera_file: camera.yaml`` and ``ground_truth: gt.csv`` reads the
sequence back: the same frames, camera, target and ground truth. A frame the source does not
have (a gap in a recording) is an empty ``frame_NNN.png``, which reads back as a missing frame.
The folder appears complete or not at all: it is written beside ``out`` and renamed.
"""

from __future__ import annotations

import contextlib
import shutil
import tempfile
from pathlib import Path
from typing import Any

import cv2
import yaml

from ttcbench._api.interfaces import Source
from ttcbench._files import atomic_write_text
from ttcbench._sources.gtcsv import write_ground_truth
from ttcbench.errors import DataError

__all__ = ["write_folder"]


def _camera_yaml(source: Source, extra: dict[str, Any]) -> str:
    cam, target = source.camera, source.target
    doc: dict[str, Any] = {"fx": cam.focal_px, "fps": cam.fps, "width": cam.width,
                           "height": cam.height}
    tgt = {k: v for k, v in (("color", target.color),
                             ("roi", list(target.roi) if target.roi else None)) if v is not None}
    if tgt:
        doc["target"] = tgt
    return yaml.safe_dump({**doc, **extra}, sort_keys=False)


def write_folder(source: Source, out: Path, extra: dict[str, Any] | None = None) -> Path:
    """Write ``source`` into the new folder ``out`` (which must not exist or be empty)."""
    if out.exists() and (not out.is_dir() or any(out.iterdir())):
        raise DataError(f"'{out}' exists and is not an empty folder; choose another --out")
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.", suffix=".partial", dir=out.parent))
    try:
        n = len(source)
        width = max(3, len(str(n - 1)))
        files = [f"frame_{k:0{width}d}.png" for k in range(n)]
        count = 0
        for name, frame in zip(files, source.frames(), strict=False):
            count += 1
            if frame is None:
                (tmp / name).touch()
            elif not cv2.imwrite(str(tmp / name), frame):
                raise DataError(f"cannot write {out / name}")
        if count != n:
            raise DataError(f"source '{source.name}' yielded {count} frames, expected {n}")
        gt = source.ground_truth()
        if gt is not None:
            write_ground_truth(tmp / "gt.csv", gt, files)
        atomic_write_text(tmp / "camera.yaml", _camera_yaml(source, extra or {}))
        if out.exists():
            out.rmdir()
        tmp.rename(out)
    except BaseException:
        with contextlib.suppress(OSError):
            shutil.rmtree(tmp)
        raise
    return out
