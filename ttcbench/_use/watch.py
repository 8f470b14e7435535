"""``ttcbench watch``: a pair on a live or recorded stream, warning changes as they happen.

Frames come from a camera (``cv2.VideoCapture`` on an index), a video file, a folder of
images, or any installed source plugin (a KITTI drive, a ROS bag) by name; each goes through
a :class:`~ttcbench.Pipeline`. Out: one line per change of the warning state on stdout, every
frame's :class:`~ttcbench.Forecast` as a JSON line (``--jsonl``; the schema is in the docs),
an annotated video (``--record``), and at the end the latency (p50, p99) and the real-time
factor (the stream's frame rate over the frames processed per second). A stream that fails
mid-way (a broken file, frames that change size) stops cleanly with one line; what was
written stays.
"""

from __future__ import annotations

import contextlib
import json
import math
import time
from collections.abc import Callable, Iterator
from contextlib import ExitStack
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import IO, Any

import numpy as np
from numpy.typing import NDArray

from ttcbench._api.values import Camera, Target
from ttcbench._use.pipeline import Forecast, Pipeline
from ttcbench.errors import DataError

__all__ = ["Stream", "WatchSummary", "check_window", "open_stream", "watch"]

Frame = NDArray[np.uint8]


@dataclass
class Stream:
    """Frames and the camera they come from (fps: the stream's own rate)."""

    frames: Iterator[Frame | None]
    camera: Camera
    target: Target
    name: str
    live: bool = False


@dataclass
class WatchSummary:
    """What a watch did: frames, warning changes, latency and the real-time factor."""

    frames: int = 0
    changes: int = 0
    latency_ms: list[float] = field(default_factory=list)
    stages_ms: dict[str, list[float]] = field(default_factory=dict)
    wall_s: float = 0.0
    stopped: str = ""

    def add(self, f: Forecast) -> None:
        """Count one frame's forecast and its times."""
        self.frames += 1
        self.latency_ms.append(f.latency_s * 1e3)
        for stage, seconds in f.stages_s.items():
            self.stages_ms.setdefault(stage, []).append(seconds * 1e3)

    def line(self, fps: float) -> str:
        """One line for the terminal."""
        if not self.latency_ms:
            return f"{self.frames} frames"
        p50, p99 = np.percentile(self.latency_ms, [50, 99])
        rate = self.frames / self.wall_s if self.wall_s > 0 else math.inf
        return (f"{self.frames} frames, {self.changes} warning change(s); latency p50 "
                f"{p50:.1f} ms, p99 {p99:.1f} ms a frame; {rate:.1f} frames/s, real-time "
                f"factor {rate / fps:.2f} at the stream's {fps:g} fps; {self.stages()}")

    def stages(self) -> str:
        """Where a frame's time goes: each stage's median, ms."""
        parts = [f"{stage} {float(np.median(ms)):.2f}" for stage, ms in self.stages_ms.items()]
        return "median ms a frame by stage: " + ", ".join(parts)


def open_stream(source: str, *, focal_px: float | None, fps: float | None,
                target: Target, plugin: str | None = None,
                params: dict[str, Any] | None = None) -> Stream:
    """The stream ``source`` names.

    A camera index, a video file, an image folder, or the source plugin ``plugin`` with
    ``params`` (``source`` is then its ``path``).
    """
    if plugin is None and source.isdigit():
        return _camera(int(source), focal_px, fps, target)
    from ttcbench._api.host import load_plugins
    from ttcbench._run.resolve import plugin_spec

    path = Path(source)
    kind = plugin or ("folder" if path.is_dir() else "video")
    if plugin is None and not path.exists():
        raise DataError(f"'{source}' is neither a camera index, a video file nor a folder")
    host = load_plugins()
    fields = host.get("source", kind).cls.Params.model_fields
    # SOURCE is the plugin's path (or its first required parameter: a KITTI drive's folder)
    main = "path" if "path" in fields else next(
        (name for name, f in fields.items() if f.is_required()), None)
    values = {**({main: str(path)} if main else {}), **(params or {})}
    if kind == "folder" and (path / "camera.yaml").is_file():  # as ttcbench synth writes it
        values.setdefault("camera_file", str(path / "camera.yaml"))
    for key, value in (("focal_px", focal_px), ("fps", fps)):
        if value is not None and key in fields:
            values.setdefault(key, value)
    src = plugin_spec(host, "source", kind, values, f"source '{kind}'").build(base_dir=".")
    own = src.target
    merged = Target(color=target.color or own.color, roi=target.roi or own.roi,
                    detections=target.detections or own.detections)
    return Stream(iter(src.frames()), src.camera, merged, f"{kind} {source}")


