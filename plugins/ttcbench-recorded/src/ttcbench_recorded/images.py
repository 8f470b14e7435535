"""Images to BGR uint8: files, ``sensor_msgs/Image`` and ``sensor_msgs/CompressedImage``.

Encodings of raw images (the names of ``sensor_msgs/image_encodings``): ``rgb8``, ``bgr8``,
``rgba8``, ``bgra8``, ``mono8``, ``mono16`` (scaled to 8 bits over the full 16-bit range, the
same for every frame so that brightness stays comparable), ``8UC1``, ``8UC3``, ``16UC1`` and the
Bayer mosaics ``bayer_rggb8``, ``bayer_bggr8``, ``bayer_gbrg8``, ``bayer_grbg8`` (demosaiced
by OpenCV; its pattern names are those of the second row, hence the mapping below).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import cv2
import numpy as np
from numpy.typing import NDArray

from ttcbench.errors import DataError
from ttcbench.inputs import MAX_IMAGE_PIXELS, decode_image

__all__ = ["ENCODINGS", "decode_compressed", "decode_raw", "read_image", "to_bgr8"]

Image = NDArray[np.uint8]

_BAYER = {"bayer_rggb8": cv2.COLOR_BayerBG2BGR, "bayer_bggr8": cv2.COLOR_BayerRG2BGR,
          "bayer_gbrg8": cv2.COLOR_BayerGR2BGR, "bayer_grbg8": cv2.COLOR_BayerGB2BGR}
#: encoding -> (channels, numpy dtype)
_LAYOUT: dict[str, tuple[int, str]] = {
    "rgb8": (3, "u1"), "bgr8": (3, "u1"), "rgba8": (4, "u1"), "bgra8": (4, "u1"),
    "mono8": (1, "u1"), "8UC1": (1, "u1"), "8UC3": (3, "u1"), "mono16": (1, "u2"),
    "16UC1": (1, "u2"), **{k: (1, "u1") for k in _BAYER}}
ENCODINGS = tuple(_LAYOUT)


def to_bgr8(img: NDArray[Any]) -> Image:
    """Grey, BGR or BGRA of 8 or 16 bits to BGR uint8."""
    if img.dtype == np.uint16:
        img8: Image = (img // 257).astype(np.uint8)
    else:
        img8 = img if img.dtype == np.uint8 else np.clip(img, 0, 255).astype(np.uint8)
    if img8.ndim == 2:
        return np.asarray(cv2.cvtColor(img8, cv2.COLOR_GRAY2BGR), dtype=np.uint8)
    if img8.shape[2] == 4:
        return np.asarray(cv2.cvtColor(img8, cv2.COLOR_BGRA2BGR), dtype=np.uint8)
    return np.ascontiguousarray(img8)


def read_image(path: Path) -> Image | None:
    """An image file as BGR uint8, or None when it cannot be read.

    Raises
    ------
    DataError
        An image whose header gives more pixels than ttcbench's bound (refused undecoded).
    """
    try:
        data = np.fromfile(str(path), dtype=np.uint8)
    except OSError:
        return None
    img = decode_image(data, f"image '{path}'")
    return None if img is None else to_bgr8(img)


def decode_raw(encoding: str, height: int, width: int, step: int, data: NDArray[np.uint8],
               bigendian: bool = False) -> Image:
    """A ``sensor_msgs/Image`` payload as BGR uint8.

    Raises
    ------
    DataError
        An encoding not listed in :data:`ENCODINGS`, or a payload too short for its size.
    """
    if encoding not in _LAYOUT:
        raise DataError(f"image encoding '{encoding}' is not supported "
                        f"(supported: {', '.join(ENCODINGS)})")
    if width * height > MAX_IMAGE_PIXELS:
        raise DataError(f"image message of {width}x{height} pixels: more than "
                        f"{MAX_IMAGE_PIXELS}")
    channels, kind = _LAYOUT[encoding]
    dtype = np.dtype(kind).newbyteorder(">" if bigendian else "<")
    row = width * channels * dtype.itemsize
    buf = np.asarray(data, dtype=np.uint8)
    if step < row or buf.size < step * (height - 1) + row:
        raise DataError(f"image of {width}x{height} '{encoding}' needs {step * height} bytes "
                        f"(step {step}); the message has {buf.size}")
    rows = np.lib.stride_tricks.as_strided(buf, (height, row), (step, 1))
    img = np.ascontiguousarray(rows).view(dtype).reshape(height, width, channels)
    img = img.astype(dtype.newbyteorder("="), copy=False)
    if encoding in _BAYER:
        return np.asarray(cv2.cvtColor(img[:, :, 0], _BAYER[encoding]), dtype=np.uint8)
    if encoding.startswith("rgb"):
        img = img[:, :, [2, 1, 0, 3][:channels]]
    return to_bgr8(img[:, :, 0] if channels == 1 else img)


def decode_compressed(data: NDArray[np.uint8]) -> Image | None:
    """A ``sensor_msgs/CompressedImage`` payload (JPEG, PNG) as BGR uint8, None if corrupt."""
    img = decode_image(data, "a compressed image message")
    return None if img is None else to_bgr8(img)
