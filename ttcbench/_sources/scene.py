"""Parameters of a synthetic scene and its exact ground truth.

A pinhole camera (focal length ``focal_px``, principal point at the image centre) is mounted
``camera_height_m`` above a flat floor on a robot that drives along the optical axis toward an
obstacle whose nearest surface is ``obstacle.distance_m`` ahead at frame 0. Frame k is taken at
t = k / fps. Ground truth per frame, under the true motion:

- ``distance_m``: depth from the camera to the obstacle's nearest surface;
- ``ttc_frames`` = distance / (closing speed x frame time), blank when the robot is not closing
  in or the obstacle is off its swept path (``|lateral| > half width + robot_half_width_m``);
- ``collision_frame``: the fractional frame at which the robot really reaches the surface,
  blank if it never does (it stops, recedes, or passes beside the obstacle);
- ``size_px``: the obstacle's true image height (blank for ``shape: wall``).

Shapes: ``cylinder``, ``sphere``, ``box``; ``car``, a grey box body (``width_m`` x
``height_m`` x ``depth_m``) with two red tail lamps near its upper corners; ``wall``, no object:
the background wall itself at ``distance_m`` is the obstacle (a looming surface with no
outline). ``texture: print`` covers the obstacle (or the wall) with a seeded printed pattern
of dark blobs, a few centimetres across, fixed to its surface.

``corridor`` encloses the path between two painted side walls and a ceiling (``width_m``
apart, ``height_m`` high, centred ``lateral_m`` off the path) that end at the background wall,
the end of a corridor: what a robot or a drone indoors sees around a wall or a door ahead
(converging skirting boards and ceiling lights, surfaces at every depth beside the one it
will hit). The ground truth is unchanged: the side walls run beside the path, never across it.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path
from typing import Literal

import numpy as np
from numpy.typing import NDArray
from pydantic import Field, model_validator

from ttcbench._api.params import Params
from ttcbench._api.values import MAX_FOCAL_PX, MAX_FPS, GroundTruth
from ttcbench._sources.motion import Motion, Phase, ProfileMotion
from ttcbench._sources.shapes import Box, Cylinder, Shape, Sphere
from ttcbench.errors import DataError

__all__ = ["COLORS_BGR", "CorridorParams", "DistractorParams", "MotionParams", "NoiseParams",
           "ObstacleParams", "OccluderParams", "SceneParams"]

# Bounds of a scene a camera can see (the renderer works in float32: beyond them its
# arithmetic overflows and the frames are noise): 10 km, objects and heights up to 1 km,
# speeds up to 1 km/s, 100 g, a day. Lengths start at a micron: a smaller sphere's surface
# normal, (hit - centre) / radius, overflows float32 and its shading is noise.
MAX_M, MAX_SIZE_M, MAX_SPEED, MAX_ACCEL, MAX_S = 1e4, 1e3, 1e3, 1e3, 86_400.0
MIN_M = 1e-6

#: obstacle base colours (BGR) of the synthetic scenes; each matches the segmenter preset
COLORS_BGR: dict[str, tuple[int, int, int]] = {
    "grey": (118, 118, 122),
    "red": (40, 35, 200),
    "green": (60, 215, 70),
    "blue": (205, 90, 40),
    "yellow": (40, 205, 220),
    "brown": (45, 85, 130),
    "white": (205, 208, 210),
}


class ObstacleParams(Params):
    """The obstacle: shape, colour, size (m) and placement."""

    shape: Literal["cylinder", "sphere", "box", "car", "wall", "door"] = "cylinder"
    color: Literal["red", "green", "blue", "yellow", "grey", "brown", "white"] = "red"
    texture: Literal["none", "print"] = Field("none", description="print: a printed pattern")
    distance_m: float = Field(2.8, ge=MIN_M, le=MAX_M,
                              description="nearest surface's depth at frame 0")
    lateral_m: float = Field(0.0, ge=-MAX_M, le=MAX_M,
                             description="offset of the obstacle from the path (m)")
    radius_m: float = Field(0.08, ge=MIN_M, le=MAX_SIZE_M, description="cylinder or sphere radius")
    height_m: float = Field(0.30, ge=MIN_M, le=MAX_SIZE_M, description="cylinder or box height")
    width_m: float = Field(0.30, ge=MIN_M, le=MAX_SIZE_M, description="box width")
    depth_m: float = Field(0.30, ge=MIN_M, le=MAX_SIZE_M, description="box depth")
    elevation_m: float | None = Field(None, ge=MIN_M, le=MAX_SIZE_M,
                                      description="sphere centre height")

    def parts(self) -> list[tuple[Shape, str]]:
        """The renderable parts and their colour names (a car: body and two lamps)."""
        if self.shape == "wall":
            return []
        if self.shape == "door":  # the leaf, and its white frame 2 cm behind it
            frame = Box(self.lateral_m, self.distance_m + 0.02, self.width_m + 0.16,
                        self.height_m + 0.08, 0.02)
            return [(self.shape_at_origin(), self.color), (frame, "white")]
        if self.shape != "car":
            return [(self.shape_at_origin(), self.color)]
        lamp_w, lamp_h = 0.16 * self.width_m, 0.12 * self.height_m
        inset = 0.07 * self.width_m + lamp_w / 2
        lamps = [(Box(self.lateral_m + side * (self.width_m / 2 - inset), self.distance_m - 0.01,
                      lamp_w, lamp_h, 0.02, base=0.68 * self.height_m), "red")
                 for side in (-1, 1)]
        return [(self.shape_at_origin(), "grey"), *lamps]

    def shape_at_origin(self) -> Shape:
        """The obstacle as a renderable shape in the world frame (robot starts at Z = 0).

        A car is its body; a wall a box of 100 m wide from the floor to 10 m; a door its leaf
        (``width_m`` x ``height_m``, 4 cm thick), standing in a plain wall 4 cm behind its face.
        """
        if self.shape == "door":
            return Box(self.lateral_m, self.distance_m, self.width_m, self.height_m, 0.04)
        if self.shape == "wall":
            return Box(self.lateral_m, self.distance_m, 100.0, 10.0, 0.1)
        if self.shape == "car":
            return Box(self.lateral_m, self.distance_m, self.width_m, self.height_m, self.depth_m)
        if self.shape == "cylinder":
            return Cylinder(self.lateral_m, self.distance_m, self.radius_m, self.height_m)
        if self.shape == "sphere":
            elev = math.nan if self.elevation_m is None else self.elevation_m
            return Sphere(self.lateral_m, self.distance_m, self.radius_m, elev)
        return Box(self.lateral_m, self.distance_m, self.width_m, self.height_m, self.depth_m)


class DistractorParams(ObstacleParams):
    """A second, static object of a similar colour, beside the path by default."""

    lateral_m: float = Field(0.8, ge=-MAX_M, le=MAX_M,
                             description="offset of the distractor from the path (m)")
    shade: float = Field(0.85, gt=0, le=1.2, description="brightness relative to the colour")


class OccluderParams(Params):
    """A near object that sweeps across the view from left to right (a passer-by)."""

    start_s: float = Field(2.0, ge=0, le=MAX_S, description="when it enters the view")
    duration_s: float = Field(1.0, gt=0, le=MAX_S, description="time to cross the view")
    width_frac: float = Field(0.25, gt=0, le=1, description="its width, fraction of the image")
    grey: int = Field(70, ge=0, le=255, description="its grey level")
    color: Literal["red", "green", "blue", "yellow", "grey"] | None = Field(
        None, description="its colour instead of grey (a distractor of the obstacle's colour "
        "passing in front of it)")


class CorridorParams(Params):
    """Side walls and a ceiling along the path, from the camera's start to the end wall."""

    width_m: float = Field(2.0, ge=0.1, le=MAX_SIZE_M, description="between the side walls")
    height_m: float = Field(2.6, ge=0.1, le=MAX_SIZE_M, description="floor to ceiling")
    lateral_m: float = Field(0.0, ge=-MAX_M, le=MAX_M, description="offset of the "
                             "corridor's centre line from the path (m)")