def _camera(index: int, focal_px: float | None, fps: float | None, target: Target) -> Stream:
    import cv2

    from ttcbench.inputs import native_stderr_off

    with native_stderr_off():  # OpenCV's backends print their own attempts
        level = cv2.utils.logging.getLogLevel()
        cv2.utils.logging.setLogLevel(cv2.utils.logging.LOG_LEVEL_SILENT)
        try:
            cap = cv2.VideoCapture(index)
        finally:
            cv2.utils.logging.setLogLevel(level)
    if not cap.isOpened():
        cap.release()
        raise DataError(f"no camera at index {index} (cv2.VideoCapture could not open it)")
    if focal_px is None:
        cap.release()
        raise DataError("a live camera needs --focal-px (its focal length in pixels)")
    rate = fps or float(cap.get(cv2.CAP_PROP_FPS) or 0) or 30.0

    def frames() -> Iterator[Frame | None]:
        try:
            while True:
                ok, frame = cap.read()
                if not ok:
                    return
                yield np.asarray(frame, np.uint8)
        finally:
            cap.release()

    return Stream(frames(), Camera(focal_px=focal_px, fps=rate), target, f"camera {index}",
                  live=True)


def _timed(frames: Iterator[Frame | None]) -> Iterator[tuple[int, Frame | None, float]]:
    """The frames with their index and the time taken to read each (decode), s."""
    k = 0
    while True:
        t0 = time.perf_counter()
        try:
            frame = next(frames)
        except StopIteration:
            return
        yield k, frame, time.perf_counter() - t0
        k += 1


def watch(stream: Stream, pipe: Pipeline, *, say: Callable[[str], None],
          jsonl: IO[str] | None = None, record: Path | None = None, realtime: bool = False,
          label: str = "", show: bool = False) -> WatchSummary:
    """Run ``pipe`` over ``stream``; report warning changes through ``say``.

    ``show`` draws the annotated frames in a window (:func:`check_window` first); the window's
    ``q`` or Esc ends the watch.
    """
    summary = WatchSummary()
    state: bool | None = None
    shape: tuple[int, ...] | None = None
    start = time.perf_counter()
    with ExitStack() as stack:
        writer = None
        window = stack.enter_context(_Window(label)) if show else None
        for k, frame, decode_s in _timed(stream.frames):
            if frame is None:
                continue  # a lost frame: the pipeline sees the next one
            if shape is not None and frame.shape != shape:
                summary.stopped = (f"frame {k} is {frame.shape[1]}x{frame.shape[0]}, the "
                                   f"stream's first was {shape[1]}x{shape[0]}: stopped")
                break
            shape = frame.shape
            if realtime and not stream.live:
                _pace(start, k, stream.camera.fps)
            f = pipe.step(frame, None)
            f = replace(f, stages_s={"decode": decode_s, **f.stages_s})
            summary.add(f)
            if jsonl is not None:
                jsonl.write(json.dumps(f.to_json()) + "\n")
            drawn = _annotated(frame, f, label) if record is not None or show else None
            if record is not None and drawn is not None:
                if writer is None:
                    writer = stack.enter_context(_Recorder(record, frame, stream.camera.fps))
                writer.write(drawn)
            if f.warning != state:
                if state is not None or f.warning:
                    say(_change(f, label))
                    summary.changes += 1
                state = f.warning
            if window is not None and drawn is not None and not window.show(drawn):
                break  # q or Esc in the window
    summary.wall_s = time.perf_counter() - start
    return summary


