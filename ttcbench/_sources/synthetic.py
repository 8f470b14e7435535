"""The ``synthetic`` source: a rendered approach with exact ground truth."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ttcbench._api.interfaces import Source
from ttcbench._api.values import Camera, GroundTruth, Target
from ttcbench._sources.render import Renderer
from ttcbench._sources.scene import SceneParams, read_speed_profile
from ttcbench._sources.shapes import Box

__all__ = ["SyntheticSource"]


class SyntheticSource(Source):
    """Rendered robot approach to a cylinder, sphere or box, with exact ground truth.

    Parameters are those of :class:`~ttcbench._sources.scene.SceneParams`: ``frames``, ``fps``,
    ``focal_px``, ``width``, ``height``, ``camera_height_m``, ``obstacle`` (shape, colour, size,
    ``distance_m``, ``lateral_m``), ``motion`` (``speed_mps``, ``phases``), ``noise``
    (``sensor_std``, ``light_flicker``, ``light_drift``, ``bob_m``, ``pitch_deg``,
    ``yaw_deg``, ``roll_deg``, ``sway_deg``, ``blur_px``, ``exposure_step``, ``jpeg_quality``,
    ``drop_rate``), ``distractor`` (a second object of similar colour), ``occluder`` (a near
    object sweeping across the view) and ``seed``.
    """

    name = "synthetic"
    Params = SceneParams
    params: SceneParams

    def __init__(self, base_dir: Any = ".", **params: Any) -> None:
        super().__init__(base_dir, **params)
        self._gt: GroundTruth | None = None
        p = self.params  # its camera checked now (a rate beyond a camera's is a bad parameter)
        self._camera = Camera(focal_px=p.focal_px, fps=p.fps, width=p.width, height=p.height)
        profile = self.params.motion.profile
        if profile is not None:  # resolve against the config, and check it now
            path = str(self.resolve(profile).resolve())
            read_speed_profile(Path(path))
            motion = self.params.motion.model_copy(update={"profile": path})
            self.params = self.params.model_copy(update={"motion": motion})

    @property
    def camera(self) -> Camera:
        """The scene's pinhole camera."""
        return self._camera

    @property
    def target(self) -> Target:
        """The obstacle's colour and where it is at the start.

        The ROI is the obstacle's projected box in frame 0, as a user would mark the obstacle
        in the first frame (none for a wall, but the end of a corridor for a wall ending
        one). A car's colour is its lamps' (red).
        """
        ob = self.params.obstacle
        color = "red" if ob.shape == "car" else ob.color
        return Target(color=None if ob.shape == "wall" else color, roi=self._initial_roi())

    def _initial_roi(self) -> tuple[int, int, int, int] | None:
        p = self.params
        renderer = Renderer(p)
        o = np.array([0.0, p.camera_height_m, 0.0])
        shapes = [shape for shape, _ in p.obstacle.parts()]
        c = p.corridor
        if c is not None and p.obstacle.shape == "wall":
            shapes = [Box(c.lateral_m, p.obstacle.distance_m, c.width_m, c.height_m, 0.1)]
        found = [renderer.region(shape, o, 0.0) for shape in shapes]
        boxes = [b for b in found if b is not None]
        if not boxes:
            return None
        x0, y0 = min(b[0] for b in boxes), min(b[1] for b in boxes)
        x1, y1 = max(b[2] for b in boxes), max(b[3] for b in boxes)
        x0, y0, x1, y1 = max(x0, 0), max(y0, 0), min(x1, p.width), min(y1, p.height)
        return (x0, y0, x1 - x0, y1 - y0) if x1 > x0 and y1 > y0 else None

    def __len__(self) -> int:
        return self.params.frames

    def frames(self) -> Iterator[NDArray[np.uint8] | None]:
        """Render the frames one at a time."""
        renderer = Renderer(self.params)
        drop = self.params.noise.drop_rate
        for k in range(self.params.frames):
            lost = drop > 0 and np.random.default_rng([self.params.seed, k, 1]).random() < drop
            yield None if lost else renderer.render(k)

    def ground_truth(self) -> GroundTruth:
        """Exact ground truth under the true motion."""
        if self._gt is None:
            self._gt = self.params.ground_truth()
        return self._gt
