"""Ray-casting renderer of the synthetic scenes.

Each pixel centre casts a ray from the camera; the nearest of floor (a grey checkerboard),
background wall, a corridor's side walls and ceiling (planes x = lateral -+ width / 2 and
y = height, in front of the background wall), obstacle and optional distractor is shaded. An
optional occluder (a near object passing by) is drawn in front of everything. The obstacle
is intersected exactly (see :mod:`ttcbench._sources.shapes`) inside its projected bounding
box only, and shaded by a Lambertian model with one light from the upper left.
Disturbances, all drawn from one seeded generator per frame so that any frame can be
rendered alone: camera height, pitch, yaw and roll jitter (an uneven floor, a hand-held or
flying camera), a global light gain (flicker and drift) and an auto-exposure that steps now
and then, a motion streak of camera shake, Gaussian sensor noise, JPEG compression (in that
order, as in a camera: optics and exposure, then the sensor, then the encoder).
"""

from __future__ import annotations

import math

import cv2
import numpy as np
from numpy.typing import NDArray

from ttcbench._sources.scene import COLORS_BGR, SceneParams
from ttcbench._sources.shapes import Shape

__all__ = ["Renderer"]

_LIGHT = np.array([-0.45, 0.7, -0.55]) / np.linalg.norm([-0.45, 0.7, -0.55])
_AMBIENT, _DIFFUSE = 0.40, 0.60
_TILE_M = 0.25
_FLOOR_MEAN, _FLOOR_AMP = np.float32(130.0), np.float32(22.0)
_WALL_GREY = np.float32(203.0)
_FLOOR_TINT = np.array([0.985, 1.0, 1.02], np.float32)
_WALL_TINT = np.array([0.965, 1.0, 1.025], np.float32)


class _PrintPattern:
    """A printed pattern fixed to surfaces: dark blobs of a few cm, a seeded solid texture.

    The brightness factor at world point P is 0.35 where a sum of three plane waves
    (wavelengths 4-9 cm, seeded directions and phases) is above 0.6, else 1: sharp-edged blobs
    that give keypoints and optical flow something to hold on to.
    """

    def __init__(self, seed: int) -> None:
        rng = np.random.default_rng([seed, 7])
        dirs = rng.normal(size=(3, 3))
        dirs /= np.linalg.norm(dirs, axis=1, keepdims=True)
        self.k = dirs * (2 * np.pi / rng.uniform(0.04, 0.09, size=(3, 1)))
        self.phase = rng.uniform(0, 2 * np.pi, size=3)

    def __call__(self, points: NDArray[np.float64]) -> NDArray[np.float64]:
        waves = np.sin(points @ self.k.T + self.phase).sum(axis=1)
        return np.where(waves > 0.6, 0.35, 1.0)


