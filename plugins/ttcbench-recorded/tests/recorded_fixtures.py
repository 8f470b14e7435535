"""Generated recordings with known truth: a KITTI-format drive and ROS bags.

The scene: the rear of a car (a textured dark-red plate 1.8 m wide, 1.4 m high, standing on
the road) ahead of a camera 1.65 m above the road, closing at ``SPEED`` m/s from ``Z0`` m,
recorded at 10 Hz.
"""

from __future__ import annotations

import datetime as dt
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

FPS, FOCAL, W, H, CX, CY = 10.0, 700.0, 640, 240, 320.0, 110.0
Z0, SPEED, CAM_HEIGHT, PLATE_W, PLATE_H = 16.0, 2.0, 1.65, 1.8, 1.4
#: velodyne -> camera 0: axes (x fwd, y left, z up) -> (x right, y down, z fwd), then T
R_VELO = np.array([[0.0, -1.0, 0.0], [0.0, 0.0, -1.0], [1.0, 0.0, 0.0]])
T_VELO = np.array([-0.004, -0.076, -0.272])
VELO_HEIGHT = 1.73


@dataclass
class Drive:
    """Where the drive is and what is true about it."""

    path: Path
    distance_m: np.ndarray  # per recorded image
    grid_slot: list[int]  # nominal frame of every recorded image
    gap_frame: int
    truncated_image: int

    def true_ttc_frames(self, frame: int) -> float:
        """Distance / speed in frames at a nominal frame."""
        return (Z0 - SPEED * frame / FPS) / (SPEED / FPS)


def render(z: float, rng: np.random.Generator) -> np.ndarray:
    """The camera's view with the plate at distance ``z``."""
    img = np.full((H, W, 3), 150, np.uint8)
    horizon = int(CY)
    img[horizon:] = 95  # the road
    img = np.clip(img + rng.normal(0, 3, img.shape), 0, 255).astype(np.uint8)
    x0, x1 = CX + FOCAL * (-PLATE_W / 2) / z, CX + FOCAL * (PLATE_W / 2) / z
    y0, y1 = CY + FOCAL * (CAM_HEIGHT - PLATE_H) / z, CY + FOCAL * CAM_HEIGHT / z
    pts = np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]], np.float32)
    tex = np.full((140, 180, 3), (30, 30, 160), np.uint8)
    for i in range(0, 180, 30):  # the car's rear is textured: lamps, plate, trim
        cv2.rectangle(tex, (i + 5, 20), (i + 20, 40), (40, 200, 230), -1)
    cv2.rectangle(tex, (60, 90), (120, 110), (235, 235, 235), -1)
    m = cv2.getPerspectiveTransform(np.float32([[0, 0], [180, 0], [180, 140], [0, 140]]), pts)
    warped = cv2.warpPerspective(tex, m, (W, H))
    mask = cv2.warpPerspective(np.full((140, 180), 255, np.uint8), m, (W, H)) > 127
    img[mask] = warped[mask]
    return img


def scan(z: float, rng: np.random.Generator) -> np.ndarray:
    """A velodyne scan (x, y, z, r float32): the plate at camera distance ``z``, road, walls."""
    ys, zs = np.meshgrid(np.linspace(-PLATE_W / 2, PLATE_W / 2, 40),
                         np.linspace(-VELO_HEIGHT, -VELO_HEIGHT + PLATE_H, 30))
    plate = np.c_[np.full(ys.size, z - T_VELO[2]), ys.ravel(), zs.ravel()]
    plate[:, 0] += rng.normal(0, 0.02, len(plate))
    ang = rng.uniform(-np.pi, np.pi, 6000)
    rad = rng.uniform(3, 40, 6000)
    road = np.c_[rad * np.cos(ang), rad * np.sin(ang), np.full(6000, -VELO_HEIGHT)]
    side = np.c_[rng.uniform(-20, 40, 2000), rng.choice([-6.0, 6.0], 2000),
                 rng.uniform(-1.7, 1.0, 2000)]
    pts = np.vstack([plate, road, side])
    pts = pts[np.argsort(np.arctan2(pts[:, 1], pts[:, 0]))]  # one revolution, by azimuth
    return np.c_[pts, rng.uniform(0, 1, len(pts))].astype(np.float32)


def _stamp(t: float) -> str:
    base = dt.datetime(2011, 9, 26, 13, 2, 25, tzinfo=dt.timezone.utc) + dt.timedelta(seconds=t)
    return base.strftime("%Y-%m-%d %H:%M:%S.") + f"{base.microsecond:06d}000"


