"""Obstacle shapes for the synthetic renderer: ray intersection, surface normal, extent.

World frame: X right, Y up (floor at Y = 0), Z forward along the robot's path, metres.
Rays are ``o + t d`` with ``o`` one point (the camera) and ``d`` an (N, 3) array of directions.
"""

from __future__ import annotations

import abc
import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

__all__ = ["Box", "Cylinder", "Shape", "Sphere"]

Arr = NDArray[np.float64]


@dataclass(frozen=True)
class Shape(abc.ABC):
    """Base of obstacle shapes. ``x`` is the lateral offset, ``z_front`` the nearest depth."""

    x: float
    z_front: float

    @abc.abstractmethod
    def intersect(self, o: Arr, d: Arr) -> tuple[Arr, Arr]:
        """Return the hit distance ``t`` (inf on a miss) and unit normals for each ray."""

    @abc.abstractmethod
    def corners(self) -> Arr:
        """Corners of the world-space bounding box, shape (8, 3)."""

    @property
    @abc.abstractmethod
    def half_width(self) -> float:
        """Half the lateral extent (m), for the robot's swept-path test."""

    @abc.abstractmethod
    def image_height(self, f: float, cam_y: float, cam_z: float) -> float:
        """True bounding-box height (px) of the silhouette for a level camera."""


def _box_corners(x0: float, x1: float, y0: float, y1: float, z0: float, z1: float) -> Arr:
    return np.array([[x, y, z] for x in (x0, x1) for y in (y0, y1) for z in (z0, z1)], float)


def _prism_height(f: float, cam_y: float, cam_z: float, top: float, z_near: float,
                  z_far: float) -> float:
    """Image height of a vertical prism from floor to ``top`` spanning depths near..far."""
    depths = [z - cam_z for z in (z_near, z_far) if z - cam_z > 1e-9]
    if not depths:
        return math.nan
    up = max((top - cam_y) / z for z in depths)
    down = min((0.0 - cam_y) / z for z in depths)
    return f * (up - down)


@dataclass(frozen=True)
class Cylinder(Shape):
    """Vertical cylinder standing on the floor: ``radius`` and ``height`` in metres."""

    radius: float = 0.1
    height: float = 0.3

    @property
    def zc(self) -> float:
        """Depth of the axis."""
        return self.z_front + self.radius

    @property
    def half_width(self) -> float:
        """Half the lateral extent (m)."""
        return self.radius

    def corners(self) -> Arr:
        """Bounding-box corners."""
        r = self.radius
        return _box_corners(self.x - r, self.x + r, 0, self.height, self.zc - r, self.zc + r)

    def intersect(self, o: Arr, d: Arr) -> tuple[Arr, Arr]:
        """Side and top cap; the floor hides the bottom."""
        ox, oz = o[0] - self.x, o[2] - self.zc
        dx, dy, dz = d[:, 0], d[:, 1], d[:, 2]
        a = dx * dx + dz * dz
        b = 2 * (dx * ox + dz * oz)
        c = ox * ox + oz * oz - self.radius**2
        disc = b * b - 4 * a * c
        with np.errstate(invalid="ignore", divide="ignore"):
            t_side = (-b - np.sqrt(disc)) / (2 * a)
            y_side = o[1] + t_side * dy
            side_ok = (disc >= 0) & (t_side > 1e-6) & (y_side >= 0) & (y_side <= self.height)
            t_cap = (self.height - o[1]) / dy
            px, pz = ox + t_cap * dx, oz + t_cap * dz
            cap_ok = (t_cap > 1e-6) & (px * px + pz * pz <= self.radius**2)
        t = np.where(side_ok, t_side, np.inf)
        t = np.where(cap_ok & (t_cap < t), t_cap, t)
        normals = np.zeros_like(d)
        on_cap = cap_ok & (t == t_cap)
        hx, hz = ox + t * dx, oz + t * dz
        normals[:, 0] = np.where(on_cap, 0.0, hx / self.radius)
        normals[:, 2] = np.where(on_cap, 0.0, hz / self.radius)
        normals[:, 1] = np.where(on_cap, 1.0, 0.0)
        return t, normals

    def image_height(self, f: float, cam_y: float, cam_z: float) -> float:
        """Front rim for top and bottom when the camera is within the height."""
        return _prism_height(f, cam_y, cam_z, self.height, self.z_front, self.zc + self.radius)