class Renderer:
    """Render frame ``k`` of a :class:`~ttcbench._sources.scene.SceneParams` scene."""

    def __init__(self, scene: SceneParams) -> None:
        self.scene = scene
        self.motion = scene.motion.build(scene.frames / scene.fps)
        ob = scene.obstacle
        self._shapes = [(shape, np.array(COLORS_BGR[c], float), ob.texture == "print")
                        for shape, c in ob.parts()]
        if scene.distractor is not None:
            dis = scene.distractor
            self._shapes += [(shape, dis.shade * np.array(COLORS_BGR[c], float),
                              dis.texture == "print") for shape, c in dis.parts()]
        self._print = _PrintPattern(scene.seed)
        w, h, f = scene.width, scene.height, scene.focal_px
        self._cx, self._cy = (w - 1) / 2.0, (h - 1) / 2.0
        u = (np.arange(w) - self._cx) / f
        v = (np.arange(h) - self._cy) / f
        uu, vv = np.meshgrid(u, v)
        # camera frame (x right, y down, z forward) to world axes (X right, Y up, Z forward)
        dirs = np.stack([uu, -vv, np.ones_like(uu)], axis=-1).reshape(-1, 3)
        self._dirs = dirs.astype(np.float32)
        behind = {"wall": 0.0, "door": 0.04}.get(ob.shape, scene.wall_distance_m)
        self._wall_z = ob.distance_m + behind
        self._exposure = _exposure_gains(scene)
        self._wall_print = ob.shape == "wall" and ob.texture == "print"

    def _pose(self, k: int, rng: np.random.Generator) -> tuple[NDArray[np.float64], float]:
        noise = self.scene.noise
        travelled = float(self.motion.position(np.array([k / self.scene.fps]))[0])
        height = self.scene.camera_height_m + noise.bob_m * rng.standard_normal()
        pitch = math.radians(noise.pitch_deg * rng.standard_normal())
        return np.array([0.0, max(height, 0.01), travelled]), pitch

    def _yaw(self, k: int, rng: np.random.Generator | None = None) -> float:
        """The slow yaw sweep plus the frame's jitter (radians, positive: the view turns right)."""
        n = self.scene.noise
        sweep = math.radians(n.sway_deg) * math.sin(2 * math.pi * k / self.scene.fps
                                                    / n.sway_period_s)
        if rng is None or n.yaw_deg == 0:
            return sweep
        return sweep + math.radians(n.yaw_deg * rng.standard_normal())

    def _roll(self, rng: np.random.Generator) -> float:
        """The frame's roll jitter (radians, positive: the image content turns clockwise)."""
        n = self.scene.noise
        return 0.0 if n.roll_deg == 0 else math.radians(n.roll_deg * rng.standard_normal())

    def _directions(self, pitch: float, yaw: float = 0.0, roll: float = 0.0
                    ) -> NDArray[np.float32]:
        # camera to world: roll about the optical axis, then pitch, then yaw
        d = self._dirs
        if roll != 0.0:
            c, s = np.float32(math.cos(roll)), np.float32(math.sin(roll))
            d = np.stack([c * d[:, 0] - s * d[:, 1], s * d[:, 0] + c * d[:, 1], d[:, 2]], axis=1)
        if pitch != 0.0:
            c, s = np.float32(math.cos(pitch)), np.float32(math.sin(pitch))  # positive: down
            d = np.stack([d[:, 0], c * d[:, 1] - s * d[:, 2], s * d[:, 1] + c * d[:, 2]], axis=1)
        if yaw != 0.0:
            c, s = np.float32(math.cos(yaw)), np.float32(math.sin(yaw))
            d = np.stack([c * d[:, 0] + s * d[:, 2], d[:, 1], -s * d[:, 0] + c * d[:, 2]],
                         axis=1)
        return d

    def _background(self, o: NDArray[np.float64], d: NDArray[np.float32]) -> NDArray[np.float32]:
        """Floor and wall (and a corridor's sides), in grey (float32) and tinted at the end."""
        ox, oy, oz = (np.float32(v) for v in o)  # float32 scalars: no float64 temporaries
        dx, dy, dz = d[:, 0], d[:, 1], d[:, 2]
        with np.errstate(divide="ignore", invalid="ignore"):
            t_floor = np.where(dy < 0, -oy / dy, np.float32(np.inf))
            t_wall = np.where(dz > 0, (np.float32(self._wall_z) - oz) / dz, np.float32(np.inf))
        sides = None
        if self.scene.corridor is not None:
            sides = self._corridor(o, d, np.minimum(t_floor, t_wall))
        floor = t_floor < t_wall
        grey = np.empty(len(d), np.float32)
        tf = t_floor[floor]
        inv_tile = np.float32(1.0 / _TILE_M)
        checker = (np.floor((ox + tf * dx[floor]) * inv_tile)
                   + np.floor((oz + tf * dz[floor]) * inv_tile)) % np.float32(2)
        # distant tiles blur to their mean grey, as through a real lens
        grey[floor] = _FLOOR_MEAN + _FLOOR_AMP * (np.float32(2) * checker - np.float32(1)) \
            * np.exp(tf * np.float32(-0.25))
        wall = ~floor
        tw = t_wall[wall]
        tw = np.where(np.isfinite(tw), tw, np.float32(0.0))
        wx, wy = ox + tw * dx[wall], oy + tw * dy[wall]
        grey[wall] = _WALL_GREY + np.float32(8.0) * np.sin(wx * np.float32(7.0)) \
            * np.cos(wy * np.float32(11.0))
        if self._wall_print:
            grey[wall] *= self._print(np.stack([wx, wy, np.zeros_like(wx)], axis=1))
        out = grey[:, None] * _WALL_TINT
        out[floor] = grey[floor, None] * _FLOOR_TINT
        if sides is not None:
            hit, shade = sides
            out[hit] = shade[:, None] * _WALL_TINT
        return out

    def _corridor(self, o: NDArray[np.float64], d: NDArray[np.float32],
                  t_near: NDArray[np.float32]) -> tuple[NDArray[np.bool_], NDArray[np.float32]]:
        """The rays that meet a side wall or the ceiling before ``t_near``, and their grey.

        Painted side walls with the end wall's faint mottle, a dark skirting board along the
        floor, the wall away from the light darker; a ceiling with a lamp panel every 3 m
        (bright, saturating after the exposure gain, as real ones do).
        """
        c = self.scene.corridor
        assert c is not None
        ox, oy, oz = (np.float32(v) for v in o)
        dx, dy, dz = d[:, 0], d[:, 1], d[:, 2]
        left, right = np.float32(c.lateral_m - c.width_m / 2), np.float32(c.lateral_m
                                                                          + c.width_m / 2)
        inf = np.float32(np.inf)
        with np.errstate(divide="ignore", invalid="ignore"):
            t_side = np.where(dx > 0, (right - ox) / dx, np.where(dx < 0, (left - ox) / dx, inf))
            t_ceil = np.where(dy > 0, (np.float32(c.height_m) - oy) / dy, inf)
        wall = (t_side < t_near) & (t_side <= t_ceil)
        ceil = (t_ceil < t_near) & ~wall
        hit = wall | ceil
        t = np.where(wall, t_side, t_ceil)[hit]
        x, y, z = ox + t * dx[hit], oy + t * dy[hit], oz + t * dz[hit]
        on_wall = wall[hit]
        mottle = np.float32(8.0) * np.sin(z * np.float32(7.0)) * np.cos(y * np.float32(11.0))
        lit = np.where(dx[hit] > 0, np.float32(0.92), np.float32(0.8))  # light from the left
        grey = np.where(y < np.float32(0.1), np.float32(70.0),  # the skirting board
                        (_WALL_GREY + mottle) * lit).astype(np.float32)
        panel = ((np.mod(z, np.float32(3.0)) < np.float32(0.6))
                 & (np.abs(x - np.float32(c.lateral_m)) < np.float32(0.3)))
        ceiling = np.where(panel, np.float32(300.0), np.float32(0.95) * _WALL_GREY)
        grey = np.where(on_wall, grey, ceiling)
        return hit, grey

    def region(self, shape: Shape, o: NDArray[np.float64], pitch: float,
               yaw: float = 0.0, roll: float = 0.0) -> tuple[int, int, int, int] | None:
        """Pixel rectangle (x0, y0, x1, y1) that holds a shape's projection."""
        w, h = self.scene.width, self.scene.height
        rel = shape.corners() - o
        cy_, sy_ = math.cos(yaw), math.sin(yaw)
        xr, zr = cy_ * rel[:, 0] - sy_ * rel[:, 2], sy_ * rel[:, 0] + cy_ * rel[:, 2]
        c, s = math.cos(pitch), math.sin(pitch)
        yc, zc = c * rel[:, 1] + s * zr, -s * rel[:, 1] + c * zr
        if roll != 0.0:
            c, s = math.cos(roll), math.sin(roll)
            xr, yc = c * xr + s * yc, -s * xr + c * yc
        if np.any(zc <= 1e-3):
            return (0, 0, w, h)
        f = self.scene.focal_px
        us, vs = self._cx + f * xr / zc, self._cy - f * yc / zc
        x0, x1 = max(int(np.floor(us.min())) - 2, 0), min(int(np.ceil(us.max())) + 3, w)
        y0, y1 = max(int(np.floor(vs.min())) - 2, 0), min(int(np.ceil(vs.max())) + 3, h)
        return (x0, y0, x1, y1) if x0 < x1 and y0 < y1 else None

    def _obstacles(self, img: NDArray[np.float32], o: NDArray[np.float64],
                   d: NDArray[np.float32], pitch: float, yaw: float, roll: float) -> None:
        """Shade the obstacle and any distractor, the nearer surface winning."""
        depth = np.full(len(img), np.inf)
        w = self.scene.width
        for shape, color, printed in self._shapes:
            region = self.region(shape, o, pitch, yaw, roll)
            if region is None:
                continue
            x0, y0, x1, y1 = region
            idx = (np.arange(y0, y1)[:, None] * w + np.arange(x0, x1)[None, :]).ravel()
            t, normals = shape.intersect(o, d[idx])
            hit = t < depth[idx]
            depth[idx[hit]] = t[hit]
            shade = _AMBIENT + _DIFFUSE * np.clip(normals[hit] @ _LIGHT, 0.0, None)
            if printed:
                shade = shade * self._print(o + t[hit, None] * d[idx[hit]].astype(float))
            img[idx[hit]] = (color[None, :] * shade[:, None]).astype(np.float32)

    def _occluder(self, img: NDArray[np.float32], k: int) -> None:
        """A near, grey, full-height band sweeping from left to right across the view."""
        occ = self.scene.occluder
        if occ is None:
            return
        t = k / self.scene.fps
        phase = (t - occ.start_s) / occ.duration_s
        if not 0.0 <= phase <= 1.0:
            return
        w = self.scene.width
        band = occ.width_frac * w
        centre = -band / 2 + phase * (w + band)
        x0, x1 = max(int(centre - band / 2), 0), min(int(centre + band / 2), w)
        if x0 < x1:
            view = img.reshape(self.scene.height, w, 3)
            if occ.color is None:
                view[:, x0:x1] = np.float32(occ.grey)
            else:
                view[:, x0:x1] = np.array(COLORS_BGR[occ.color], np.float32)

    def render(self, k: int) -> NDArray[np.uint8]:
        """Return frame ``k`` as a BGR uint8 image (deterministic in the scene's seed)."""
        scene = self.scene
        rng = np.random.default_rng([scene.seed, k])
        o, pitch = self._pose(k, rng)
        yaw = self._yaw(k, rng)
        roll = self._roll(rng)  # drawn only where there is roll: other scenes stay as they were
        d = self._directions(pitch, yaw, roll)
        img = self._background(o, d)
        self._obstacles(img, o, d, pitch, yaw, roll)
        self._occluder(img, k)
        noise = scene.noise
        gain = (1.0 + noise.light_drift * k / max(scene.frames - 1, 1)) * (
            1.0 + noise.light_flicker * rng.standard_normal())
        img *= np.float32(max(gain * self._exposure[k], 0.05))
        out = img.reshape(scene.height, scene.width, 3)
        if noise.blur_px > 0:
            out = _shake_blur(out, abs(noise.blur_px * rng.standard_normal()),
                              rng.uniform(0, math.pi))
        if noise.sensor_std > 0:
            out += rng.standard_normal(out.shape, dtype=np.float32) * np.float32(noise.sensor_std)
        frame = np.clip(np.rint(out), 0, 255).astype(np.uint8)
        return frame if noise.jpeg_quality is None else _jpeg(frame, noise.jpeg_quality)


