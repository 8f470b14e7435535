r"""A sequence at a lower frame rate: every N-th frame of its source (``every: N``).

The same approach seen by a slower camera. A config entry with ``every: 2`` keeps frames
0, 2, 4, ... of its source; the sequence's frame rate is the source's over N, and its ground
truth is restated on the kept frames' grid: with :math:`k' = k / N` the new frame index,

.. math:: \tau'_{k'} = \tau_{k} / N, \qquad c' = c / N,

(a time to contact of :math:`\tau` source frames is :math:`\tau / N` kept frames; a contact at
fractional source frame :math:`c` is at fractional kept frame :math:`c / N`); distances, true
sizes and boxes are those of the kept frames. Nothing else about the footage changes (its
blur and exposure are those of the faster camera), which is what makes it a test of the
estimators' frame rate and not of the camera.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterator
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ttcbench._api.interfaces import Source
from ttcbench._api.values import Camera, GroundTruth
from ttcbench._run.wrapper import SourceWrapper

__all__ = ["EveryNth"]


class EveryNth(SourceWrapper):
    """``source`` with only every ``every``-th frame, from its first one (see the module)."""

    def __init__(self, source: Source, every: int) -> None:
        if every < 1:
            raise ValueError(f"'every' must be >= 1 (got {every})")
        super().__init__(source)
        self.every = every
        self._none_kept = 0

    @property
    def camera(self) -> Camera:
        """The source's camera at 1/N of its frame rate."""
        cam = self.inner.camera
        return dataclasses.replace(cam, fps=cam.fps / self.every)

    def __len__(self) -> int:
        return -(-len(self.inner) // self.every)

    def frames(self) -> Iterator[NDArray[np.uint8] | None]:
        """The kept frames; the others are still read from the source (it streams)."""
        self._none_kept = 0
        for k, frame in enumerate(self.inner.frames()):
            if k % self.every == 0:
                self._none_kept += frame is None
                yield frame

    def ground_truth(self) -> GroundTruth | None:
        """The source's ground truth on the kept frames, in kept frames (see the module)."""
        gt = self.inner.ground_truth()
        if gt is None:
            return None
        n = self.every
        return GroundTruth(ttc_frames=np.asarray(gt.ttc_frames, float)[::n] / n,
                           collision_frame=np.asarray(gt.collision_frame, float)[::n] / n,
                           distance_m=np.asarray(gt.distance_m, float)[::n],
                           size_px=np.asarray(gt.size_px, float)[::n],
                           box=np.asarray(gt.box, float)[::n])

    def notes(self) -> list[str]:
        """The source's notes, then what was kept."""
        return [*self.inner.notes(),
                f"1 frame in {self.every} kept ({len(self)} of {len(self.inner)}, "
                f"{self.camera.fps:g} fps)"]

    def missing_frames(self) -> int:
        """The source's gaps that fell on kept frames (at most the unreadable kept frames).

        Which of the source's frames are its known gaps is the source's own business: a kept
        frame that came as None counts as a gap while the source has gaps left to account for.
        """
        return min(self.inner.missing_frames(), self._none_kept)

    def fingerprint(self) -> dict[str, Any]:
        """The source's fingerprint and N (a cache key must tell the two rates apart)."""
        return {**self.inner.fingerprint(), "every": self.every}

