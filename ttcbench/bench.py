"""What a plugin distribution may add to ``ttcbench bench``.

``ttcbench bench`` measures the framework (overhead, frames per second, process pool, caches)
on the grid of a run config. A plugin adds figures of its own by implementing the hook
``ttcbench_bench_items`` (with :data:`ttcbench.hookimpl`), returning callables that take a
:class:`BenchContext` and return :class:`BenchRow` s::

    @hookimpl
    def ttcbench_bench_items():
        return [my_refit_ratio]

A plugin class can also promise a speed: ``bench_fps_target`` (frames per second on one core,
640x480 frames, without decoding) is checked for every segmenter x model pair it is part of.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ttcbench._api.values import Camera, GroundTruth, Target

__all__ = ["BenchContext", "BenchRow"]


@dataclass
class BenchRow:
    """One measured figure, as printed and written to ``bench.csv``.

    ``target`` is its goal as text (``>= 20``), ``ok`` whether it was met (None: no target).
    """

    item: str
    case: str
    value: float
    unit: str
    target: str = ""
    ok: bool | None = None


@dataclass
class BenchContext:
    """The sequence every bench item measures on: decoded frames, camera, target, truth."""

    frames: list[NDArray[np.uint8]]
    camera: Camera
    target: Target
    truth: GroundTruth

    def __iter__(self) -> Iterator[NDArray[np.uint8]]:
        return iter(self.frames)