class PhaseParams(Params):
    """From ``start_s`` on, accelerate at ``accel_mps2`` (negative: brake)."""

    start_s: float = Field(0.0, ge=0, le=MAX_S)
    accel_mps2: float = Field(0.0, ge=-MAX_ACCEL, le=MAX_ACCEL)


class MotionParams(Params):
    """Closing speed profile: an initial speed and acceleration phases, or a speed profile.

    ``swing`` > 0 makes the speed vary smoothly, ``speed_mps x (1 + swing x sin(2 pi t /
    swing_period_s))`` (a platform whose speed keeps changing); ``profile`` replays measured
    speeds: a CSV with columns ``time_s, speed_mps`` (a platform's odometry), linear between
    samples. Phases apply only to the constant-acceleration profile.
    """

    speed_mps: float = Field(0.35, ge=-MAX_SPEED, le=MAX_SPEED,
                             description="initial closing speed; negative recedes")
    phases: list[PhaseParams] = Field(default_factory=list)
    swing: float = Field(0.0, ge=0, lt=1, description="relative amplitude of a smooth speed "
                         "oscillation")
    swing_period_s: float = Field(3.0, gt=0, le=MAX_S, description="its period")
    profile: str | None = Field(None, description="CSV of time_s, speed_mps to replay "
                                "(relative to the config)")

    def build(self, duration_s: float = 600.0) -> Motion | ProfileMotion:
        """The motion profile these parameters describe (``duration_s``: swings end there)."""
        if self.profile is not None:
            return ProfileMotion(*read_speed_profile(Path(self.profile)))
        if self.swing > 0:
            t = np.arange(0.0, duration_s + 0.01, 0.01)
            v = self.speed_mps * (1 + self.swing * np.sin(2 * np.pi * t / self.swing_period_s))
            return ProfileMotion(t, v)
        return Motion(self.speed_mps, [Phase(p.start_s, p.accel_mps2) for p in self.phases])


