"""Image reading helpers shared by the file-based sources."""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import cv2
import numpy as np
from numpy.typing import NDArray

from ttcbench.inputs import decode_image

__all__ = ["natural_key", "read_bgr8", "to_bgr8"]


def natural_key(name: str) -> list[int | str]:
    """Sort key that puts ``T2`` before ``T10``."""
    return [int(part) if part.isdigit() else part.lower() for part in re.split(r"(\d+)", name)]


def to_bgr8(img: NDArray[Any]) -> NDArray[np.uint8]:
    """Convert grey, 16-bit, float or BGRA images to BGR uint8."""
    if img.dtype == np.uint16:
        out = (img >> 8).astype(np.uint8)
    elif img.dtype != np.uint8:
        scale = 255.0 if img.size and float(np.nanmax(img)) <= 1.0 else 1.0
        out = np.clip(np.nan_to_num(np.asarray(img, np.float64)) * scale, 0, 255).astype(np.uint8)
    else:
        out = img
    if out.ndim == 3 and out.shape[2] == 1:
        out = out[:, :, 0]
    if out.ndim == 2:
        return np.asarray(cv2.cvtColor(out, cv2.COLOR_GRAY2BGR), np.uint8)
    if out.shape[2] == 4:
        return np.asarray(cv2.cvtColor(out, cv2.COLOR_BGRA2BGR), np.uint8)
    return np.ascontiguousarray(out[:, :, :3], np.uint8)


def read_bgr8(path: Path) -> NDArray[np.uint8] | None:
    """Read an image as BGR uint8; None if it is unreadable or truncated.

    Raises
    ------
    DataError
        An image whose header gives more pixels than :data:`ttcbench.inputs.MAX_IMAGE_PIXELS`
        (refused before it is decoded).
    """
    data = np.fromfile(str(path), dtype=np.uint8) if path.is_file() else None
    img = None if data is None else decode_image(data, f"image '{path}'")
    return None if img is None else to_bgr8(img)
