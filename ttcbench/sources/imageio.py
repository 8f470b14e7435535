"""Image reading helpers shared by the file-based sources."""

from __future__ import annotations

import re
from pathlib import Path

import cv2
import numpy as np
from numpy.typing import NDArray

__all__ = ["natural_key", "read_bgr8", "to_bgr8"]


def natural_key(name: str) -> list[int | str]:
    """Sort key that puts ``T2`` before ``T10``."""
    return [int(part) if part.isdigit() else part.lower() for part in re.split(r"(\d+)", name)]


def to_bgr8(img: NDArray[np.generic]) -> NDArray[np.uint8]:
    """Convert grey, 16-bit, float or BGRA images to BGR uint8."""
    if img.dtype == np.uint16:
        img = (img >> 8).astype(np.uint8)
    elif img.dtype != np.uint8:
        img = np.clip(np.asarray(img, np.float64) * (255.0 if img.max() <= 1.0 else 1.0),
                      0, 255).astype(np.uint8)
    if img.ndim == 2:
        return cv2.cvtColor(img, cv2.COLOR_GRAY2BGR)  # type: ignore[return-value]
    if img.shape[2] == 4:
        return cv2.cvtColor(img, cv2.COLOR_BGRA2BGR)  # type: ignore[return-value]
    return img  # type: ignore[return-value]


def read_bgr8(path: Path) -> NDArray[np.uint8] | None:
    """Read an image as BGR uint8; None if it is unreadable or truncated."""
    data = np.fromfile(str(path), dtype=np.uint8) if path.is_file() else None
    if data is None or data.size == 0:
        return None
    img = cv2.imdecode(data, cv2.IMREAD_UNCHANGED)
    if img is None or img.size == 0:
        return None
    return to_bgr8(img)
