"""Reading the files a sequence names (text and images), within bounds.

:func:`read_text` refuses what is not a regular file (``/dev/zero`` as a detections file
read until memory ran out; a FIFO blocks for ever) and a file over its size bound, with one
line naming the file. :func:`check_image_size` reads an encoded image's width and height from
its header (PNG, JPEG, BMP) and refuses one of more than :data:`MAX_IMAGE_PIXELS` before it
is decoded (a 20000x20000 PNG header decoded to 1.2 GB). Plugins read their own input files
with them; the errors are :class:`~ttcbench.DataError`.
"""

from __future__ import annotations

import contextlib
import os
import stat
import struct
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from ttcbench.errors import DataError

__all__ = ["MAX_IMAGE_PIXELS", "MAX_TEXT_BYTES", "check_image_size", "decode_image",
           "image_size", "native_stderr_off", "read_text"]

#: the largest text input by default: 64 MB (a million boxes of a long drive fit in it)
MAX_TEXT_BYTES = 64 * 1024 * 1024
#: the largest image by default: 100 megapixels (above any camera a robot carries; a frame
#: of it is 300 MB as BGR)
MAX_IMAGE_PIXELS = 100_000_000


def read_text(path: Path, what: str, *, max_bytes: int = MAX_TEXT_BYTES) -> str:
    """The text of ``path`` (UTF-8, a BOM allowed); :class:`DataError` naming ``what``."""
    try:
        st = os.stat(path)
    except OSError as exc:
        raise DataError(f"cannot read {what} '{path}': {exc.strerror or exc}") from None
    if not stat.S_ISREG(st.st_mode):
        raise DataError(f"{what} '{path}' is not a regular file (a device, a pipe or a "
                        "folder)")
    if st.st_size > max_bytes:
        raise DataError(f"{what} '{path}' is {st.st_size} bytes; at most {max_bytes}")
    try:
        with open(path, "rb") as fh:
            data = fh.read(max_bytes + 1)
    except OSError as exc:
        raise DataError(f"cannot read {what} '{path}': {exc.strerror or exc}") from None
    if len(data) > max_bytes:  # it grew while it was read
        raise DataError(f"{what} '{path}' is over {max_bytes} bytes")
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise DataError(f"{what} '{path}' is not UTF-8 text ({exc.reason} at byte "
                        f"{exc.start})") from None


def image_size(data: bytes) -> tuple[int, int] | None:
    """(width, height) from the header of an encoded PNG, JPEG or BMP; None otherwise.

    Only the header is read (the first kilobytes); a damaged header gives None.
    """
    try:
        if data[:8] == b"\x89PNG\r\n\x1a\n" and data[12:16] == b"IHDR":
            w, h = struct.unpack(">II", data[16:24])
            return int(w), int(h)
        if data[:2] == b"BM" and len(data) >= 26:
            w, h = struct.unpack("<ii", data[18:26])
            return abs(int(w)), abs(int(h))
        if data[:2] == b"\xff\xd8":
            return _jpeg_size(data)
    except struct.error:
        return None
    return None


def _jpeg_size(data: bytes) -> tuple[int, int] | None:
    """The size in a JPEG's first start-of-frame marker (SOF0-SOF15 but DHT, JPG, DAC)."""
    i = 2
    while i + 9 < len(data):
        if data[i] != 0xFF:
            return None
        marker = data[i + 1]
        if marker == 0xFF:  # fill bytes
            i += 1
            continue
        if marker in (0xD8, 0x01) or 0xD0 <= marker <= 0xD7:  # no length
            i += 2
            continue
        (length,) = struct.unpack(">H", data[i + 2:i + 4])
        if 0xC0 <= marker <= 0xCF and marker not in (0xC4, 0xC8, 0xCC):
            h, w = struct.unpack(">HH", data[i + 5:i + 9])
            return int(w), int(h)
        i += 2 + length
    return None


def check_image_size(data: bytes, what: str, *, max_pixels: int = MAX_IMAGE_PIXELS) -> None:
    """Refuse an encoded image whose header gives more than ``max_pixels`` pixels.

    Raises
    ------
    DataError
        Naming ``what``, its size and the bound.
    """
    size = image_size(data[:1 << 16])
    if size is not None and size[0] * size[1] > max_pixels:
        raise DataError(f"{what} is {size[0]}x{size[1]} pixels: more than {max_pixels} "
                        "(a damaged or hostile header; no camera frame is that large)")


def decode_image(data: Any, what: str, *, max_pixels: int = MAX_IMAGE_PIXELS) -> Any:
    """An encoded image (bytes or a uint8 array) decoded by OpenCV as it is stored, or None.

    Refused first when its header is too large (:func:`check_image_size`). What the image
    libraries print about a damaged file (``libpng error: bad adaptive filter value``, on the
    process's own stderr, with no newline) is kept off the terminal: the caller reports the
    unreadable frame itself.
    """
    import cv2
    import numpy as np

    buf = np.frombuffer(data, np.uint8) if isinstance(data, (bytes, bytearray)) else \
        np.asarray(data, np.uint8)
    if buf.size == 0:
        return None
    check_image_size(buf[:1 << 16].tobytes(), what, max_pixels=max_pixels)
    with native_stderr_off():
        img = cv2.imdecode(buf, cv2.IMREAD_UNCHANGED)
    return None if img is None or img.size == 0 else img


@contextlib.contextmanager
def native_stderr_off() -> Iterator[None]:
    """File descriptor 2 pointed at /dev/null for the block (C libraries write there)."""
    try:
        saved = os.dup(2)
    except OSError:  # no stderr at all: nothing to keep quiet
        yield
        return
    try:
        with open(os.devnull, "wb") as null:
            os.dup2(null.fileno(), 2)
        yield
    finally:
        os.dup2(saved, 2)
        os.close(saved)
