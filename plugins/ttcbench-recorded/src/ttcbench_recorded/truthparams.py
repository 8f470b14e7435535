"""Options shared by the recorded sources: how the ground truth is derived from distances."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from pydantic import Field

from ttcbench import GroundTruth, Params
from ttcbench.truth import truth_from_distance

__all__ = ["TruthParams", "truth_of"]


class TruthParams(Params):
    """Closing speed and TTC from the per-frame distance (:mod:`ttcbench.truth`)."""

    speed_window_s: float = Field(1.0, gt=0, description="Savitzky-Golay window of the "
                                  "closing-speed derivative, s")
    speed_order: int = Field(2, ge=1, le=5, description="Savitzky-Golay polynomial degree")
    min_speed_mps: float = Field(0.1, ge=0, description="least closing speed for a TTC, m/s "
                                 "(slower: blank, not approaching)")


def truth_of(distance_m: NDArray[np.float64], fps: float, p: TruthParams) -> GroundTruth:
    """Ground truth of one sequence from its per-frame distance and the options ``p``."""
    return truth_from_distance(distance_m, fps, window_s=p.speed_window_s,
                               order=p.speed_order, min_speed_mps=p.min_speed_mps)


