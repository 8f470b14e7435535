"""The ``boxes`` segmenter: per-frame boxes of an external detector or tracker, from a file.

Two formats, told apart by the first line (``format: auto``):

- **MOT Challenge** (no header): ``frame, id, x, y, w, h, conf, ...`` with 1-based frames; a
  tracker's output or a detector's (id -1).
- **Plain CSV** (a header naming at least ``frame, x, y, w, h``; optional ``id``, ``conf``):
  0-based frames.

The file is the sequence's ``target.detections``. With ``track_id`` the boxes of that id are
the obstacle; otherwise the shared tracker (see :mod:`ttcbench_segmenters.tracker`) picks,
frame by frame, the box that continues the track, starting from ``target.roi`` (or the
centre of the image). Boxes of frames past the end of the sequence are never asked for.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray
from pydantic import Field

from ttcbench import DataError, Detection, ParamError, Segmenter, Target
from ttcbench.inputs import read_text

from .regions import Dimension
from .tracker import Box, Tracker, TrackingParams
from .windowed import touches_image_border

__all__ = ["BoxesParams", "BoxesSegmenter", "read_boxes"]

_MOT = ("frame", "id", "x", "y", "w", "h", "conf")
_REQUIRED = ("frame", "x", "y", "w", "h")
Rows = dict[int, list[tuple[int, Box, float]]]


class BoxesParams(TrackingParams):
    """Options of the ``boxes`` segmenter."""

    format: Literal["auto", "mot", "csv"] = Field(
        "auto", description="MOT Challenge (no header, 1-based frames) or plain CSV (header)")
    track_id: int | None = Field(None, description="use the boxes of this id only")
    min_conf: float | None = Field(None, description="ignore boxes of lower confidence")
    dimension: Dimension = Field("height", description="measured size: height, width, sqrt_area")


def _number(text: str | None, path: Path, line: int, column: str) -> float:
    if text is None or not text.strip():
        raise ParamError(f"{path}:{line}: column '{column}' is missing (a short row?)")
    try:
        value = float(text)
    except ValueError:
        raise ParamError(f"{path}:{line}: column '{column}' must be a number "
                         f"(got {text.strip()!r})") from None
    if not math.isfinite(value):
        raise ParamError(f"{path}:{line}: column '{column}' must be finite (got {text.strip()})")
    return value


def _row(values: dict[str, str], path: Path, line: int, first: int) -> tuple[int, int, Box, float]:
    num = {c: _number(values[c], path, line, c) for c in _REQUIRED}
    frame = num["frame"]
    if frame != int(frame) or frame < first:
        raise ParamError(f"{path}:{line}: column 'frame' must be a whole number >= {first} "
                         f"(got {values['frame'].strip()})")
    if num["w"] <= 0 or num["h"] <= 0:
        raise ParamError(f"{path}:{line}: columns 'w' and 'h' must be > 0 "
                         f"(got {values['w'].strip()}, {values['h'].strip()})")
    ident = int(_number(values["id"], path, line, "id")) if values.get("id") else -1
    conf = _number(values["conf"], path, line, "conf") if values.get("conf") else math.inf
    return int(frame) - first, ident, Box(num["x"], num["y"], num["w"], num["h"]), conf


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def read_boxes(path: Path, fmt: str = "auto") -> Rows:
    """Boxes by 0-based frame: ``[(id, box, conf), ...]``; errors name the file and line."""
    try:
        text = read_text(path, "detections")
    except DataError as exc:  # not a file, too large, not text: the config's to fix
        raise ParamError(str(exc)) from None
    lines = [ln for ln in text.splitlines() if ln.strip()]
    if not lines:
        raise ParamError(f"{path}: no boxes in the file")
    if fmt == "auto":
        fmt = "mot" if all(_is_number(c) for c in lines[0].split(",")) else "csv"
    out: Rows = {}
    if fmt == "csv":
        reader = csv.DictReader(lines)
        missing = [c for c in _REQUIRED if c not in (reader.fieldnames or [])]
        if missing:
            raise ParamError(f"{path}:1: missing columns {', '.join(missing)} (a plain CSV "
                             f"needs a header with {', '.join(_REQUIRED)})")
        rows = ((i, r) for i, r in enumerate(reader, start=2))
        first = 0
    else:
        def mot() -> Any:
            for i, ln in enumerate(lines, start=1):
                cells = [c.strip() for c in ln.split(",")]
                if len(cells) < 6:
                    raise ParamError(f"{path}:{i}: a MOT line needs at least 6 columns "
                                     f"(frame, id, x, y, w, h), got {len(cells)}")
                yield i, dict(zip(_MOT, cells, strict=False))
        rows, first = mot(), 1
    for line, values in rows:
        k, ident, box, conf = _row(values, path, line, first)
        out.setdefault(k, []).append((ident, box, conf))
    return out


class BoxesSegmenter(Segmenter):
    """Boxes of an external detector or tracker, read from ``target.detections``.

    See the module docstring for the formats. The size is the chosen box's ``height``,
    ``width`` or ``sqrt_area`` in pixels (as precise as the detector's boxes); a box that
    touches the image border is flagged, so models can skip its truncated size.
    """

    name = "boxes"
    Params = BoxesParams
    params: BoxesParams

    def __init__(self, target: Target | None = None, **params: Any) -> None:
        self._boxes: Rows = {}
        super().__init__(target, **params)
        if self.target.detections is None:
            raise ParamError("segmenter 'boxes': the sequence gives no detections file; set "
                             "its target.detections (MOT Challenge or plain CSV)")
        self._boxes = read_boxes(Path(self.target.detections), self.params.format)

    def reset(self) -> None:
        """Forget the track and restart the frame count."""
        roi = self.target.roi
        self.tracker = Tracker(self.params, Box(*(float(v) for v in roi)) if roi else None)
        self._calls = 0

    def _frame_boxes(self, k: int) -> list[Box]:
        p = self.params
        return [b for ident, b, conf in self._boxes.get(k, [])
                if (p.track_id is None or ident == p.track_id)
                and (p.min_conf is None or conf >= p.min_conf)]

    def segment(self, frame: NDArray[np.uint8]) -> Detection | None:
        """The box of this frame that is the obstacle, or None."""
        k = self.frame_index if self.frame_index >= 0 else self._calls
        self._calls += 1
        boxes = self._frame_boxes(k)
        region = self.tracker.search_region(frame.shape)
        i = self.tracker.choose(boxes, [b.area for b in boxes], region) if boxes else None
        if i is None:
            self.tracker.update(None)
            return None
        b = boxes[i]
        self.tracker.update(b)
        dim = self.params.dimension
        size = b.h if dim == "height" else b.w if dim == "width" else math.sqrt(b.area)
        cut = touches_image_border(math.floor(b.x), math.floor(b.y), math.ceil(b.w),
                                   math.ceil(b.h), frame.shape)
        return Detection(bbox=(b.x, b.y, b.w, b.h), area=b.area, size=size, touches_border=cut)