def write_calibration(folder: Path) -> None:
    """``calib_cam_to_cam.txt`` and ``calib_velo_to_cam.txt`` as KITTI publishes them."""
    p2 = [FOCAL, 0, CX, 45.0, 0, FOCAL, CY, -0.2, 0, 0, 1, 0.003]
    (folder / "calib_cam_to_cam.txt").write_text(
        "calib_time: 09-Jan-2012 13:57:47\ncorner_dist: 9.950000e-02\n"
        f"R_rect_00: {' '.join(map(str, np.eye(3).ravel()))}\n"
        f"P_rect_00: {' '.join(map(str, [FOCAL, 0, CX, 0, 0, FOCAL, CY, 0, 0, 0, 1, 0]))}\n"
        f"P_rect_02: {' '.join(map(str, p2))}\n")
    (folder / "calib_velo_to_cam.txt").write_text(
        "calib_time: 15-Mar-2012 11:37:16\n"
        f"R: {' '.join(map(str, R_VELO.ravel()))}\nT: {' '.join(map(str, T_VELO))}\n"
        "delta_f: 0 0\ndelta_c: 0 0\n")


def make_drive(root: Path, n: int = 40, gap_after: int = 19, seed: int = 0,
               number: int = 99) -> Drive:
    """A KITTI raw drive of ``n`` images at 10 Hz: one timestamp gap, a truncated last scan."""
    rng = np.random.default_rng(seed)
    date = root / "2011_09_26"
    drive = date / f"2011_09_26_drive_{number:04d}_sync"
    img_dir, velo_dir = drive / "image_02" / "data", drive / "velodyne_points" / "data"
    img_dir.mkdir(parents=True)
    velo_dir.mkdir(parents=True)
    if not (date / "calib_cam_to_cam.txt").exists():
        write_calibration(date)
    slots = [i if i <= gap_after else i + 1 for i in range(n)]  # one frame missing
    stamps, dist = [], []
    for i, k in enumerate(slots):
        t = k / FPS + rng.normal(0, 0.002)  # timestamp jitter
        z = Z0 - SPEED * t
        cv2.imwrite(str(img_dir / f"{i:010d}.png"), render(z, rng))
        pts = scan(z, rng)
        if i == n - 1:
            pts = pts[: int(0.6 * len(pts))]  # the truncated last scan
        pts.tofile(velo_dir / f"{i:010d}.bin")
        stamps.append(_stamp(t))
        dist.append(z)
    for sub in ("image_02", "velodyne_points"):
        (drive / sub / "timestamps.txt").write_text("\n".join(stamps) + "\n")
    return Drive(drive, np.array(dist), slots, gap_after + 1, n - 1)


def _header(store, ros1: bool, t: float, frame: str = "camera"):
    Header = store.types["std_msgs/msg/Header"]
    Time = store.types["builtin_interfaces/msg/Time"]
    stamp = Time(sec=int(t), nanosec=round((t % 1) * 1e9))
    return Header(seq=0, stamp=stamp, frame_id=frame) if ros1 else Header(stamp=stamp,
                                                                           frame_id=frame)


def image_message(store, ros1: bool, t: float, img: np.ndarray, encoding: str):
    """A ``sensor_msgs/Image`` of the BGR image ``img`` in ``encoding``."""
    if encoding == "rgb8":
        data = img[:, :, ::-1]
    elif encoding == "mono8":
        data = cv2.cvtColor(img, cv2.COLOR_BGR2GRAY)
    elif encoding == "mono16":
        data = cv2.cvtColor(img, cv2.COLOR_BGR2GRAY).astype(np.uint16) * 257
    elif encoding == "bayer_rggb8":
        data = np.zeros(img.shape[:2], np.uint8)
        data[0::2, 0::2] = img[0::2, 0::2, 2]
        data[0::2, 1::2] = img[0::2, 1::2, 1]
        data[1::2, 0::2] = img[1::2, 0::2, 1]
        data[1::2, 1::2] = img[1::2, 1::2, 0]
    else:
        data = img
    data = np.ascontiguousarray(data)
    raw = data.view(np.uint8).reshape(data.shape[0], -1)
    Image = store.types["sensor_msgs/msg/Image"]
    return Image(header=_header(store, ros1, t), height=img.shape[0], width=img.shape[1],
                 encoding=encoding, is_bigendian=0, step=raw.shape[1],
                 data=raw.ravel().copy())


