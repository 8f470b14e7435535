"""The ``folder`` source: a folder of images in natural order."""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import replace
from pathlib import Path
from typing import Annotated, Any

import numpy as np
from numpy.typing import NDArray
from pydantic import AfterValidator, Field

from ttcbench._api.interfaces import Source
from ttcbench._api.params import Params
from ttcbench._api.values import Camera, GroundTruth, Target
from ttcbench._sources.gtcsv import read_ground_truth
from ttcbench._sources.imageio import natural_key, read_bgr8
from ttcbench._yaml import load_yaml
from ttcbench.errors import DataError
from ttcbench.inputs import read_text

__all__ = ["FolderSource"]

_IMAGE_SUFFIXES = {".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".pgm", ".ppm", ".webp"}


class FolderParams(Params):
    """Where the images are and what camera took them."""

    path: str = Field(description="folder of images, relative to the config file")
    pattern: Annotated[str, AfterValidator(_safe_pattern)] = Field(
        "*", description="glob pattern of the image files, inside the folder")
    fps: float | None = Field(None, gt=0, description="frames per second (a label if unknown)")
    focal_px: float | None = Field(None, gt=0, description="focal length in pixels")
    camera_file: str | None = Field(None, description="YAML with fx (or focal_px) and fps")
    ground_truth: str | None = Field(None, description="ground-truth CSV")
    collision_frame: float | None = Field(
        None, ge=0, description="true contact frame (0-based), when the CSV has no such column")


def _safe_pattern(pattern: str) -> str:
    """A glob relative to the folder, never reaching outside it."""
    parts = Path(pattern).parts
    if not pattern or Path(pattern).is_absolute() or ".." in parts:
        raise ValueError("must be a non-empty glob inside the folder, without '..' or a "
                         "leading '/'")
    return pattern


class FolderSource(Source):
    """A folder of images in natural order (T2 before T10), with optional ground-truth CSV."""

    name = "folder"
    Params = FolderParams
    params: FolderParams
    path_param = "path"

    def __init__(self, base_dir: Any = ".", **params: Any) -> None:
        super().__init__(base_dir, **params)
        p = self.params
        folder = self.resolve(p.path)
        if not folder.is_dir():
            raise DataError(f"folder source: '{folder}' is not a directory")
        files = [f for f in folder.glob(p.pattern)
                 if f.is_file() and (p.pattern != "*" or f.suffix.lower() in _IMAGE_SUFFIXES)]
        if not files:
            raise DataError(f"folder source: no images match '{p.pattern}' in '{folder}'")
        self.files = sorted(files, key=lambda f: natural_key(f.name))
        self._camera = self._make_camera(folder)
        self._gt_path = self.resolve(p.ground_truth) if p.ground_truth else None
        self._gt = read_ground_truth(self._gt_path, len(self.files)) if self._gt_path else None
        if p.collision_frame is not None:
            if self._gt is None:
                raise DataError("folder source: 'collision_frame' needs a 'ground_truth' CSV")
            self._gt = replace(self._gt, collision_frame=np.full(len(self.files),
                                                                 p.collision_frame))

    def _make_camera(self, folder: Path) -> Camera:
        p = self.params
        extra: dict[str, Any] = {}
        cam_path: Path | None = None
        if p.camera_file:
            cam_path = self.resolve(p.camera_file)
            # a camera file is a few lines: a megabyte is far beyond any
            text = read_text(cam_path, "folder source: camera file", max_bytes=1 << 20)
            extra = load_yaml(text, f"camera file '{cam_path}'", DataError) or {}
            if not isinstance(extra, dict):
                raise DataError(f"folder source: camera file '{cam_path}' must be a mapping "
                                f"with fx and fps (got {type(extra).__name__})")
        focal = p.focal_px or extra.get("focal_px") or extra.get("fx")
        fps = p.fps or extra.get("fps")
        for key, value in (("focal_px", focal), ("fps", fps)):
            if value is None:
                raise DataError(f"folder source '{folder}': '{key}' is required (set it in the "
                                "source, in the config's camera section or in camera_file)")
            ok = isinstance(value, (int, float)) and not isinstance(value, bool)
            if not (ok and math.isfinite(value) and value > 0):
                raise DataError(f"folder source: camera file '{cam_path}': '{key}' must be a "
                                f"number > 0 (got {value!r})")
        self._target = self._target_from(extra.get("target"), cam_path if p.camera_file
                                         else None)
        first = next((img for img in map(read_bgr8, self.files[:10]) if img is not None), None)
        h, w = first.shape[:2] if first is not None else (0, 0)
        return Camera(focal_px=float(focal), fps=float(fps), width=w, height=h)  # type: ignore[arg-type]

    @staticmethod
    def _target_from(spec: Any, path: Path | None) -> Target:
        """The camera file's ``target: {color, roi}`` (as ``ttcbench synth`` writes it)."""
        if spec is None:
            return Target()
        roi = spec.get("roi") if isinstance(spec, dict) else None
        ok = isinstance(spec, dict) and (roi is None or (
            isinstance(roi, list) and len(roi) == 4 and all(isinstance(v, int) for v in roi)))
        if not ok:
            raise DataError(f"folder source: camera file '{path}': 'target' must be a mapping "
                            "with 'color' and/or 'roi' [x, y, w, h] in pixels")
        return Target(color=spec.get("color"), roi=tuple(roi) if roi else None)

    @property
    def camera(self) -> Camera:
        """Camera from the parameters or the camera file."""
        return self._camera

    @property
    def target(self) -> Target:
        """The target of the camera file (``target:``), if it has one."""
        return self._target

    def __len__(self) -> int:
        return len(self.files)

    def frames(self) -> Iterator[NDArray[np.uint8] | None]:
        """Read each image; an unreadable one yields None."""
        for f in self.files:
            yield read_bgr8(f)

    def ground_truth(self) -> GroundTruth | None:
        """The ground-truth CSV, if given."""
        return self._gt

    def fingerprint(self) -> dict[str, Any]:
        """Parameters plus the name, size and mtime of every file read."""
        files = [*self.files, *([self._gt_path] if self._gt_path else [])]
        return {**super().fingerprint(), "files": self.file_facts(files)}
