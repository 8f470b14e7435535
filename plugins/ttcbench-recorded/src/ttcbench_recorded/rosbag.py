"""The ``rosbag`` source: an image topic of a ROS 1 or ROS 2 bag, streamed frame by frame."""

from __future__ import annotations

import csv
import math
from collections.abc import Iterator
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray
from pydantic import Field, model_validator

from ttcbench import Camera, GroundTruth, Source
from ttcbench.errors import DataError
from ttcbench.timing import FrameGrid, frame_grid

from . import bagio
from .images import ENCODINGS, decode_compressed, decode_raw
from .truthparams import TruthParams, truth_of

__all__ = ["RosbagParams", "RosbagSource", "interpolate_distance"]

Array = NDArray[np.float64]


class RosbagParams(TruthParams):
    """The bag, its image topic, where the focal length and the distance come from."""

    path: str = Field(description="ROS 1 .bag file, or ROS 2 bag folder (or its .db3/.mcap)")
    topic: str = Field(description="image topic: sensor_msgs/Image or CompressedImage")
    focal_px: float | None = Field(None, gt=0, description="focal length, px; default: K[0] "
                                   "of the camera_info topic")
    camera_info_topic: str | None = Field(None, description="sensor_msgs/CameraInfo topic; "
                                          "default: the image topic's sibling 'camera_info'")
    fps: float | None = Field(None, gt=0, description="nominal rate; default: the median rate "
                              "of the image messages")
    range_topic: str | None = Field(None, description="sensor_msgs/Range topic: distance ahead")
    distance_csv: str | None = Field(None, description="CSV with time (s) and distance_m")
    csv_clock: Literal["bag", "first_frame"] = Field(
        "bag", description="the CSV's time: the bag's clock, or seconds from the first frame")
    range_offset_m: float = Field(0.0, description="added to every distance: the range "
                                  "sensor's distance behind the camera (negative: ahead)")
    max_gap_s: float = Field(0.5, gt=0, description="distances are interpolated to the frame "
                             "times only across gaps shorter than this, s")

    @model_validator(mode="after")
    def _one_distance(self) -> RosbagParams:
        if self.range_topic and self.distance_csv:
            raise ValueError("give 'range_topic' or 'distance_csv', not both")
        return self


def interpolate_distance(t: Array, d: Array, frames_s: Array, max_gap_s: float) -> Array:
    """Distances at the frame times, linear between readings less than ``max_gap_s`` apart."""
    ok = np.isfinite(t) & np.isfinite(d)
    t, d = t[ok], d[ok]
    out = np.full(frames_s.size, np.nan)
    if t.size == 0:
        return out
    order = np.argsort(t, kind="stable")
    t, d = t[order], d[order]
    j = np.searchsorted(t, frames_s)
    for k, (time, i) in enumerate(zip(frames_s, j, strict=True)):
        if i < t.size and abs(t[i] - time) < 1e-9:
            out[k] = d[i]
        elif 0 < i < t.size and t[i] - t[i - 1] < max_gap_s:
            w = (time - t[i - 1]) / (t[i] - t[i - 1])
            out[k] = d[i - 1] + w * (d[i] - d[i - 1])
    return out