def write_bag(path: Path, *, ros1: bool, compressed: bool = False, encoding: str = "bgr8",
              n: int = 30, gap_after: int | None = 12, duplicate: int | None = 20,
              storage: str = "sqlite3", malformed: tuple[int, ...] = (),
              range_lost: bool = False, resized: tuple[int, ...] = ()) -> list[float]:
    """A bag with ``/cam/image_raw`` (or ``.../compressed``), ``/cam/camera_info`` and
    ``/range`` (10 Hz camera, 20 Hz range), the plate approaching; returns the image times."""
    from rosbags.typesys import Stores, get_typestore

    store = get_typestore(Stores.ROS1_NOETIC if ros1 else Stores.ROS2_HUMBLE)
    if ros1:
        from rosbags.rosbag1 import Writer as Writer1
        writer = Writer1(path)
        ser = store.serialize_ros1
    else:
        from rosbags.rosbag2 import StoragePlugin
        from rosbags.rosbag2 import Writer as Writer2
        writer = Writer2(path, version=9, storage_plugin=StoragePlugin.MCAP if storage == "mcap"
                    else StoragePlugin.SQLITE3)
        ser = store.serialize_cdr
    rng = np.random.default_rng(1)
    t0 = 1_700_000_000.0
    img_type = "sensor_msgs/msg/CompressedImage" if compressed else "sensor_msgs/msg/Image"
    topic = "/cam/image_raw/compressed" if compressed else "/cam/image_raw"
    times = []
    with writer:
        kw = {"typestore": store}
        c_img = writer.add_connection(topic, img_type, **kw)
        c_info = writer.add_connection("/cam/camera_info", "sensor_msgs/msg/CameraInfo", **kw)
        c_rng = writer.add_connection("/range", "sensor_msgs/msg/Range", **kw)
        Info = store.types["sensor_msgs/msg/CameraInfo"]
        Range = store.types["sensor_msgs/msg/Range"]
        Roi = store.types["sensor_msgs/msg/RegionOfInterest"]
        k9 = np.array([FOCAL, 0, CX, 0, FOCAL, CY, 0, 0, 1], float)
        fields = dict(height=H, width=W, distortion_model="plumb_bob", binning_x=0,
                      binning_y=0, roi=Roi(x_offset=0, y_offset=0, height=0, width=0,
                                           do_rectify=False))
        mats = ({"D": np.zeros(5), "K": k9, "R": np.eye(3).ravel(), "P": np.zeros(12)} if ros1
                else {"d": np.zeros(5), "k": k9, "r": np.eye(3).ravel(), "p": np.zeros(12)})
        info = Info(header=_header(store, ros1, t0), **fields, **mats)
        writer.write(c_info, int(t0 * 1e9), ser(info, Info.__msgtype__))
        for j in range(2 * (n + 2)):  # 20 Hz range readings, one out of range
            t = t0 + j / 20.0
            r = 1e9 if j == 7 or range_lost else Z0 - SPEED * (t - t0)
            msg = Range(header=_header(store, ros1, t), radiation_type=1, field_of_view=0.1,
                        min_range=0.2, max_range=60.0, range=r)
            writer.write(c_rng, int(t * 1e9), ser(msg, Range.__msgtype__))
        slot = 0
        for i in range(n):
            if gap_after is not None and i == gap_after + 1:
                slot += 1
            t = t0 + slot / FPS
            img = render(Z0 - SPEED * (t - t0), rng)
            if i in resized:  # a camera that changes its resolution mid-recording
                img = cv2.resize(img, (W // 2, H // 2))
            if compressed:
                Comp = store.types["sensor_msgs/msg/CompressedImage"]
                msg = Comp(header=_header(store, ros1, t), format="png",
                           data=np.frombuffer(cv2.imencode(".png", img)[1], np.uint8).copy())
            else:
                msg = image_message(store, ros1, t, img, encoding)
                if i in malformed:  # a payload shorter than its declared size
                    msg.data = msg.data[: len(msg.data) // 2].copy()
            writer.write(c_img, int(t * 1e9), ser(msg, img_type))
            times.append(t)
            if duplicate is not None and i == duplicate:
                writer.write(c_img, int((t + 0.01) * 1e9), ser(msg, img_type))
            slot += 1
    return times
