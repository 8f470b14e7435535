"""The measured-box thumbnails of a sequence: kept frames side by side, each with its box."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from ttcbench._cell import BBOX_H, BBOX_W, BBOX_X, BBOX_Y, SIZE_MEAS, Cell
from ttcbench._files import atomic_write

__all__ = ["boxes_figure"]


def boxes_figure(cell: Cell, frames: Mapping[int, tuple[Any, float]], path: Path) -> None:
    """The kept frames side by side, each with the measured box and size drawn on it."""
    import cv2

    tiles = []
    for k, (img, scale) in sorted(frames.items()):
        tile = np.ascontiguousarray(img.copy())
        x, y, w, h = (float(cell[c][k]) * scale for c in (BBOX_X, BBOX_Y, BBOX_W, BBOX_H))
        size = float(cell[SIZE_MEAS][k])
        if np.isfinite([x, y, w, h]).all():
            cv2.rectangle(tile, (round(x), round(y)), (round(x + w), round(y + h)),
                          (0, 255, 0), 2)
        label = f"frame {k}: " + (f"S' {size:.1f} px" if np.isfinite(size) else "not found")
        # on a band of its own above the tile, sized to the tile: readable on any image
        scale = max(0.45, min(0.8, tile.shape[1] / 420))
        band = np.full((int(30 * scale) + 6, tile.shape[1], 3), 32, np.uint8)
        cv2.putText(band, label, (4, int(22 * scale) + 2), cv2.FONT_HERSHEY_SIMPLEX, scale,
                    (255, 255, 255), 1, cv2.LINE_AA)
        tiles.append(np.vstack([band, tile]))
    height = max(t.shape[0] for t in tiles)
    tiles = [np.pad(t, ((0, height - t.shape[0]), (0, 2), (0, 0))) for t in tiles]
    ok, jpg = cv2.imencode(".jpg", np.hstack(tiles), [cv2.IMWRITE_JPEG_QUALITY, 85])
    if ok:
        atomic_write(path, lambda fh: fh.write(jpg.tobytes()))