def read_speed_profile(path: Path) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Read a ``time_s, speed_mps`` CSV; errors name the file and line (DataError)."""
    try:
        text = path.read_text()
    except (OSError, UnicodeDecodeError) as exc:
        raise DataError(f"cannot read speed profile '{path}': {exc}") from None
    reader = csv.DictReader(text.splitlines())
    missing = [c for c in ("time_s", "speed_mps") if c not in (reader.fieldnames or [])]
    if missing:
        raise DataError(f"{path}:1: missing columns {', '.join(missing)} "
                        "(expected a header with time_s, speed_mps)")
    times, speeds = [], []
    for line, row in enumerate(reader, start=2):
        try:
            t, v = float(row["time_s"]), float(row["speed_mps"])
        except (TypeError, ValueError):
            raise DataError(f"{path}:{line}: time_s and speed_mps must be numbers "
                            f"(got {row.get('time_s')!r}, {row.get('speed_mps')!r})") from None
        if not (math.isfinite(t) and math.isfinite(v)) or t < 0:
            raise DataError(f"{path}:{line}: time_s must be >= 0 and both finite "
                            f"(got {t}, {v})")
        times.append(t)
        speeds.append(v)
    if len(times) < 2 or len(set(times)) != len(times):
        raise DataError(f"{path}: a speed profile needs at least 2 rows with distinct times")
    return np.array(times), np.array(speeds)


class NoiseParams(Params):
    """Image and camera disturbances (all 0 = a noiseless scene)."""

    sensor_std: float = Field(0.0, ge=0, le=255, description="Gaussian sensor noise, grey levels")
    light_flicker: float = Field(0.0, ge=0, le=0.5, description="relative std of frame gain")
    light_drift: float = Field(0.0, ge=-0.5, le=0.5, description="gain change over the run")
    bob_m: float = Field(0.0, ge=0, le=MAX_SIZE_M,
                         description="std of camera height jitter (uneven floor)")
    pitch_deg: float = Field(0.0, ge=0, le=10, description="std of camera pitch jitter")
    sway_deg: float = Field(0.0, ge=0, le=30, description="amplitude of a slow camera yaw "
                            "sweep: the obstacle drifts sideways in the image")
    sway_period_s: float = Field(4.0, gt=0, le=MAX_S, description="period of the yaw sweep")
    drop_rate: float = Field(0.0, ge=0, le=1, description="share of frames lost (None)")
    yaw_deg: float = Field(0.0, ge=0, le=10, description="std of camera yaw jitter per frame "
                           "(a hand-held or flying camera)")
    roll_deg: float = Field(0.0, ge=0, le=10, description="std of camera roll jitter per "
                            "frame, about the optical axis (a drone banking to hold its line)")
    blur_px: float = Field(0.0, ge=0, le=50, description="motion blur of camera shake: each "
                           "frame a streak of |N(0, blur_px)| px in a random direction")
    exposure_step: float = Field(0.0, ge=0, le=1, description="auto-exposure: std of the "
                                 "log-gain step the camera takes now and then")
    exposure_every_s: float = Field(2.0, gt=0, le=MAX_S,
                                    description="mean time between exposure steps")
    jpeg_quality: int | None = Field(None, ge=5, le=100, description="JPEG compression of "
                                     "every frame at this quality (None: none)")


class SceneParams(Params):
    """A synthetic scene: camera, obstacle, motion, disturbances and seed."""

    frames: int = Field(210, ge=2, le=1_000_000)
    # the lower bounds of a camera (MIN_FPS, MIN_FOCAL_PX) are its Camera's to check
    fps: float = Field(30.0, gt=0, le=MAX_FPS)
    focal_px: float = Field(500.0, gt=0, le=MAX_FOCAL_PX)
    width: int = Field(640, ge=16, le=8192)
    height: int = Field(480, ge=16, le=8192)
    camera_height_m: float = Field(0.15, ge=MIN_M, le=MAX_SIZE_M)
    robot_half_width_m: float = Field(0.20, ge=0, le=MAX_SIZE_M)
    wall_distance_m: float = Field(3.0, ge=MIN_M, le=MAX_M,
                                   description="background wall behind the obstacle")
    obstacle: ObstacleParams = Field(default_factory=ObstacleParams)
    motion: MotionParams = Field(default_factory=MotionParams)
    noise: NoiseParams = Field(default_factory=NoiseParams)
    distractor: DistractorParams | None = None
    occluder: OccluderParams | None = None
    corridor: CorridorParams | None = None
    seed: int = Field(0, ge=0)

    @model_validator(mode="after")
    def _robot_fits(self) -> SceneParams:
        """A corridor holds the camera and the robot's width (else it drives in a wall)."""
        c = self.corridor
        if c is not None and not (abs(c.lateral_m) + self.robot_half_width_m < c.width_m / 2
                                  and self.camera_height_m < c.height_m):
            raise ValueError(f"corridor: the robot (half width {self.robot_half_width_m} m, "
                             f"camera {self.camera_height_m} m up) must fit in it (width "
                             f"{c.width_m} m, height {c.height_m} m, {c.lateral_m} m off "
                             "the path)")
        return self

    def on_path(self) -> bool:
        """Whether the obstacle lies in the robot's swept path."""
        shape = self.obstacle.shape_at_origin()
        return abs(self.obstacle.lateral_m) < shape.half_width + self.robot_half_width_m

    def ground_truth(self) -> GroundTruth:
        """Exact per-frame ground truth under the true motion (see the module docstring)."""
        motion = self.motion.build(self.frames / self.fps)
        t = np.arange(self.frames) / self.fps
        travelled = motion.position(t)
        speed = motion.speed(t)
        dist = self.obstacle.distance_m - travelled
        shape = self.obstacle.shape_at_origin()
        closing = (speed > 0) & (dist > 0) & self.on_path()
        with np.errstate(all="ignore"):  # a speed of 1e-310 m/s: not closing in
            ttc = dist / (speed / self.fps)
        ttc = np.where(closing & np.isfinite(ttc), ttc, np.nan)
        t_contact = motion.time_to_travel(self.obstacle.distance_m) if self.on_path() else math.inf
        collision = t_contact * self.fps if math.isfinite(t_contact) else math.nan
        size = np.array([math.nan if self.obstacle.shape == "wall" else
                         shape.image_height(self.focal_px, self.camera_height_m, float(z))
                         for z in travelled])
        return GroundTruth(ttc_frames=ttc, collision_frame=np.full(self.frames, collision),
                           distance_m=dist, size_px=size)
