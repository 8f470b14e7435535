"""Reading ROS bags with ``rosbags``: open, list topics, stream one topic's messages.

ROS 1 ``.bag`` files, and ROS 2 bags (a folder with ``metadata.yaml`` and sqlite3 ``.db3`` or
``.mcap`` storage; the storage file itself may be given). Every failure of the library on a
corrupt or foreign file becomes one :class:`~ttcbench.errors.DataError`.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ttcbench.errors import DataError

if TYPE_CHECKING:
    from rosbags.highlevel import AnyReader

__all__ = ["CAMERA_INFO", "COMPRESSED", "IMAGE", "RANGE", "bag_paths", "describe_topics",
           "messages", "open_bag", "topic_types"]

IMAGE = "sensor_msgs/msg/Image"
COMPRESSED = "sensor_msgs/msg/CompressedImage"
CAMERA_INFO = "sensor_msgs/msg/CameraInfo"
RANGE = "sensor_msgs/msg/Range"


def bag_paths(path: Path) -> list[Path]:
    """What ``AnyReader`` opens: the ``.bag`` file, or the ROS 2 bag folder."""
    if not path.exists():
        raise DataError(f"rosbag source: '{path}' does not exist")
    if path.is_file() and path.suffix in {".db3", ".mcap"}:
        return [path.parent]
    return [path]


@contextmanager
def open_bag(path: Path) -> Iterator[AnyReader]:
    """An open ``AnyReader`` on the bag at ``path``; library errors as DataError."""
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore

    try:
        reader = AnyReader(bag_paths(path), default_typestore=get_typestore(Stores.LATEST))
        reader.open()
    except DataError:
        raise
    except Exception as exc:  # rosbags raises many kinds on a corrupt or foreign file
        raise DataError(f"rosbag source: cannot read '{path}' as a ROS bag: "
                        f"{_reason(exc)}") from None
    try:
        yield reader
    finally:
        reader.close()


def _reason(exc: BaseException) -> str:
    text = " ".join(str(a) for a in exc.args) or type(exc).__name__
    return text.splitlines()[0][:200]


def topic_types(reader: AnyReader) -> dict[str, str]:
    """Topic -> message type of every topic in the bag."""
    return {c.topic: c.msgtype for c in reader.connections}


def messages(reader: AnyReader, topic: str, path: Path) -> Iterator[tuple[int, Any]]:
    """``(timestamp_ns, message)`` of ``topic`` in recording order; a corrupt one: None."""
    conns = [c for c in reader.connections if c.topic == topic]
    try:
        for conn, stamp, raw in reader.messages(connections=conns):
            try:
                msg = reader.deserialize(raw, conn.msgtype)
            except Exception:  # one corrupt message is a missing frame, not a failed run
                msg = None
            yield stamp, msg
    except DataError:
        raise
    except Exception as exc:
        raise DataError(f"rosbag source: '{path}' is corrupt: {_reason(exc)}") from None


def describe_topics(types: dict[str, str]) -> str:
    """``/a (sensor_msgs/msg/Image), /b (...)`` for messages."""
    return ", ".join(f"{t} ({m})" for t, m in sorted(types.items())) or "none"
