"""Value types exchanged between sources, segmenters, size models and the runner."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = ["MAX_FOCAL_PX", "MAX_FPS", "MAX_SIZE_PX", "MIN_FOCAL_PX", "MIN_FPS", "MIN_SIZE_PX",
           "Camera", "Detection", "Estimate", "GroundTruth", "Measurement", "Target",
           "usable_size"]

#: sizes outside this range are not measurements of anything a camera sees (overflow guard)
MIN_SIZE_PX, MAX_SIZE_PX = 1e-3, 1e6
#: what a real camera can be: from one frame in ~17 min (time-lapse) to a million frames a
#: second; a focal length from 1 px (a 180-degree view) to a million px (a telescope). Beyond
#: them the models' arithmetic under- or overflows (frame times of 1e300 s).
MIN_FPS, MAX_FPS = 1e-3, 1e6
MIN_FOCAL_PX, MAX_FOCAL_PX = 1.0, 1e6

FloatArray = NDArray[np.float64]


@dataclass(frozen=True, slots=True, kw_only=True)
class Camera:
    """Pinhole camera of a sequence.

    Parameters
    ----------
    focal_px : float
        Focal length f in pixels, in [``MIN_FOCAL_PX``, ``MAX_FOCAL_PX``] = [1, 1e6].
    fps : float
        Frame rate in frames per second, in [``MIN_FPS``, ``MAX_FPS``] = [1e-3, 1e6]; the TTC
        unit is the frame, seconds = frames / fps.
    width, height : int
        Image size in pixels (0 when unknown).
    """

    focal_px: float
    fps: float
    width: int = 0
    height: int = 0

    def __post_init__(self) -> None:
        for key, lo, hi in (("focal_px", MIN_FOCAL_PX, MAX_FOCAL_PX), ("fps", MIN_FPS, MAX_FPS)):
            value = getattr(self, key)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise ValueError(f"'{key}' must be > 0 (got {value!r})")
            if not lo <= value <= hi:
                raise ValueError(f"'{key}' must be in [{lo:g}, {hi:g}] (got {value!r})")


@dataclass(frozen=True, slots=True, kw_only=True)
class Target:
    """What the segmenter should look for, as described by the sequence.

    Parameters
    ----------
    color : str or dict or None
        The obstacle's colour as the sequence describes it: a name or a mapping that the
        segmenters interpret (each documents the vocabulary it understands); the core passes
        it through unchanged.
    roi : tuple of int or None
        Search region ``(x, y, w, h)`` in pixels: where the obstacle is at the start.
    detections : str or None
        A file of per-frame boxes from an external detector or tracker for this sequence
        (absolute path; the config's relative paths are resolved against the config file),
        for segmenters that read detections instead of images.
    """

    color: str | dict[str, Any] | None = None
    roi: tuple[int, int, int, int] | None = None
    detections: str | None = None


@dataclass(frozen=True, slots=True, kw_only=True)
class Detection:
    """One frame's obstacle region as found by a segmenter.

    Parameters
    ----------
    bbox : tuple of float
        Bounding box ``(x, y, w, h)`` in pixels, image coordinates.
    area : float
        Region area in pixels.
    size : float
        The measured apparent size S' in pixels (the segmenter's ``dimension``).
    touches_border : bool
        True when the region touches the image border, so its size may be truncated.
    """

    bbox: tuple[float, float, float, float]
    area: float
    size: float
    touches_border: bool = False


@dataclass(frozen=True, slots=True, kw_only=True)
class Measurement:
    """What a size model receives each frame (``None`` stands for "nothing detected").

    Parameters
    ----------
    size : float
        Apparent size S' in pixels, > 0 for a valid measurement (models must tolerate others).
    touches_border : bool
        The region touched the image border: its size is probably truncated.
    """

    size: float
    touches_border: bool = False


@dataclass(frozen=True, slots=True, kw_only=True)
class Estimate:
    """A size model's output for one frame.

    Parameters
    ----------
    size : float
        Filtered apparent size S' in pixels (nan before the first measurement).
    size_rate : float
        dS'/dt in pixels per frame (positive when approaching; nan when unknown).
    ttc_frames : float
        Time to contact in frames: >= 0, ``inf`` when not approaching, ``nan`` before the model
        has enough data. Never negative.
    contact_in : float or None
        Frames from now until contact in the model's own closed form (``inf`` = never), or
        ``None`` to let the runner derive it from :meth:`SizeModel.forecast`.
    ttc_interval : tuple of float or None
        Predictive interval ``(lo, hi)`` of the TTC in frames at nominal coverage ``level``:
        0 <= lo <= ttc_frames <= hi; ``hi = inf`` when "not approaching" is within it
        (``(inf, inf)``: surely not approaching). None when the model has none.
    contact_interval : tuple of float or None
        The same for the frames until contact (for a model with acceleration the contact
        differs from the TTC); None when the model has none.
    level : float
        The nominal coverage of both intervals (0 < level < 1), as declared by the model.
    size_accel : float
        d²S'/dt² in pixels per frame² of a model that estimates the acceleration (nan when it
        does not); warning policies use it to tell braking from approaching.
    extra : mapping of str to float
        Further per-frame outputs by column name (for instance a model's regime
        probabilities); a name declared as a column of the cell (``ttcbench._cell``) is
        written to ``predictions.csv``.
    """

    size: float
    size_rate: float
    ttc_frames: float
    contact_in: float | None = None
    ttc_interval: tuple[float, float] | None = None
    contact_interval: tuple[float, float] | None = None
    level: float = 0.9
    size_accel: float = math.nan
    extra: Mapping[str, float] = field(default_factory=dict)

    @classmethod
    def unknown(cls) -> Estimate:
        """The estimate of a model without enough data yet: size, rate and TTC all nan."""
        return cls(size=math.nan, size_rate=math.nan, ttc_frames=math.nan)


@dataclass(frozen=True, slots=True, kw_only=True)
class GroundTruth:
    """Per-frame ground truth of a sequence (arrays of equal length, nan = not defined).

    Parameters
    ----------
    ttc_frames : ndarray
        True time to contact in frames; nan where the obstacle is not approaching.
    collision_frame : ndarray
        The absolute, fractional frame index of the true contact; nan where none happens.
    distance_m : ndarray
        Distance from the camera to the obstacle's nearest surface in metres, nan if unknown.
    size_px : ndarray
        The true apparent size in pixels, nan if unknown.
    box : ndarray
        The obstacle's true image box per frame, shape (n, 4) as ``(x, y, w, h)`` pixels (a row
        of nan where unknown), for instance the projection of its lidar points. Where a row is
        known, a segmenter's size is scored against the box's extent that the segmenter
        measures (:meth:`~ttcbench.Segmenter.extent`), and its box by the overlap (IoU).
    """

    ttc_frames: FloatArray
    collision_frame: FloatArray
    distance_m: FloatArray = field(default_factory=lambda: np.empty(0))
    size_px: FloatArray = field(default_factory=lambda: np.empty(0))
    box: FloatArray = field(default_factory=lambda: np.empty((0, 4)))

    def __post_init__(self) -> None:
        n = len(self.ttc_frames)
        for key in ("distance_m", "size_px"):
            if len(getattr(self, key)) == 0:
                object.__setattr__(self, key, np.full(n, np.nan))
        if len(self.box) == 0:
            object.__setattr__(self, "box", np.full((n, 4), np.nan))
        box = np.asarray(self.box, float)
        if box.ndim != 2 or box.shape[1] != 4:
            raise ValueError(f"ground truth 'box' must have shape (n, 4) (got {box.shape})")
        object.__setattr__(self, "box", box)
        for key in ("collision_frame", "distance_m", "size_px", "box"):
            if len(getattr(self, key)) != n:
                raise ValueError(f"ground truth '{key}' has {len(getattr(self, key))} rows, "
                                 f"expected {n}")

    def __len__(self) -> int:
        return len(self.ttc_frames)


def usable_size(z: Measurement | None, skip_border: bool = True) -> float | None:
    """The measured size S' (px) if a model can use it, else None.

    None for a missing measurement, a size that is not a finite number in
    [``MIN_SIZE_PX``, ``MAX_SIZE_PX``], and (with ``skip_border``) a border-cut region, whose
    size is probably truncated. Size models call this so that any input is safe.
    """
    if z is None or not isinstance(z.size, (int, float)) or isinstance(z.size, bool):
        return None
    size = float(z.size)
    if not (MIN_SIZE_PX <= size <= MAX_SIZE_PX) or (skip_border and z.touches_border):
        return None
    return size