class RosbagSource(Source):
    """An image topic of a ROS bag (``rosbags``: ROS 1, ROS 2 sqlite3 and MCAP), streamed.

    Frame times are the messages' recording timestamps, mapped onto the nominal grid
    (:mod:`ttcbench.timing`). Focal length: ``focal_px``, else K[0] of the camera-info topic.
    Ground truth, when ``range_topic`` (``sensor_msgs/Range``; readings outside
    [min_range, max_range] are dropped) or ``distance_csv`` is given: the distance plus
    ``range_offset_m``, interpolated to the frame times, then speed, TTC and contact as in
    :mod:`ttcbench.truth`.
    """

    name = "rosbag"
    Params = RosbagParams
    params: RosbagParams
    path_param = "path"

    def __init__(self, base_dir: Any = ".", **params: Any) -> None:
        super().__init__(base_dir, **params)
        p = self.params
        self.path = self.resolve(p.path)
        self.corrupt = 0  # malformed image messages seen by the last frames()
        with bagio.open_bag(self.path) as reader:
            self.types = bagio.topic_types(reader)
            self._check_topic(p.topic, (bagio.IMAGE, bagio.COMPRESSED))
            stamps, shape = [], None
            for stamp, msg in bagio.messages(reader, p.topic, self.path):
                stamps.append(stamp * 1e-9)
                if shape is None and msg is not None:
                    img = self._decode(msg)
                    shape = None if img is None else img.shape[:2]
            if not stamps:
                raise DataError(f"rosbag source: topic '{p.topic}' of '{self.path}' has no "
                                "messages")
            focal = p.focal_px or self._focal(reader)
            self._distance = self._read_distance(reader) if self._has_truth else None
        self.grid: FrameGrid = frame_grid(stamps, p.fps)
        h, w = shape or (0, 0)
        self._camera = Camera(focal_px=focal, fps=self.grid.fps, width=w, height=h)

    @property
    def _has_truth(self) -> bool:
        return bool(self.params.range_topic or self.params.distance_csv)

    def _check_topic(self, topic: str, kinds: tuple[str, ...]) -> None:
        if topic not in self.types:
            raise DataError(f"rosbag source: topic '{topic}' is not in '{self.path}'; its "
                            f"topics: {bagio.describe_topics(self.types)}")
        if self.types[topic] not in kinds:
            raise DataError(f"rosbag source: topic '{topic}' is {self.types[topic]}, expected "
                            f"{' or '.join(kinds)}")

    def _decode(self, msg: Any) -> NDArray[np.uint8] | None:
        """The message's image; None (counted in ``corrupt``) for a malformed one.

        An encoding the reader does not support is the topic's, not one message's: an error.
        A payload that does not hold its declared size, a bad step, an absurd size or an
        undecodable compressed image is one lost frame.
        """
        compressed = self.types[self.params.topic] == bagio.COMPRESSED
        if not compressed and getattr(msg, "encoding", None) not in ENCODINGS:
            raise DataError(f"rosbag source: image encoding '{getattr(msg, 'encoding', '?')}' "
                            f"of topic '{self.params.topic}' is not supported (supported: "
                            f"{', '.join(ENCODINGS)})")
        try:
            img = (decode_compressed(msg.data) if compressed else
                   decode_raw(msg.encoding, msg.height, msg.width, msg.step, msg.data,
                              bool(msg.is_bigendian)))
        except Exception:  # a malformed message is a missing frame
            img = None
        if img is None:
            self.corrupt += 1
        return img

    def _focal(self, reader: Any) -> float:
        p = self.params
        info = p.camera_info_topic or p.topic.rsplit("/", 1)[0] + "/camera_info"
        if info not in self.types:
            found = [t for t, m in self.types.items() if m == bagio.CAMERA_INFO]
            if p.camera_info_topic or len(found) != 1:
                raise DataError(f"rosbag source: no focal length: set 'focal_px' or "
                                f"'camera_info_topic' (CameraInfo topics: {found or 'none'})")
            info = found[0]
        self._check_topic(info, (bagio.CAMERA_INFO,))
        for _, msg in bagio.messages(reader, info, self.path):
            k = getattr(msg, "k", None)
            k = getattr(msg, "K", None) if k is None else k
            if k is not None and float(k[0]) > 0:
                return float(k[0])
        raise DataError(f"rosbag source: topic '{info}' has no CameraInfo with K[0] > 0")

    def _read_distance(self, reader: Any) -> tuple[Array, Array]:
        p = self.params
        if p.distance_csv:
            return self._read_csv()
        assert p.range_topic
        self._check_topic(p.range_topic, (bagio.RANGE,))
        t, d = [], []
        for stamp, msg in bagio.messages(reader, p.range_topic, self.path):
            r = math.nan if msg is None else float(msg.range)
            if msg is not None and not (msg.min_range <= r <= msg.max_range):
                r = math.nan
            t.append(stamp * 1e-9)
            d.append(r)
        return np.array(t), np.array(d) + p.range_offset_m

    def _read_csv(self) -> tuple[Array, Array]:
        assert self.params.distance_csv
        path = self.resolve(self.params.distance_csv)
        try:
            with path.open(newline="", encoding="utf-8-sig") as fh:
                rows = list(csv.DictReader(fh))
        except (OSError, UnicodeDecodeError) as exc:
            raise DataError(f"rosbag source: cannot read '{path}': "
                            f"{getattr(exc, 'strerror', None) or exc}") from None
        key = next((k for k in ("time", "time_s") if rows and k in rows[0]), None)
        if key is None or "distance_m" not in rows[0]:
            raise DataError(f"{path}: expected columns 'time' (or 'time_s') and 'distance_m'")
        t, d = np.empty(len(rows)), np.empty(len(rows))
        for i, r in enumerate(rows):
            line = i + 2
            if r.get(key) in (None, "") or r.get("distance_m") is None:
                raise DataError(f"{path}:{line}: the row lacks '{key}' or 'distance_m' (a "
                                "short row?)")
            try:
                t[i] = float(r[key])
                d[i] = float(r["distance_m"]) if r["distance_m"].strip() else math.nan
            except ValueError as exc:
                raise DataError(f"{path}:{line}: not a number: {exc}") from None
        return t, d + self.params.range_offset_m

    @property
    def camera(self) -> Camera:
        """Focal length from the parameters or CameraInfo, rate from the message times."""
        return self._camera

    def __len__(self) -> int:
        return len(self.grid)

    def frames(self) -> Iterator[NDArray[np.uint8] | None]:
        """Stream the image topic onto the nominal grid (None in gaps, for corrupt images)."""
        self.corrupt = 0
        with bagio.open_bag(self.path) as reader:
            stream = (msg for _, msg in bagio.messages(reader, self.params.topic, self.path))
            for msg in self.grid.place(stream):
                yield None if msg is None else self._decode(msg)

    def ground_truth(self) -> GroundTruth | None:
        """From the range topic or CSV, interpolated to the frame times; None without one."""
        if self._distance is None:
            return None
        t, d = self._distance
        frames_s = self.grid.times_s
        if self.params.csv_clock == "first_frame" and self.params.distance_csv:
            frames_s = frames_s - self.grid.start_s
        dist = interpolate_distance(t, d, frames_s, self.params.max_gap_s)
        return truth_of(dist, self.grid.fps, self.params)

    def missing_frames(self) -> int:
        """The gaps of the frame grid (see :meth:`notes`)."""
        return self.grid.gaps

    def notes(self) -> list[str]:
        """Gaps and dropped images on the frame grid, and the malformed image messages."""
        out = self.grid.notes()
        if self._distance is not None and not np.isfinite(self._distance[1]).any():
            what = (f"topic '{self.params.range_topic}'" if self.params.range_topic
                    else f"'{self.params.distance_csv}'")
            out.append(f"none of the {len(self._distance[1])} distance readings of {what} is "
                       "in range (min_range..max_range) or a number: no ground truth")
        if self.corrupt:
            out.append(f"{self.corrupt} of {len(self.grid)} image messages of topic "
                       f"'{self.params.topic}' malformed (too short, a bad step or size, "
                       "undecodable): missing frames")
        return out

    def fingerprint(self) -> dict[str, Any]:
        """Parameters plus the size and mtime of the bag's files."""
        files = [self.path] if self.path.is_file() else sorted(
            f for f in self.path.iterdir() if f.is_file())
        return {**super().fingerprint(), "files": self.file_facts(files)}