def _exposure_gains(scene: SceneParams) -> NDArray[np.float64]:
    """Per-frame gain of an auto-exposure that steps now and then (1 without steps).

    Steps come as a Poisson process with mean interval ``exposure_every_s``, each multiplying
    the gain by exp(N(0, ``exposure_step``)): a camera re-metering a changing scene.
    """
    n = scene.noise
    gains = np.ones(scene.frames)
    if n.exposure_step <= 0:
        return gains
    rng = np.random.default_rng([scene.seed, 7919])
    p_step = 1.0 - math.exp(-1.0 / (n.exposure_every_s * scene.fps))
    steps = np.where(rng.random(scene.frames) < p_step,
                     rng.normal(0.0, n.exposure_step, scene.frames), 0.0)
    steps[0] = 0.0
    return np.asarray(np.exp(np.cumsum(steps)), float)


def _shake_blur(img: NDArray[np.float32], length: float, angle: float) -> NDArray[np.float32]:
    """A linear motion streak of ``length`` px at ``angle`` (a shaking camera's exposure)."""
    if length < 0.5:
        return img
    size = math.ceil(length) | 1
    kernel = np.zeros((size, size), np.float32)
    c, half = size // 2, length / 2
    for t in np.linspace(-half, half, 4 * size):
        kernel[round(c + t * math.sin(angle)), round(c + t * math.cos(angle))] = 1.0
    kernel /= kernel.sum()
    return np.asarray(cv2.filter2D(img, -1, kernel, borderType=cv2.BORDER_REPLICATE),
                      np.float32)


def _jpeg(frame: NDArray[np.uint8], quality: int) -> NDArray[np.uint8]:
    """The frame through JPEG compression at ``quality`` (blocks, ringing, chroma loss)."""
    ok, buf = cv2.imencode(".jpg", frame, [cv2.IMWRITE_JPEG_QUALITY, quality])
    if not ok:
        return frame
    return np.asarray(cv2.imdecode(buf, cv2.IMREAD_COLOR), np.uint8)
