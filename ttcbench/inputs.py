"""Reading the small text files a sequence names (detections, camera files, ground truth).

:func:`read_text` refuses what is not a regular file (``/dev/zero`` as a detections file
read until memory ran out; a FIFO blocks for ever) and a file over its size bound, with one
line naming the file. Plugins read their own input files with it; the errors are
:class:`~ttcbench.DataError` (exit 2, before any work).
"""

from __future__ import annotations

import os
import stat
from pathlib import Path

from ttcbench.errors import DataError

__all__ = ["MAX_TEXT_BYTES", "read_text"]

#: the largest text input by default: 64 MB (a million boxes of a long drive fit in it)
MAX_TEXT_BYTES = 64 * 1024 * 1024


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