def _pace(start: float, k: int, fps: float) -> None:
    wait = start + k / fps - time.perf_counter()
    if wait > 0:
        time.sleep(wait)


def _change(f: Forecast, label: str) -> str:
    interval = "" if f.interval_s is None else \
        f" [{_s(f.interval_s[0])}, {_s(f.interval_s[1])}]"
    what = "WARN " if f.warning else "clear"
    return (f"frame {f.frame} ({f.t:.2f} s): {what} TTC {_s(f.ttc_s)}{interval} "
            f"({f.reason}; {label})")


def _s(v: float) -> str:
    return "inf" if math.isinf(v) else "-" if math.isnan(v) else f"{v:.2f} s"


def _annotated(frame: Frame, f: Forecast, label: str) -> Frame:
    """The frame with the box, S', the TTC and its interval, and the warning state."""
    import cv2

    out = frame.copy()
    colour = (0, 0, 255) if f.warning else (0, 200, 0)
    if f.box is not None:
        x, y, w, h = (round(v) for v in f.box)
        cv2.rectangle(out, (x, y), (x + w, y + h), colour, 2)
    text = [label, f"S' {f.size_px:.1f} px" if math.isfinite(f.size_px) else "S' -",
            f"TTC {_s(f.ttc_s)}" + ("" if f.interval_s is None else
                                    f" [{_s(f.interval_s[0])}, {_s(f.interval_s[1])}]"),
            "WARN" if f.warning else ""]
    for i, line in enumerate(t for t in text if t):
        cv2.putText(out, line, (8, 20 + 18 * i), cv2.FONT_HERSHEY_SIMPLEX, 0.5, colour, 1,
                    cv2.LINE_AA)
    return out


class _Recorder:
    """An annotated video (OpenCV's mp4v), opened at the first frame's size."""

    def __init__(self, path: Path, first: Frame, fps: float) -> None:
        self.path, self.size, self.fps = path, (first.shape[1], first.shape[0]), fps

    def __enter__(self) -> _Recorder:
        import cv2

        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.out = cv2.VideoWriter(str(self.path), cv2.VideoWriter.fourcc(*"mp4v"),
                                   self.fps, self.size)
        if not self.out.isOpened():
            raise DataError(f"cannot write the video '{self.path}' (OpenCV's mp4v writer)")
        return self

    def write(self, frame: Frame) -> None:
        self.out.write(frame)

    def __exit__(self, *exc: object) -> None:
        self.out.release()


def check_window() -> None:
    """Raise :class:`DataError` unless a window can be opened (``--show``), before any frame.

    The wheel ttcbench installs, ``opencv-python-headless``, has no window support at all;
    ``opencv-python`` has, where a display is (``DISPLAY`` or ``WAYLAND_DISPLAY`` on Linux).
    """
    import os
    import sys

    import cv2

    if sys.platform.startswith("linux") and not (os.environ.get("DISPLAY")
                                                  or os.environ.get("WAYLAND_DISPLAY")):
        raise DataError("--show: no display here (DISPLAY is not set); use --record OUT.mp4 "
                        "to see the annotated frames afterwards")
    try:
        cv2.namedWindow("ttcbench check")
        cv2.destroyWindow("ttcbench check")
    except cv2.error:
        raise DataError("--show: this OpenCV has no window support (opencv-python-headless); "
                        "install opencv-python for a window, or use --record OUT.mp4") from None


class _Window:
    """The annotated frames in an OpenCV window; ``show`` is False once q or Esc is pressed."""

    def __init__(self, title: str) -> None:
        self.title = f"ttcbench watch {title}".strip()

    def __enter__(self) -> _Window:
        import cv2

        cv2.namedWindow(self.title)
        return self

    def show(self, frame: Frame) -> bool:
        import cv2

        cv2.imshow(self.title, frame)
        return (cv2.waitKey(1) & 0xFF) not in (ord("q"), 27)

    def __exit__(self, *exc: object) -> None:
        import cv2

        with contextlib.suppress(cv2.error):
            cv2.destroyWindow(self.title)