@dataclass(frozen=True)
class Sphere(Shape):
    """Sphere of ``radius`` m whose centre is ``elevation`` m above the floor (nan: resting)."""

    radius: float = 0.1
    elevation: float = math.nan

    @property
    def center(self) -> Arr:
        """Centre in world coordinates."""
        yc = self.radius if math.isnan(self.elevation) else self.elevation
        return np.array([self.x, yc, self.z_front + self.radius])

    @property
    def half_width(self) -> float:
        """Half the lateral extent (m)."""
        return self.radius

    def corners(self) -> Arr:
        """Bounding-box corners."""
        c, r = self.center, self.radius
        return _box_corners(c[0] - r, c[0] + r, c[1] - r, c[1] + r, c[2] - r, c[2] + r)

    def intersect(self, o: Arr, d: Arr) -> tuple[Arr, Arr]:
        """Nearest hit of each ray with the sphere."""
        oc = o - self.center
        a = np.einsum("ij,ij->i", d, d)
        b = 2 * d @ oc
        c = float(oc @ oc) - self.radius**2
        disc = b * b - 4 * a * c
        with np.errstate(invalid="ignore"):
            t = (-b - np.sqrt(disc)) / (2 * a)
        t = np.where((disc >= 0) & (t > 1e-6), t, np.inf)
        hit = o + np.where(np.isfinite(t), t, 0.0)[:, None] * d
        return t, (hit - self.center) / self.radius

    def image_height(self, f: float, cam_y: float, cam_z: float) -> float:
        """Tangent planes through the camera's x-axis bound the silhouette vertically."""
        c = self.center
        dy, dz = c[1] - cam_y, c[2] - cam_z
        dist = math.hypot(dy, dz)
        if dist <= self.radius or dz <= 0:
            return math.nan
        alpha, beta = math.atan2(dy, dz), math.asin(self.radius / dist)
        if alpha + beta >= math.pi / 2 or alpha - beta <= -math.pi / 2:
            return math.nan
        return f * (math.tan(alpha + beta) - math.tan(alpha - beta))


@dataclass(frozen=True)
class Box(Shape):
    """Axis-aligned box on the floor: ``width`` (X), ``height`` (Y), ``depth`` (Z), metres."""

    width: float = 0.3
    height: float = 0.3
    depth: float = 0.3
    base: float = 0.0  # height of its bottom face above the floor (a part of a larger object)

    @property
    def half_width(self) -> float:
        """Half the lateral extent (m)."""
        return self.width / 2

    def _bounds(self) -> tuple[Arr, Arr]:
        lo = np.array([self.x - self.width / 2, self.base, self.z_front])
        hi = np.array([self.x + self.width / 2, self.base + self.height,
                       self.z_front + self.depth])
        return lo, hi

    def corners(self) -> Arr:
        """Bounding-box corners."""
        lo, hi = self._bounds()
        return _box_corners(lo[0], hi[0], lo[1], hi[1], lo[2], hi[2])

    def intersect(self, o: Arr, d: Arr) -> tuple[Arr, Arr]:
        """Slab method; the normal is that of the slab entered last."""
        lo, hi = self._bounds()
        with np.errstate(divide="ignore", invalid="ignore"):
            t0 = (lo - o) / d
            t1 = (hi - o) / d
        tmin, tmax = np.minimum(t0, t1), np.maximum(t0, t1)
        tmin = np.nan_to_num(tmin, nan=-np.inf)
        tmax = np.nan_to_num(tmax, nan=np.inf)
        t_in, t_out = tmin.max(axis=1), tmax.min(axis=1)
        t = np.where((t_in <= t_out) & (t_in > 1e-6), t_in, np.inf)
        axis = tmin.argmax(axis=1)
        normals = np.zeros_like(d)
        rows = np.arange(len(d))
        normals[rows, axis] = -np.sign(d[rows, axis])
        return t, normals

    def image_height(self, f: float, cam_y: float, cam_z: float) -> float:
        """Front face for top and bottom when the camera is within the height."""
        return _prism_height(f, cam_y, cam_z, self.height, self.z_front,
                             self.z_front + self.depth)
